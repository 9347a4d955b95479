// ropecage_pcl_poisson.so — the "pcl_poisson" back-end as a plugin:
// pcl::Poisson (Kazhdan's PoissonRecon). The only translation unit of the
// module that includes PCL's surface module, so only this plugin loads it. pcl::Poisson is not thread-safe (its solver
// keeps static state, PCL issue #1845): calls are serialised by a mutex.
#include <mutex>

#include <pcl/PolygonMesh.h>
#include <pcl/conversions.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/surface/poisson.h>

#include "poisson_options.hpp"
#include "ropecage/core/plugin.hpp"
#include "ropecage/reconstruct/reconstructor.hpp"

namespace ropecage::reconstruct::detail {
namespace {

class PclPoisson final : public Reconstructor {
 public:
  explicit PclPoisson(const YAML::Node& options) : o_(readPoissonOptions(options, true)) {}
  std::string name() const override { return "pcl_poisson"; }
  bool providesDensities() const override { return false; }
  SurfaceResult reconstruct(const OrientedPoints& in) const override {
    checkOrientedPoints(in, "pcl_poisson");
    const PoissonOptions& o = o_;
    pcl::PointCloud<pcl::PointNormal>::Ptr cloud(new pcl::PointCloud<pcl::PointNormal>);
    cloud->reserve(in.points.size());
    for (std::size_t i = 0; i < in.points.size(); ++i) {
      pcl::PointNormal p;
      p.x = static_cast<float>(in.points[i].x());
      p.y = static_cast<float>(in.points[i].y());
      p.z = static_cast<float>(in.points[i].z());
      const Vec3 n = in.normals[i].normalized();
      p.normal_x = static_cast<float>(n.x());
      p.normal_y = static_cast<float>(n.y());
      p.normal_z = static_cast<float>(n.z());
      p.curvature = 0;
      cloud->push_back(p);
    }
    pcl::PolygonMesh mesh;
    {
      static std::mutex mutex;
      std::lock_guard<std::mutex> lock(mutex);
      pcl::Poisson<pcl::PointNormal> poisson;
      poisson.setDepth(o.depth);
      poisson.setScale(static_cast<float>(o.scale));
      poisson.setSamplesPerNode(static_cast<float>(o.samples_per_node));
      poisson.setPointWeight(static_cast<float>(o.point_weight));
      poisson.setThreads(o.threads);
      poisson.setManifold(true);
      poisson.setOutputPolygons(false);
      poisson.setInputCloud(cloud);
      poisson.reconstruct(mesh);
    }
    SurfaceResult r;
    pcl::PointCloud<pcl::PointXYZ> verts;
    pcl::fromPCLPointCloud2(mesh.cloud, verts);
    r.mesh.points.reserve(verts.size());
    for (const auto& p : verts.points) r.mesh.points.emplace_back(p.x, p.y, p.z);
    r.mesh.triangles.reserve(mesh.polygons.size());
    for (const auto& poly : mesh.polygons)
      for (std::size_t k = 2; k < poly.vertices.size(); ++k)  // fan (output_polygons is off: triangles)
        r.mesh.triangles.push_back({static_cast<int>(poly.vertices[0]), static_cast<int>(poly.vertices[k - 1]),
                                    static_cast<int>(poly.vertices[k])});
    return r;
  }

 private:
  PoissonOptions o_;
};

}  // namespace
}  // namespace ropecage::reconstruct::detail

ROPECAGE_PLUGIN(registrar) {
  using namespace ropecage::reconstruct;
  registrar.add(reconstructors(), "pcl_poisson",
                [](const YAML::Node& options) { return std::make_unique<detail::PclPoisson>(options); });
}
