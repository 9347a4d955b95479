// ropecage/sensing/simulator.hpp — a simulated Kinect-like depth camera: a
// scene of closed objects standing on a table (z = 0, up = +z), cameras on
// circles around them, first-hit ray casting (CGAL's AABB tree,
// raycast.hpp) and the Kinect noise model. The one simulator of ropecage:
// the tests, the benchmarks and the bundled logs (datasets/make_datasets.sh)
// all use it.
//
// Noise (C. V. Nguyen, S. Izadi, D. Lovell, "Modeling Kinect sensor noise
// for improved 3D reconstruction and tracking", 3DIMPVT 2012):
//   axial   σ_z(z) = a + b·(z − z0)²  with a = 0.0012 m, b = 0.0019 m⁻¹, z0 = 0.4 m
//   lateral σ_L ≈ 0.8 px: each pixel's ray goes through (u + δu, v + δv),
//           δ ~ N(0, σ_L²), while the pixel is still reported at (u, v);
//   quantization of depth to depth_scale (1 mm);
//   dropout where the ray meets the surface at incidence > max_incidence_deg,
//           at depth edges (jumps > edge_threshold between neighbours), out of
//           [min_range, max_range], and (optionally) at random.
// Every random number comes from a std::mt19937_64 seeded per frame (no
// std::*_distribution, whose output is implementation defined): the same
// inputs give the same bytes on every platform.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ropecage/core/mesh.hpp"
#include "ropecage/sensing/raycast.hpp"
#include "ropecage/sensing/view.hpp"

namespace ropecage::sensing {

// ---------------------------------------------------------------- objects

/// How a mesh is stood on the table.
struct Placement {
  Vec3 up = Vec3::UnitZ();  ///< the mesh's up direction (rotated onto +z)
  double scale = 1.0;       ///< uniform scale applied after rotating
  double size = 0.0;        ///< if > 0: scale so the largest bounding-box extent is `size` metres (overrides scale)
  double yaw_deg = 0.0;     ///< rotation about +z after standing it up
  Vec3 offset = Vec3::Zero();  ///< where the bounding-box centre goes (x, y; z is ignored: the object stands on z = 0)
};

/// The soup rotated so `up` → +z, yawed, scaled, its bounding-box centre at
/// (offset.x, offset.y) and its lowest point on z = 0. Throws
/// core::InputError on an empty soup, a zero up vector, a non-positive
/// scale/size.
core::TriangleSoup placeOnTable(const core::TriangleSoup& soup, const Placement& placement);

// ---------------------------------------------------------------- scene

struct TableOptions {
  bool enabled = true;
  double half_size = 0.75;  ///< the table is the square [-h, h]² at z = 0; no return beyond it
};

/// Kinect noise model; `none()` turns every effect off (exact depth, still quantized).
struct NoiseModel {
  double axial_a = 0.0012;         ///< m
  double axial_b = 0.0019;         ///< m⁻¹
  double axial_z0 = 0.4;           ///< m
  double lateral_px = 0.8;         ///< σ of the ray jitter, pixels
  double max_incidence_deg = 80.0; ///< angle between ray and surface normal beyond which a pixel drops out
  double edge_threshold = 0.02;    ///< m; a pixel whose 8-neighbour is nearer by more than this...
  double edge_relative = 0.02;     ///< ...plus this fraction of its depth is a depth edge
  double edge_dropout = 0.8;       ///< probability that a depth-edge pixel (either side) drops out
  double random_dropout = 0.0;     ///< probability that any pixel drops out
  double min_range = 0.3;          ///< m, nearer returns are dropped
  double max_range = 5.0;          ///< m, farther returns are dropped
  bool noisy = true;               ///< false: no axial/lateral noise, no random/edge dropout (grazing/range still apply)

  /// σ_z(z) = a + b·(z − z0)² in metres.
  double axialSigma(double z) const { return axial_a + axial_b * (z - axial_z0) * (z - axial_z0); }
  static NoiseModel none();
  void validate() const;  ///< throws core::InputError naming the bad field
};

/// Pose of a camera (optical frame: z forward, x right, y down) at `eye`
/// looking at `target`, image rows pointing down along −`up` as far as
/// possible. Throws core::InputError when eye == target or the view
/// direction is parallel to up.
Eigen::Isometry3d lookAt(const Vec3& eye, const Vec3& target, const Vec3& up = Vec3::UnitZ());

/// A depth camera in a scene made of objects (already placed; several
/// closed meshes may be concatenated) and a table.
class DepthSimulator {
 public:
  /// Throws core::InputError on a bad soup.
  explicit DepthSimulator(const core::TriangleSoup& objects, const TableOptions& table = {});
  ~DepthSimulator();

