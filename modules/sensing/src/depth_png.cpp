// 16-bit depth PNGs (OpenCV imgcodecs): reading, writing, folders with YAML
// sidecars. The only translation unit of the module that includes imgcodecs.
#include <algorithm>
#include <cstdio>
#include <filesystem>

#include <spdlog/spdlog.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "ropecage/sensing/depth_png.hpp"
#include "ropecage/sensing/frame_yaml.hpp"

namespace ropecage::sensing {

using core::InputError;
namespace fs = std::filesystem;

namespace {

std::string describe(const cv::Mat& m) {
  const int depth = m.depth();
  const char* bits = depth == CV_8U ? "8-bit" : depth == CV_16U ? "16-bit" : depth == CV_16S ? "signed 16-bit"
                     : depth == CV_32F ? "32-bit float" : "unusual depth";
  return std::string(bits) + ", " + std::to_string(m.channels()) + " channel(s)";
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

}  // namespace

DepthFrame readDepthPng(const std::string& path, const Intrinsics& intrinsics, double depth_scale, int* clipped) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(path + ": no such file");
  if (fs::file_size(path, ec) == 0) throw InputError(path + ": empty file, not a PNG");
  cv::Mat image;
  try {
    image = cv::imread(path, cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR);
  } catch (const cv::Exception& e) {
    throw InputError(path + ": cannot decode the image (" + e.msg + ")");
  }
  if (image.empty()) throw InputError(path + ": cannot decode the image (corrupt or not a PNG)");
  if (image.type() != CV_16UC1)
    throw InputError(path + ": not a 16-bit single-channel depth image (" + describe(image) + ")");
  intrinsics.validate(path + ": intrinsics");
  if (image.cols != intrinsics.width || image.rows != intrinsics.height)
    throw InputError(path + ": image is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                     " but the intrinsics say " + std::to_string(intrinsics.width) + "x" +
                     std::to_string(intrinsics.height));
  DepthFrame f;
  f.intrinsics = intrinsics;
  f.depth_scale = depth_scale;
  f.depth.resize(static_cast<size_t>(image.cols) * image.rows);
  int over = 0;
  for (int v = 0; v < image.rows; ++v) {
    const auto* row = image.ptr<std::uint16_t>(v);
    for (int u = 0; u < image.cols; ++u) {
      std::uint16_t d = row[u];
      if (d > 32767) {
        d = 0;
        ++over;
      }
      f.depth[static_cast<size_t>(v) * image.cols + u] = d;
    }
  }
  if (clipped) *clipped = over;
  return f;
}

void writeDepthPng(const std::string& path, const DepthFrame& frame) {
  const Intrinsics& k = frame.intrinsics;
  k.validate(path);
  if (frame.depth.size() != static_cast<size_t>(k.width) * k.height)
    throw InputError(path + ": frame has " + std::to_string(frame.depth.size()) + " depth values for " +
                     std::to_string(k.width) + "x" + std::to_string(k.height));
  const cv::Mat image(k.height, k.width, CV_16UC1, const_cast<std::uint16_t*>(frame.depth.data()));
  bool ok = false;
  try {
    ok = cv::imwrite(path, image, {cv::IMWRITE_PNG_COMPRESSION, 6});
  } catch (const cv::Exception& e) {
    throw InputError(path + ": cannot write the PNG (" + e.msg + ")");
  }
  if (!ok) throw InputError(path + ": cannot write the PNG");
}

std::vector<DepthFrame> importDepthFolder(const std::string& dir, const DepthFolderOptions& options) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir + ": no such directory");
  std::vector<fs::path> pngs;
  for (const auto& entry : fs::directory_iterator(dir, ec))
    if (entry.is_regular_file() && lower(entry.path().extension().string()) == ".png") pngs.push_back(entry.path());
  if (ec) throw InputError(dir + ": cannot list the directory (" + ec.message() + ")");
  if (pngs.empty()) throw InputError(dir + ": no .png depth images in the directory");
  std::sort(pngs.begin(), pngs.end());

  std::optional<Intrinsics> shared;
  double shared_scale = 0.001;
  std::string intrinsics_path = options.intrinsics_yaml;
  if (intrinsics_path.empty() && fs::is_regular_file(fs::path(dir) / "intrinsics.yaml"))
    intrinsics_path = (fs::path(dir) / "intrinsics.yaml").string();
  if (!intrinsics_path.empty()) {
    const FrameMeta m = loadFrameMeta(intrinsics_path);
    if (!m.intrinsics) throw InputError(intrinsics_path + ": needs width, height, fx, fy, cx, cy");
    shared = m.intrinsics;
    if (m.depth_scale) shared_scale = *m.depth_scale;
  }

  std::vector<DepthFrame> frames;
  for (size_t i = 0; i < pngs.size(); ++i) {
    const fs::path& png = pngs[i];
    fs::path sidecar = png;
    sidecar.replace_extension(".yaml");
    FrameMeta meta;
    if (fs::is_regular_file(sidecar)) meta = loadFrameMeta(sidecar.string());
    const std::optional<Intrinsics> k = meta.intrinsics ? meta.intrinsics : shared;
    if (!k)
      throw InputError(png.string() + ": no intrinsics (give an intrinsics YAML, DIR/intrinsics.yaml or a sidecar " +
                       sidecar.filename().string() + ")");
    int clipped = 0;
    DepthFrame f = readDepthPng(png.string(), *k, meta.depth_scale.value_or(shared_scale), &clipped);
    if (clipped > 0)
      spdlog::warn("{}: {} pixel(s) deeper than 32767 depth units dropped (depth_frame_t holds int16)", png.string(),
                   clipped);
    f.utime = meta.utime.value_or(options.start_utime + static_cast<std::int64_t>(i) * options.period_us);
    f.seq = meta.seq.value_or(static_cast<std::int64_t>(i));
    f.frame_name = meta.frame_name.value_or(options.frame_name);
    if (meta.sensor_pose) f.sensor_pose = *meta.sensor_pose;
    frames.push_back(std::move(f));
  }
  return frames;
}

std::string writeFrameFiles(const std::string& dir, const DepthFrame& frame) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) throw InputError(dir + ": cannot create the directory");
  char stem[32];
  std::snprintf(stem, sizeof stem, "%06lld", static_cast<long long>(frame.seq));
  const std::string png = (fs::path(dir) / (std::string(stem) + ".png")).string();
  writeDepthPng(png, frame);
  writeTextFile((fs::path(dir) / (std::string(stem) + ".yaml")).string(), frameMetaYaml(frameMetaOf(frame)));
  return png;
}

void writeFrameFolder(const std::string& dir, const std::vector<DepthFrame>& frames) {
  for (const auto& f : frames) writeFrameFiles(dir, f);
  if (frames.empty()) return;
  FrameMeta shared;
  shared.intrinsics = frames.front().intrinsics;
  shared.depth_scale = frames.front().depth_scale;
  writeTextFile((fs::path(dir) / "intrinsics.yaml").string(), frameMetaYaml(shared));
}

}  // namespace ropecage::sensing
