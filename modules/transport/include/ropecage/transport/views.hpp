// ropecage/transport/views.hpp — sensor data ↔ LCM messages:
// sensing::View ↔ point_cloud_t, sensing::DepthFrame ↔ depth_frame_t, and
// Eigen::Isometry3d ↔ pose_t (quaternion order w, x, y, z, as in every
// ropecage LCM type). Checked both ways: a message whose sizes, pose or
// values are bad is an InputError naming the message and the field, never a
// crash.
#pragma once

#include <Eigen/Geometry>

#include "ropecage/depth_frame_t.hpp"
#include "ropecage/point_cloud_t.hpp"
#include "ropecage/pose_t.hpp"
#include "ropecage/sensing/view.hpp"

namespace ropecage::transport {

ropecage::pose_t toLcm(const Eigen::Isometry3d& pose);
/// Throws InputError (prefixed with `what`) on a non-finite pose or a zero
/// quaternion; a quaternion of norm ≠ 1 is normalised.
Eigen::Isometry3d poseFromLcm(const ropecage::pose_t& m, const std::string& what);

/// Throws InputError when the view is inconsistent (View::validate).
ropecage::point_cloud_t toLcm(const sensing::View& view);
/// Throws InputError on array sizes that disagree with num_points, a layout
/// that does not match, an infinite coordinate or a bad pose.
sensing::View viewFromLcm(const ropecage::point_cloud_t& m);

/// Throws InputError when the frame is inconsistent (DepthFrame::validate).
ropecage::depth_frame_t toLcm(const sensing::DepthFrame& frame);
/// Throws InputError on sizes that disagree (num_pixels vs width · height,
/// checked in 64 bits), bad intrinsics or depth_scale, or a bad pose.
/// Negative depth values (not representable) become 0, missing.
sensing::DepthFrame depthFrameFromLcm(const ropecage::depth_frame_t& m);

}  // namespace ropecage::transport