  struct RenderOptions {
    Intrinsics intrinsics;
    double depth_scale = 0.001;
    NoiseModel noise;
    /// ≥ 0: crop the image to the objects' pixels plus this margin (cx, cy
    /// shifted so the crop is an exact pinhole camera); < 0: full image.
    int crop_margin = -1;
    std::string frame_name = "world";
  };

  /// One frame from `camera` (optical frame in world coordinates).
  /// `seed` seeds this frame's generator.
  DepthFrame render(const Eigen::Isometry3d& camera, const RenderOptions& options, std::uint64_t seed,
                    std::int64_t utime, std::int64_t seq) const;

  /// Noise-free depth along the optical axis (metres, 0 = miss) of the ray
  /// through pixel coordinates (u, v); `object` says whether an object (not the table) was hit.
  double trueDepth(const Eigen::Isometry3d& camera, const Intrinsics& k, double u, double v,
                   bool* object = nullptr) const;

  int objectTriangles() const { return object_triangles_; }
  const core::BoundingBox& objectBox() const { return box_; }

 private:
  std::unique_ptr<RayCaster> caster_;
  int object_triangles_ = 0;
  core::BoundingBox box_;
};

// ---------------------------------------------------------------- views

/// `views` cameras on a horizontal circle of `radius` around `target` (at
/// height `height` above the table), azimuths azimuth_deg + 360°·k/views,
/// each looking at target.
struct ViewCircle {
  int views = 12;
  double radius = 0.6;      ///< m, horizontal distance from the target's vertical axis
  double height = 0.4;      ///< m, camera height above the table
  double azimuth_deg = 0.0; ///< azimuth of the first view (0 = on +x, counter-clockwise seen from above)
};
std::vector<Eigen::Isometry3d> circleViews(const Vec3& target, const ViewCircle& circle);
/// Camera height for an elevation angle (degrees above the horizontal, seen from the target).
double heightForElevation(const Vec3& target, double radius, double elevation_deg);

/// A whole simulated sequence: frame i has seq = first_seq + i, utime =
/// start_utime + i·period_us and is rendered with seed frameSeed(seed, i).
struct SequenceOptions {
  DepthSimulator::RenderOptions render;
  std::uint64_t seed = 1;
  std::int64_t start_utime = 1700000000000000;  ///< 2023-11-14T22:13:20Z
  std::int64_t period_us = 100000;
  std::int64_t first_seq = 0;
};
std::vector<DepthFrame> simulateSequence(const DepthSimulator& sim, const std::vector<Eigen::Isometry3d>& cameras,
                                         const SequenceOptions& options);
/// The same frames, handed to `sink` one at a time (nothing kept in memory).
void simulateSequence(const DepthSimulator& sim, const std::vector<Eigen::Isometry3d>& cameras,
                      const SequenceOptions& options, const std::function<void(const DepthFrame&)>& sink);

/// The per-frame seed used by simulateSequence (SplitMix64 of seed and index).
std::uint64_t frameSeed(std::uint64_t seed, std::uint64_t index);

// ---------------------------------------------------------------- tabletop

/// Where and how the simulated sensors look at objects on a table (for
/// tests and benchmarks).
struct TabletopViews {
  int views = 3;                 ///< sensors evenly spaced in azimuth
  double distance = 0.6;         ///< from the objects' bounding-box centre (m)
  double elevation_deg = 30;     ///< above the horizontal, seen from that centre
  double azimuth0_deg = 90;      ///< of the first sensor (0 = on +x)
  double table_half_size = 0.2;  ///< table top: the square [-h, h]² at z = 0
  Intrinsics intrinsics;
  NoiseModel noise;
  std::uint64_t seed = 1;        ///< view i uses frameSeed(seed, i)
};

/// Renders `objects` (standing on z = 0) on the table from `setup.views`
/// sensors looking at their bounding-box centre; each frame back-projected
/// into an organized view (points in the optical frame, its pose in the
/// world, names "view0", "view1", …, seq = i).
std::vector<View> simulateTabletop(const core::TriangleSoup& objects, const TabletopViews& setup = {});

}  // namespace ropecage::sensing
