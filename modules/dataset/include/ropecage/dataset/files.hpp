// ropecage/dataset/files.hpp — importers for real captures and per-frame
// file writers:
//   * PCD / PLY point clouds (PCL), sensor pose from the PCD VIEWPOINT or a YAML file;
//   * folders of 16-bit depth PNGs (OpenCV IMREAD_ANYDEPTH) with an intrinsics YAML
//     and optional per-frame YAML sidecars;
//   * writers of the same PNG + YAML layout (readable back by importDepthFolder).
// Every failure throws core::InputError whose message starts with the file's path.
//
// YAML keys (all optional unless noted):
//   intrinsics / per-frame:  width, height, fx, fy, cx, cy (required in intrinsics.yaml), depth_scale
//   per-frame / pose file:   utime, seq, frame_name,
//                            camera_pose or sensor_pose: {position: [x, y, z], orientation: [w, x, y, z]}
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ropecage/dataset/types.hpp"

namespace ropecage::dataset {

/// What a YAML sidecar / pose file may say about a frame.
struct FrameMeta {
  std::optional<std::int64_t> utime, seq;
  std::optional<std::string> frame_name;
  std::optional<Pose> pose;  ///< camera_pose or sensor_pose
  std::optional<Intrinsics> intrinsics;  ///< when width..cy are all present
  std::optional<double> depth_scale;
};
/// Reads a YAML file of the keys above; unknown keys are rejected (by name).
FrameMeta loadFrameMeta(const std::string& path);

// ---------------------------------------------------------------- clouds

struct CloudImportOptions {
  std::string pose_yaml;          ///< FrameMeta YAML overriding the file's viewpoint; empty = none
  std::string frame_name;         ///< empty: from the YAML, else "world" if the file has a non-identity viewpoint, else "camera"
  std::int64_t utime = 0;         ///< used unless the YAML has utime
  std::int64_t seq = 0;           ///< used unless the YAML has seq
};

/// Loads a .pcd (any PCL field layout with x, y, z; rgb/rgba kept) or .ply
/// cloud. The sensor pose is the PCD VIEWPOINT (translation + quaternion
/// w x y z), identity for PLY, unless the YAML gives sensor_pose. Organized
/// clouds stay organized (NaN = missing). Throws core::InputError naming the
/// file on a missing/unreadable/corrupt file, no x/y/z fields, no points,
/// infinite coordinates, a header that disagrees with the data.
Cloud importCloud(const std::string& path, const CloudImportOptions& options = {});

/// Writes a cloud as a binary PCD with its sensor pose as VIEWPOINT (rgb kept).
void savePcd(const std::string& path, const Cloud& cloud);

// ---------------------------------------------------------------- depth PNGs

/// A 16-bit single-channel PNG as a depth frame (intrinsics/scale given,
/// everything else default). Throws core::InputError naming the file when it
/// cannot be decoded, is not 16-bit single-channel, or its size differs
/// from the intrinsics. Values > 32767 (not representable in depth_frame_t)
/// become 0 (missing); *clipped counts them.
DepthFrame readDepthPng(const std::string& path, const Intrinsics& intrinsics, double depth_scale,
                        int* clipped = nullptr);
/// Writes frame.depth as a 16-bit PNG.
void writeDepthPng(const std::string& path, const DepthFrame& frame);

struct DepthFolderOptions {
  std::string intrinsics_yaml;          ///< empty: DIR/intrinsics.yaml if present (else every frame needs a sidecar with intrinsics)
  std::int64_t start_utime = 0;         ///< utime of frame i without a sidecar utime: start + i·period
  std::int64_t period_us = 33333;
  std::string frame_name = "camera";    ///< used unless a sidecar gives frame_name
};
/// Every *.png in `dir` (sorted by name), each with an optional sidecar
/// <stem>.yaml (FrameMeta: pose, utime, seq, frame_name, intrinsics).
/// Without sidecars: identity pose, seq = index. Throws core::InputError when
/// the folder has no PNG, a PNG is corrupt (message names it), intrinsics are missing.
std::vector<DepthFrame> importDepthFolder(const std::string& dir, const DepthFolderOptions& options = {});

/// Writes DIR/<seq, 6 digits>.png and DIR/<seq>.yaml (every FrameMeta key:
/// utime, seq, frame_name, camera_pose, intrinsics, depth_scale), creating
/// DIR. Returns the PNG path.
std::string writeFrameFiles(const std::string& dir, const DepthFrame& frame);
/// writeFrameFiles for every frame, plus DIR/intrinsics.yaml from the first frame.
void writeFrameFolder(const std::string& dir, const std::vector<DepthFrame>& frames);

/// Writes intrinsics + depth_scale as YAML.
void writeIntrinsicsYaml(const std::string& path, const Intrinsics& k, double depth_scale);

}  // namespace ropecage::dataset
