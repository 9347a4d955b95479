// ropecage/sensing/depth_png.hpp — 16-bit depth PNGs (the Kinect / RealSense
// convention: one unsigned 16-bit value per pixel, 0 = no measurement, in
// units of depth_scale metres, usually 1 mm) through OpenCV's imgcodecs,
// singly or as a folder with frame-YAML sidecars (frame_yaml.hpp).
// Every failure throws core::InputError whose message starts with the path.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ropecage/sensing/view.hpp"

namespace ropecage::sensing {

/// A 16-bit single-channel PNG as a depth frame with the given intrinsics
/// and scale (everything else default). Throws when the file cannot be
/// decoded, is not 16-bit single-channel, or its size differs from the
/// intrinsics. Values > 32767 (not representable in depth_frame_t) become 0
/// (missing); *clipped counts them.
DepthFrame readDepthPng(const std::string& path, const Intrinsics& intrinsics, double depth_scale,
                        int* clipped = nullptr);
/// Writes frame.depth as a 16-bit PNG.
void writeDepthPng(const std::string& path, const DepthFrame& frame);

struct DepthFolderOptions {
  std::string intrinsics_yaml;        ///< empty: DIR/intrinsics.yaml if present (else every frame needs a sidecar with intrinsics)
  std::int64_t start_utime = 0;       ///< utime of frame i without a sidecar utime: start + i·period
  std::int64_t period_us = 33333;
  std::string frame_name = "camera";  ///< used unless a sidecar gives frame_name
};
/// Every *.png in `dir` (sorted by name), each with an optional sidecar
/// <stem>.yaml. Without sidecars: identity pose, seq = index. Throws when
/// the folder has no PNG, a PNG is corrupt, intrinsics are missing.
std::vector<DepthFrame> importDepthFolder(const std::string& dir, const DepthFolderOptions& options = {});

/// Writes DIR/<seq, 6 digits>.png and DIR/<seq>.yaml (every key), creating
/// DIR. Returns the PNG path.
std::string writeFrameFiles(const std::string& dir, const DepthFrame& frame);
/// writeFrameFiles for every frame, plus DIR/intrinsics.yaml from the first frame.
void writeFrameFolder(const std::string& dir, const std::vector<DepthFrame>& frames);

}  // namespace ropecage::sensing
