// ropecage/reconstruct/reconstructor.hpp — the surface-reconstruction
// interface and its registry ("reconstructor"), filled by plugins
// (docs/plugins.md): a back-end turns oriented points into a triangle soup;
// the stage (reconstruct.hpp) trims, repairs, cuts and validates it.
//
// The in-tree back-ends are screened Poisson surface reconstruction of
// oriented points (M. Kazhdan, M. Bolitho, H. Hoppe, "Poisson surface
// reconstruction", SGP 2006; M. Kazhdan, H. Hoppe, "Screened Poisson surface
// reconstruction", ACM TOG 32(3), 2013) in a different library, each in its
// own plugin so that loading one does not load the other's libraries:
//   - "pcl_poisson"    pcl::Poisson (PCL 1.13, Kazhdan's PoissonRecon v2);
//   - "open3d_poisson" open3d::geometry::TriangleMesh::CreateFromPointCloudPoisson
//                      (Open3D 0.16, PoissonRecon v12), which also returns the
//                      density (octree depth of the samples) at every vertex.
//   (plugins ropecage_pcl_poisson.so and ropecage_open3d_poisson.so). Their
// options (configs/reconstruct.yaml `poisson:` without `backend`): depth
// (octree depth, [1, 12], default 7), scale (reconstruction cube / bounding
// cube, >= 1, 1.1), threads ([1, 64], 1 = deterministic), and for
// pcl_poisson only samples_per_node (> 0, 5.0) and point_weight (>= 0, 4.0).
// PCL and Open3D headers stay inside their plugin.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "ropecage/core/mesh.hpp"
#include "ropecage/core/registry.hpp"

namespace ropecage::reconstruct {

using core::Vec3;

/// Points with unit normals pointing out of the object (towards the sensors).
struct OrientedPoints {
  std::vector<Vec3> points;
  std::vector<Vec3> normals;
};

struct SurfaceResult {
  core::TriangleSoup mesh;       ///< raw back-end output (no guarantees)
  /// Per vertex of `mesh`: how densely the input sampled it (Open3D: octree
  /// depth of the samples), empty when the back-end gives none.
  std::vector<double> densities;
};

/// A surface reconstruction back-end, made by its factory from its own
/// options. Implementations must be safe to call from several threads (the
/// PCL one serialises itself: pcl::Poisson keeps global state, PCL issue #1845).
class Reconstructor {
 public:
  virtual ~Reconstructor() = default;
  virtual std::string name() const = 0;
  /// True when reconstruct() fills SurfaceResult::densities.
  virtual bool providesDensities() const = 0;
  /// Throws core::InputError on unusable input (too few points, normals of
  /// another size); other exceptions for library failures.
  virtual SurfaceResult reconstruct(const OrientedPoints& input) const = 0;
};

/// Registry "reconstructor"; in-tree: "pcl_poisson" (ropecage_pcl_poisson.so),
/// "open3d_poisson" (ropecage_open3d_poisson.so), each loaded on first use.
core::Registry<Reconstructor>& reconstructors();

/// The back-end `name` made from its own `options` (loads its plugin when
/// needed). Throws InputError for an unknown name (listing the known ones and
/// their plugin files) or a bad option, prefixed with `context`.
std::unique_ptr<Reconstructor> makeReconstructor(const std::string& name, const YAML::Node& options = YAML::Node(),
                                                 const std::string& context = "poisson");

/// Reads a back-end section of a config, e.g. configs/reconstruct.yaml
/// `poisson: {backend: pcl_poisson, depth: 7, …}`: `backend` names the
/// back-end (default pcl_poisson), every other key goes to its factory.
/// Returns the name and the back-end's options (a copy); throws InputError
/// naming the key (`section` is its name in messages).
std::pair<std::string, YAML::Node> readBackendSection(const YAML::Node& node, const std::string& section = "poisson");

/// The checks every back-end makes on its input: as many normals as points,
/// at least 10 points, finite positions, non-zero finite normals. Throws
/// core::InputError "<backend>: …".
void checkOrientedPoints(const OrientedPoints& input, const std::string& backend);

}  // namespace ropecage::reconstruct
