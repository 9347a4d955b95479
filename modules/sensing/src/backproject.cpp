// Back-projection with OpenCV (the only translation unit of the module that
// includes OpenCV's rgbd module).
#include "ropecage/sensing/backproject.hpp"

#include <limits>

#include <opencv2/core.hpp>
#include <opencv2/rgbd/depth.hpp>

namespace ropecage::sensing {

View backProject(const DepthFrame& frame, const std::string& name) {
  frame.validate(name);
  const Intrinsics& K = frame.intrinsics;
  View view;
  view.name = name;
  view.width = K.width;
  view.height = K.height;
  view.sensor_pose = frame.sensor_pose;
  view.intrinsics = K;
  view.utime = frame.utime;
  view.seq = frame.seq;
  view.frame_name = frame.frame_name;
  const cv::Mat raw(K.height, K.width, CV_16UC1, const_cast<std::uint16_t*>(frame.depth.data()));
  cv::Mat metres, xyz;
  cv::rgbd::rescaleDepth(raw, CV_32F, metres, 1.0 / frame.depth_scale);  // 0 → NaN
  const cv::Matx33f Km(static_cast<float>(K.fx), 0, static_cast<float>(K.cx), 0, static_cast<float>(K.fy),
                       static_cast<float>(K.cy), 0, 0, 1);
  cv::rgbd::depthTo3d(metres, Km, xyz);
  view.points.resize(frame.depth.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u) {
      const size_t i = static_cast<size_t>(v) * K.width + u;
      const cv::Vec3f& p = xyz.at<cv::Vec3f>(v, u);
      const Vec3 q(p[0], p[1], p[2]);
      view.points[i] = frame.depth[i] == 0 || !q.allFinite() ? Vec3::Constant(nan) : q;
    }
  return view;
}

View dropMissing(const View& view) {
  View out = view;
  out.points.clear();
  out.rgb.clear();
  for (size_t i = 0; i < view.points.size(); ++i) {
    if (!view.points[i].allFinite()) continue;
    out.points.push_back(view.points[i]);
    if (!view.rgb.empty()) out.rgb.push_back(view.rgb[i]);
  }
  out.width = static_cast<int>(out.points.size());
  out.height = out.points.empty() ? 0 : 1;
  return out;
}

}  // namespace ropecage::sensing
