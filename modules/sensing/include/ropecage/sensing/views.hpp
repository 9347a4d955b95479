// ropecage/sensing/views.hpp — loading the views a user names on the command
// line: PCD (pcd.hpp), PLY (ply_cloud.hpp) and 16-bit depth PNG
// (depth_png.hpp, back-projected by backproject.hpp), with what the files
// do not carry themselves from a views file (frame_yaml.hpp).
#pragma once

#include <string>
#include <vector>

#include "ropecage/sensing/frame_yaml.hpp"
#include "ropecage/sensing/view.hpp"

namespace ropecage::sensing {

/// Sets the view's pose, stamp and frame name from `meta` where it has them.
void applyFrameMeta(View& view, const FrameMeta& meta);

/// One view per path, by extension: `.pcd` (pose from VIEWPOINT, unless the
/// views file lists the file with a sensor_pose), `.ply` (its sensor_pose
/// from the views file, required), `.png` (16-bit depth: sensor_pose and
/// intrinsics from the views file, required). Points stay in the sensor
/// frame. `views_yaml` may be empty when no file needs it. Throws
/// core::InputError naming the file and what is missing.
std::vector<View> loadViews(const std::vector<std::string>& paths, const std::string& views_yaml = "");

}  // namespace ropecage::sensing
