// ropecage/reconstruct/reconstructor.hpp — the surface-reconstruction
// interface and its back-ends, registered by name.
//
// Every back-end is screened Poisson surface reconstruction of oriented
// points (M. Kazhdan, M. Bolitho, H. Hoppe, "Poisson surface
// reconstruction", SGP 2006; M. Kazhdan, H. Hoppe, "Screened Poisson surface
// reconstruction", ACM TOG 32(3), 2013) in a different library:
//   - "pcl_poisson"    pcl::Poisson (PCL 1.13, Kazhdan's PoissonRecon v2);
//   - "open3d_poisson" open3d::geometry::TriangleMesh::CreateFromPointCloudPoisson
//                      (Open3D 0.16, PoissonRecon v12), which also returns the
//                      density (octree depth of the samples) at every vertex.
// PCL and Open3D headers stay inside their back-end's translation unit.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "ropecage/core/mesh.hpp"
#include "ropecage/core/registry.hpp"

namespace ropecage::reconstruct {

using core::Vec3;

/// Points with unit normals pointing out of the object (towards the sensors).
struct OrientedPoints {
  std::vector<Vec3> points;
  std::vector<Vec3> normals;
};

struct PoissonOptions {
  /// Octree depth: the reconstruction cube (bounding cube · scale) is split
  /// into 2^depth cells per axis. 7 on a 15 cm object gives ~1.3 mm cells.
  int depth = 7;
  /// Ratio of the reconstruction cube to the points' bounding cube.
  double scale = 1.1;
  /// Minimum number of points per octree node (PCL; noisy data wants 1.5–5).
  /// 5: at 1.5 the fused 16-view simulated logs grew spurious handles
  /// (spool genus 5, mug genus 3); at 5 they keep genus 0 and 1.
  double samples_per_node = 5.0;
  /// Screening weight of the point interpolation (PCL; Open3D does not
  /// expose it and uses its own fixed default).
  double point_weight = 4.0;
  /// Threads (PCL's OpenMP loops; Open3D's solver). 1 is deterministic and
  /// avoids the crashes reported for multithreaded Open3D Poisson.
  int threads = 1;
};

struct SurfaceResult {
  core::TriangleSoup mesh;       ///< raw back-end output (no guarantees)
  /// Per vertex of `mesh`: how densely the input sampled it (Open3D: octree
  /// depth of the samples), empty when the back-end gives none.
  std::vector<double> densities;
};

/// A surface reconstruction back-end. Implementations must be safe to call
/// from several threads (the PCL one serialises itself: pcl::Poisson keeps
/// global state, PCL issue #1845).
class Reconstructor {
 public:
  virtual ~Reconstructor() = default;
  virtual std::string name() const = 0;
  /// True when reconstruct() fills SurfaceResult::densities.
  virtual bool providesDensities() const = 0;
  /// Throws core::InputError on unusable input (too few points, normals of
  /// another size); other exceptions for library failures.
  virtual SurfaceResult reconstruct(const OrientedPoints& input, const PoissonOptions& options) const = 0;
};

/// Registry of back-ends: "pcl_poisson", "open3d_poisson".
core::Registry<Reconstructor>& reconstructors();

}  // namespace ropecage::reconstruct
