// ropecage/sensing/backproject.hpp — depth frames to views: back-projection
// of every pixel through the pinhole model with OpenCV's
// cv::rgbd::depthTo3d (OpenCV contrib `rgbd` module):
//   p(u, v) = d(u, v) · depth_scale · ((u − cx)/fx, (v − cy)/fy, 1)
// in the camera's optical frame. The one back-projection of ropecage: the
// reconstruction stage, rc-plan and the simulator's tests all use it.
#pragma once

#include "ropecage/sensing/view.hpp"

namespace ropecage::sensing {

/// The organized view of a depth frame: width × height points in the
/// optical frame (NaN where the depth is 0), the frame's pose, intrinsics,
/// utime, seq and frame_name; `name` labels it in messages. Throws
/// core::InputError (naming `name`) when frame.validate() fails.
View backProject(const DepthFrame& frame, const std::string& name = "depth frame");

/// The view without its missing points (unorganized: width = count, height = 1).
View dropMissing(const View& view);

}  // namespace ropecage::sensing
