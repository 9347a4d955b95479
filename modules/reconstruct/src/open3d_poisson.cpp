// ropecage_open3d_poisson.so — the "open3d_poisson" back-end as a plugin:
// open3d::geometry::TriangleMesh::CreateFromPointCloudPoisson (PoissonRecon
// v12 inside Open3D 0.16), which also returns per-vertex densities. The only
// translation unit that includes Open3D, so only this plugin loads it. Open3D's multithreaded Poisson is
// reported to crash: the default is one thread.
#include <open3d/geometry/PointCloud.h>
#include <open3d/geometry/TriangleMesh.h>
#include <open3d/utility/Logging.h>

#include "poisson_options.hpp"
#include "ropecage/core/plugin.hpp"
#include "ropecage/reconstruct/reconstructor.hpp"

namespace ropecage::reconstruct::detail {
namespace {

class Open3dPoisson final : public Reconstructor {
 public:
  explicit Open3dPoisson(const YAML::Node& options) : o_(readPoissonOptions(options, false)) {}
  std::string name() const override { return "open3d_poisson"; }
  bool providesDensities() const override { return true; }
  SurfaceResult reconstruct(const OrientedPoints& in) const override {
    checkOrientedPoints(in, "open3d_poisson");
    const PoissonOptions& o = o_;
    open3d::utility::SetVerbosityLevel(open3d::utility::VerbosityLevel::Error);
    open3d::geometry::PointCloud pc;
    pc.points_ = in.points;
    pc.normals_.reserve(in.normals.size());
    for (const Vec3& n : in.normals) pc.normals_.push_back(n.normalized());
    auto [mesh, densities] = open3d::geometry::TriangleMesh::CreateFromPointCloudPoisson(
        pc, static_cast<std::size_t>(o.depth), 0.0f, static_cast<float>(o.scale), false, o.threads);
    SurfaceResult r;
    if (!mesh) return r;
    r.mesh.points = mesh->vertices_;
    r.mesh.triangles.reserve(mesh->triangles_.size());
    for (const auto& t : mesh->triangles_) r.mesh.triangles.push_back({t[0], t[1], t[2]});
    r.densities = std::move(densities);
    return r;
  }

 private:
  PoissonOptions o_;
};

}  // namespace
}  // namespace ropecage::reconstruct::detail

ROPECAGE_PLUGIN(registrar) {
  using namespace ropecage::reconstruct;
  registrar.add(reconstructors(), "open3d_poisson",
                [](const YAML::Node& options) { return std::make_unique<detail::Open3dPoisson>(options); });
}
