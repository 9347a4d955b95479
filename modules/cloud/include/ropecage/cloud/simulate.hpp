// ropecage/cloud/simulate.hpp — a simulated depth camera for tests and
// benchmarks: z-buffer rendering of a triangle scene through a pinhole
// camera (so only what the view sees is returned: self-occlusion, occlusion
// by other objects), with the axial noise of a structured-light sensor,
// σ(z) = 0.0012 + 0.0019·(z − 0.4)² m (C. V. Nguyen, S. Izadi, D. Lovell,
// "Modeling Kinect sensor noise for improved 3D reconstruction and
// tracking", 3DIMPVT 2012).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ropecage/cloud/view.hpp"

namespace ropecage::cloud {

/// Axial (along the ray) Gaussian depth noise σ(z) = sigma0 + sigma2·(z − z0)².
struct DepthNoise {
  bool enabled = true;
  double sigma0 = 0.0012, sigma2 = 0.0019, z0 = 0.4;
  std::uint64_t seed = 1;        ///< same seed, same noise
  double sigma(double z) const { return sigma0 + sigma2 * (z - z0) * (z - z0); }
};

/// Sensor pose at `eye` looking at `target` (+z of the sensor along the
/// line of sight, +y of the sensor pointing away from `world_up` in the
/// image, i.e. image "down" is world down).
Eigen::Isometry3d lookAt(const Vec3& eye, const Vec3& target, const Vec3& world_up = Vec3::UnitZ());

/// Depth (metres along the optical axis) per pixel of the nearest triangle,
/// 0 where no triangle is hit. Triangles are rasterised with pixel centres
/// (u + 0.5 is not used: pixel (u, v) samples the ray through (u, v)).
std::vector<double> renderDepth(const core::TriangleSoup& scene, const PinholeIntrinsics& intrinsics,
                                const Eigen::Isometry3d& sensor_pose);

/// The organized view a depth camera at `sensor_pose` returns of `scene`:
/// rendered depth, noise added along each ray, NaN where nothing is hit.
View simulateView(const core::TriangleSoup& scene, const PinholeIntrinsics& intrinsics,
                  const Eigen::Isometry3d& sensor_pose, const DepthNoise& noise = {}, const std::string& name = "sim");

/// The same as a 16-bit depth image (millimetres, rounded).
DepthImage simulateDepthImage(const core::TriangleSoup& scene, const PinholeIntrinsics& intrinsics,
                              const Eigen::Isometry3d& sensor_pose, const DepthNoise& noise = {});

/// A square table top of side 2·half_size centred at `centre`, normal +z,
/// split into (2·cells²) triangles.
core::TriangleSoup tableTop(const Vec3& centre, double half_size, int cells = 4);

/// Concatenation of two soups (indices of `b` shifted).
core::TriangleSoup concat(const core::TriangleSoup& a, const core::TriangleSoup& b);

/// Closed test objects standing on z = 0 (metres, outward oriented), with
/// known topology:
///  - "sphere": icosphere of radius 0.05 centred at (0, 0, 0.05) (genus 0,
///    touches the table at one point);
///  - "bottle": surface of revolution, body radius 0.035, neck radius 0.013,
///    height 0.2, flat bottom and top (genus 0, a neck);
///  - "mug": rounded solid cylinder of radius 0.04 and height 0.1 with a
///    handle (torus of radii 0.03 / 0.008 in the xz-plane at x = 0.055,
///    z = 0.05), smooth union by marching tetrahedra (genus 1).
/// Throws std::invalid_argument on another name.
core::TriangleSoup tabletopObject(const std::string& name);

/// Where and how the simulated sensors look at a tabletop object.
struct TabletopViews {
  int views = 3;                 ///< sensors evenly spaced in azimuth
  double distance = 0.6;         ///< from the object's centre (m)
  double elevation_deg = 30;     ///< above the table
  double azimuth0_deg = 90;      ///< of the first sensor (0 = on +x)
  double table_half_size = 0.2;  ///< table top: square of side 2·this under the object
  PinholeIntrinsics intrinsics;
  DepthNoise noise;              ///< view i uses seed noise.seed + i
};

/// Renders `object` (standing on z = 0) on a table top at z = 0 from
/// `setup.views` sensors looking at the object's bounding-box centre.
std::vector<View> simulateTabletop(const core::TriangleSoup& object, const TabletopViews& setup = {});

}  // namespace ropecage::cloud
