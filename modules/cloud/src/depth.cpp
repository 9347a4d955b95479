// ropecage/cloud/depth.cpp — depth images with OpenCV (imgcodecs for the
// 16-bit PNGs, rgbd's depthTo3d for the back-projection). The only
// translation unit that includes OpenCV.
#include <cmath>
#include <limits>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/rgbd/depth.hpp>

#include "ropecage/cloud/io.hpp"
#include "ropecage/cloud/view.hpp"

namespace ropecage::cloud {

using core::InputError;

int View::finitePoints() const {
  int n = 0;
  for (const Vec3& p : points) n += p.allFinite() ? 1 : 0;
  return n;
}

View depthToView(const DepthImage& image, const PinholeIntrinsics& K, const Eigen::Isometry3d& sensor_pose,
                 const std::string& name) {
  if (!(K.fx > 0) || !(K.fy > 0) || !std::isfinite(K.cx) || !std::isfinite(K.cy))
    throw InputError("depth image '" + name + "': intrinsics need fx, fy > 0 and finite cx, cy");
  if (image.width != K.width || image.height != K.height)
    throw InputError("depth image '" + name + "' is " + std::to_string(image.width) + "x" +
                     std::to_string(image.height) + " but the intrinsics are for " + std::to_string(K.width) + "x" +
                     std::to_string(K.height));
  if (image.depth.size() != static_cast<std::size_t>(image.width) * image.height)
    throw InputError("depth image '" + name + "': pixel count does not match its size");
  if (!(image.depth_scale > 0)) throw InputError("depth image '" + name + "': depth_scale must be > 0");
  View view;
  view.name = name;
  view.width = image.width;
  view.height = image.height;
  view.sensor_pose = sensor_pose;
  if (image.depth.empty()) return view;
  const cv::Mat raw(image.height, image.width, CV_16UC1, const_cast<std::uint16_t*>(image.depth.data()));
  cv::Mat metres, xyz;
  cv::rgbd::rescaleDepth(raw, CV_32F, metres, 1.0 / image.depth_scale);  // 0 → NaN
  const cv::Matx33f Km(static_cast<float>(K.fx), 0, static_cast<float>(K.cx), 0, static_cast<float>(K.fy),
                       static_cast<float>(K.cy), 0, 0, 1);
  cv::rgbd::depthTo3d(metres, Km, xyz);
  view.points.resize(image.depth.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int v = 0; v < image.height; ++v)
    for (int u = 0; u < image.width; ++u) {
      const cv::Vec3f& p = xyz.at<cv::Vec3f>(v, u);
      Vec3& out = view.points[static_cast<std::size_t>(v) * image.width + u];
      const Vec3 q(p[0], p[1], p[2]);
      out = (image.depth[static_cast<std::size_t>(v) * image.width + u] == 0 || !q.allFinite())
                ? Vec3::Constant(nan)
                : Vec3(sensor_pose * q);
    }
  return view;
}

DepthImage loadDepthPng(const std::string& path, double depth_scale) {
  if (!(depth_scale > 0)) throw InputError("depth image '" + path + "': depth_scale must be > 0");
  cv::Mat img;
  try {
    img = cv::imread(path, cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR);
  } catch (const cv::Exception& e) {
    throw InputError("depth image '" + path + "': " + e.what());
  }
  if (img.empty()) throw InputError("depth image '" + path + "': cannot read it (missing or not an image)");
  if (img.type() != CV_16UC1)
    throw InputError("depth image '" + path + "': expected a single-channel 16-bit image (got " +
                     std::to_string(img.channels()) + " channel(s) of " + std::to_string(img.elemSize1() * 8) +
                     " bits)");
  DepthImage d;
  d.width = img.cols;
  d.height = img.rows;
  d.depth_scale = depth_scale;
  d.depth.resize(static_cast<std::size_t>(img.cols) * img.rows);
  for (int v = 0; v < img.rows; ++v)
    for (int u = 0; u < img.cols; ++u) d.depth[static_cast<std::size_t>(v) * img.cols + u] = img.at<std::uint16_t>(v, u);
  return d;
}

void saveDepthPng(const std::string& path, const DepthImage& image) {
  if (image.depth.size() != static_cast<std::size_t>(image.width) * image.height || image.depth.empty())
    throw InputError("depth image '" + path + "': nothing to write or size mismatch");
  const cv::Mat raw(image.height, image.width, CV_16UC1, const_cast<std::uint16_t*>(image.depth.data()));
  bool ok = false;
  try {
    ok = cv::imwrite(path, raw);
  } catch (const cv::Exception& e) {
    throw InputError("depth image '" + path + "': " + e.what());
  }
  if (!ok) throw InputError("depth image '" + path + "': cannot write it");
}

}  // namespace ropecage::cloud
