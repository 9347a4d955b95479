// ropecage/sensing/frame_yaml.hpp — the one YAML format for what a frame
// file does not carry itself: its sensor pose, intrinsics, depth scale and
// stamp. Used by depth-PNG sidecars, a folder's intrinsics.yaml, a cloud's
// pose file and every entry of a views file:
//
//     utime: 1700000000000000          # microseconds since the Unix epoch
//     seq: 3
//     frame_name: world
//     sensor_pose:                     # sensor frame → frame_name (PCL's VIEWPOINT)
//       position: [0.6, 0, 0.3]        # metres
//       orientation: [0.5, -0.5, 0.5, -0.5]   # unit quaternion w, x, y, z
//     width: 640                       # intrinsics (all six or none), pixels
//     height: 480
//     fx: 525
//     fy: 525
//     cx: 319.5
//     cy: 239.5
//     depth_scale: 0.001               # metres per depth unit
//
// A views file lists such entries with the file they describe:
//
//     views:
//       - file: side.ply               # matched by the path as given, or by file name
//         sensor_pose: {position: [0.6, 0, 0.3], orientation: [0.5, -0.5, 0.5, -0.5]}
//       - file: top.png
//         sensor_pose: {position: [0, 0, 0.8], orientation: [0, 1, 0, 0]}
//         width: 640
//         ...
//
// Every key is optional; unknown keys, wrong types, non-finite numbers, a
// quaternion whose norm is not 1 (to 1e-3) and partial intrinsics are
// rejected with the file and the key.
#pragma once

#include <map>
#include <optional>
#include <string>

#include "ropecage/sensing/view.hpp"

namespace YAML {
class Node;
}

namespace ropecage::sensing {

/// What a frame YAML may say.
struct FrameMeta {
  std::optional<std::int64_t> utime, seq;
  std::optional<std::string> frame_name;
  std::optional<Eigen::Isometry3d> sensor_pose;
  std::optional<Intrinsics> intrinsics;  ///< when width..cy are all present
  std::optional<double> depth_scale;
};

/// Reads a frame YAML file. Throws core::InputError naming the file and key.
FrameMeta loadFrameMeta(const std::string& path);
/// The same from a parsed mapping; `where` prefixes messages ("views.yaml: views[2]").
FrameMeta frameMetaFromYaml(const YAML::Node& node, const std::string& where,
                            const std::initializer_list<const char*>& extra_keys = {});

/// The YAML text of every key of `meta` that is set (17 significant digits).
std::string frameMetaYaml(const FrameMeta& meta);
/// The metadata of a depth frame (every key).
FrameMeta frameMetaOf(const DepthFrame& frame);
/// Writes text to a file; throws core::InputError naming it on failure.
void writeTextFile(const std::string& path, const std::string& text);

/// Parses a views file: file name → its entry. Repeated files are rejected.
std::map<std::string, FrameMeta> loadViewSpecs(const std::string& views_yaml);

}  // namespace ropecage::sensing
