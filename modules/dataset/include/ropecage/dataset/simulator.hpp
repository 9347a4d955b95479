// ropecage/dataset/simulator.hpp — a simulated Kinect-like depth camera:
// an object placed upright on a table (z = 0, up = +z), views on circles
// around it, ray casting (CGAL AABB tree) and the Kinect noise model.
//
// Noise (Nguyen, Izadi, Lovell, 3DIMPVT 2012, "Modeling Kinect sensor noise"):
//   axial   σ_z(z) = a + b·(z − z0)²  with a = 0.0012 m, b = 0.0019 m⁻¹, z0 = 0.4 m
//   lateral σ_L ≈ 0.8 px: each pixel's ray goes through (u + δu, v + δv),
//           δ ~ N(0, σ_L²), while the pixel is still reported at (u, v);
//   quantization of depth to depth_scale (1 mm);
//   dropout where the ray meets the surface at incidence > max_incidence_deg,
//           at depth edges (jumps > edge_threshold between neighbours), out of
//           [min_range, max_range], and (optionally) at random.
// Every random number comes from a std::mt19937_64 seeded per view from the
// sequence seed (no std::*_distribution, whose output is implementation
// defined): the same inputs give the same bytes on every platform.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ropecage/core/mesh.hpp"
#include "ropecage/dataset/raycast.hpp"
#include "ropecage/dataset/types.hpp"

namespace ropecage::dataset {

// ---------------------------------------------------------------- objects

/// How a mesh is stood on the table.
struct Placement {
  Vec3 up = Vec3::UnitZ();  ///< the mesh's up direction (rotated onto +z)
  double scale = 1.0;       ///< uniform scale applied after rotating
  double size = 0.0;        ///< if > 0: scale so the largest bounding-box extent is `size` metres (overrides scale)
  double yaw_deg = 0.0;     ///< rotation about +z after standing it up
};

/// The soup rotated so `up` → +z, yawed, scaled, with its bounding-box
/// centre on the z axis and its lowest point on z = 0. Throws core::InputError
/// on an empty soup, a zero up vector, a non-positive scale/size.
core::TriangleSoup placeOnTable(const core::TriangleSoup& soup, const Placement& placement);

/// Concatenates soups (indices shifted); a union of closed meshes that may
/// overlap, which a ray caster renders as the union's visible surface.
core::TriangleSoup concatenate(const std::vector<core::TriangleSoup>& parts);

/// Built-in objects (metres, already upright on z = 0):
///  - "spool":  core::shapes::spool, flanges R = 40 mm, neck r = 20 mm at z = 50 mm, height 100 mm;
///  - "mug":    revolved cup (outer radius 40 mm, height 95 mm, wall 5 mm, base 8 mm, open
///              cavity) and a torus handle (major 28 mm, tube 6 mm, hole in the xz-plane) fused
///              to its side: the union of two closed meshes, genus 1 as a solid;
///  - "genus2": core::shapes::genus2(48) scaled by 0.1 (200 × 100 × 40 mm pretzel lying flat).
core::TriangleSoup builtinObject(const std::string& name);
/// Names accepted by builtinObject.
std::vector<std::string> builtinObjectNames();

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

/// A depth camera in a scene made of one object (already placed) and a table.
class DepthSimulator {
 public:
  /// Throws core::InputError on a bad soup.
  DepthSimulator(const core::TriangleSoup& object, const TableOptions& table = {});
  ~DepthSimulator();

  struct RenderOptions {
    Intrinsics intrinsics;
    double depth_scale = 0.001;
    NoiseModel noise;
    /// ≥ 0: crop the image to the object's pixels plus this margin (cx, cy
    /// shifted so the crop is an exact pinhole camera); < 0: full image.
    int crop_margin = -1;
    std::string frame_name = "world";
  };

  /// One frame from `camera` (optical frame in world coordinates).
  /// `seed` seeds this frame's generator.
  DepthFrame render(const Pose& camera, const RenderOptions& options, std::uint64_t seed, std::int64_t utime,
                    std::int64_t seq) const;

  /// Noise-free depth along the optical axis (metres, 0 = miss) of the ray
  /// through pixel coordinates (u, v); `object` says whether the object (not the table) was hit.
  double trueDepth(const Pose& camera, const Intrinsics& k, double u, double v, bool* object = nullptr) const;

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
std::vector<Pose> circleViews(const Vec3& target, const ViewCircle& circle);
/// Camera height for an elevation angle (degrees above the horizontal, seen from the target).
double heightForElevation(const Vec3& target, double radius, double elevation_deg);

/// A whole simulated sequence: frame i has seq = first_seq + i, utime =
/// start_utime + i·period_us and is rendered with seed mix(seed, i).
struct SequenceOptions {
  DepthSimulator::RenderOptions render;
  std::uint64_t seed = 1;
  std::int64_t start_utime = 1700000000000000;  ///< 2023-11-14T22:13:20Z
  std::int64_t period_us = 100000;
  std::int64_t first_seq = 0;
};
std::vector<DepthFrame> simulateSequence(const DepthSimulator& sim, const std::vector<Pose>& cameras,
                                         const SequenceOptions& options);
/// The same frames, handed to `sink` one at a time (nothing kept in memory).
void simulateSequence(const DepthSimulator& sim, const std::vector<Pose>& cameras, const SequenceOptions& options,
                      const std::function<void(const DepthFrame&)>& sink);

/// The per-frame seed used by simulateSequence (SplitMix64 of seed and index).
std::uint64_t frameSeed(std::uint64_t seed, std::uint64_t index);

}  // namespace ropecage::dataset
