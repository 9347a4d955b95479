// ropecage_ball_pivoting.so — an out-of-tree surface back-end for ropecage:
// ball pivoting (F. Bernardini, J. Mittleman, H. Rushmeier, C. Silva,
// G. Taubin, "The ball-pivoting algorithm for surface reconstruction",
// IEEE TVCG 5(4), 1999) as Open3D implements it
// (open3d::geometry::TriangleMesh::CreateFromPointCloudBallPivoting), then
// ropecage's own repair (core::repairMesh: CGAL Polygon Mesh Processing —
// stitching, non-manifold vertices, hole filling with refinement and
// fairing, outward orientation), so the surface it hands the stage is closed
// wherever repair can close it.
//
// Registered as reconstructor "ball_pivoting". Options (its YAML node, e.g.
// `poisson: {backend: ball_pivoting, radii: [1.5, 3], close: true}`):
//   radii  ball radii in multiples of the points' mean nearest-neighbour
//          spacing, ascending, each in (0, 100], 1 to 8 of them; default [1.5, 2.5, 4]
//   close  run core::repairMesh on the pivoted surface; default true
// Built with nothing but find_package(ropecage) and Open3D (CMakeLists.txt).
#include <algorithm>
#include <numeric>

#include <open3d/geometry/PointCloud.h>
#include <open3d/geometry/TriangleMesh.h>
#include <open3d/utility/Logging.h>

#include <ropecage/core/plugin.hpp>
#include <ropecage/core/repair.hpp>
#include <ropecage/reconstruct/reconstructor.hpp>

namespace {

using ropecage::core::InputError;
using ropecage::reconstruct::OrientedPoints;
using ropecage::reconstruct::SurfaceResult;

struct BallPivotingOptions {
  std::vector<double> radii{1.5, 2.5, 4.0};  ///< multiples of the mean point spacing
  bool close = true;                         ///< core::repairMesh afterwards
};

BallPivotingOptions readOptions(const YAML::Node& node) {
  BallPivotingOptions o;
  ropecage::core::OptionReader r(node);
  r.get("radii", o.radii).get("close", o.close);
  r.finish();
  r.check("radii", !o.radii.empty() && o.radii.size() <= 8, "a list of 1 to 8 numbers", o.radii.size());
  for (std::size_t i = 0; i < o.radii.size(); ++i) {
    r.check("radii", o.radii[i] > 0 && o.radii[i] <= 100, "in (0, 100] (multiples of the point spacing)",
            o.radii[i]);
    if (i > 0) r.check("radii", o.radii[i] > o.radii[i - 1], "ascending", o.radii[i]);
  }
  return o;
}

class BallPivoting final : public ropecage::reconstruct::Reconstructor {
 public:
  explicit BallPivoting(const YAML::Node& options) : o_(readOptions(options)) {}
  std::string name() const override { return "ball_pivoting"; }
  bool providesDensities() const override { return false; }

  SurfaceResult reconstruct(const OrientedPoints& in) const override {
    ropecage::reconstruct::checkOrientedPoints(in, "ball_pivoting");
    open3d::utility::SetVerbosityLevel(open3d::utility::VerbosityLevel::Error);
    open3d::geometry::PointCloud pc;
    pc.points_ = in.points;
    pc.normals_.reserve(in.normals.size());
    for (const auto& n : in.normals) pc.normals_.push_back(n.normalized());
    const std::vector<double> nn = pc.ComputeNearestNeighborDistance();
    const double spacing = std::accumulate(nn.begin(), nn.end(), 0.0) / static_cast<double>(nn.size());
    if (!(spacing > 0)) throw InputError("ball_pivoting: the points coincide (mean spacing 0)");
    std::vector<double> radii;
    for (double f : o_.radii) radii.push_back(f * spacing);
    const auto mesh = open3d::geometry::TriangleMesh::CreateFromPointCloudBallPivoting(pc, radii);
    SurfaceResult r;
    r.mesh.points = mesh->vertices_;
    for (const auto& t : mesh->triangles_) r.mesh.triangles.push_back({t[0], t[1], t[2]});
    if (o_.close && !r.mesh.triangles.empty()) {
      try {
        r.mesh = ropecage::core::repairMesh(r.mesh, {}, nullptr);
      } catch (const InputError&) {
        // Left as pivoted: the stage repairs again and falls back to its alpha wrap.
      }
    }
    return r;
  }

 private:
  BallPivotingOptions o_;
};

}  // namespace

ROPECAGE_PLUGIN(registrar) {
  registrar.add(ropecage::reconstruct::reconstructors(), "ball_pivoting",
                [](const YAML::Node& options) { return std::make_unique<BallPivoting>(options); });
}
