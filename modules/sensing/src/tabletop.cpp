// The tabletop recipe with PCL: filters, support plane, clusters, normals.
// The only translation unit of the module that includes PCL's filters,
// segmentation and features (they are slow to compile).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numeric>
#include <sstream>
#include <unordered_map>

#include <pcl/common/common.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/filters/crop_box.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>

#include "ropecage/sensing/tabletop.hpp"

namespace ropecage::sensing {

using core::InputError;
using core::Stopwatch;
using Cloud = pcl::PointCloud<pcl::PointXYZ>;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// Voxel grid; PCL's VoxelGrid refuses leaves too small for the extent (int
/// index overflow) and returns its input — then a hashed grid is used
/// instead, with the same result (centroid per occupied voxel).
Cloud voxelGrid(const Cloud::ConstPtr& in, double leaf) {
  Eigen::Vector4f lo, hi;
  pcl::getMinMax3D(*in, lo, hi);
  const double nx = std::floor((hi[0] - lo[0]) / leaf) + 1, ny = std::floor((hi[1] - lo[1]) / leaf) + 1,
               nz = std::floor((hi[2] - lo[2]) / leaf) + 1;
  Cloud out;
  if (nx * ny * nz < static_cast<double>(std::numeric_limits<std::int32_t>::max())) {
    pcl::VoxelGrid<pcl::PointXYZ> vg;
    vg.setInputCloud(in);
    const float l = static_cast<float>(leaf);
    vg.setLeafSize(l, l, l);
    vg.filter(out);
    return out;
  }
  struct Acc {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    std::size_t first = 0;
  };
  std::unordered_map<std::uint64_t, Acc> cells;
  for (std::size_t i = 0; i < in->size(); ++i) {
    const auto& p = (*in)[i];
    const auto ix = static_cast<std::uint64_t>(std::floor((p.x - lo[0]) / leaf));
    const auto iy = static_cast<std::uint64_t>(std::floor((p.y - lo[1]) / leaf));
    const auto iz = static_cast<std::uint64_t>(std::floor((p.z - lo[2]) / leaf));
    Acc& a = cells[(ix * 2097152ULL + iy) * 2097152ULL + iz];
    if (a.n == 0) a.first = i;
    a.sum += Eigen::Vector3d(p.x, p.y, p.z);
    ++a.n;
  }
  std::vector<const Acc*> order;
  for (const auto& kv : cells) order.push_back(&kv.second);
  std::sort(order.begin(), order.end(), [](const Acc* a, const Acc* b) { return a->first < b->first; });
  for (const Acc* a : order) {
    const Eigen::Vector3d m = a->sum / a->n;
    out.push_back(pcl::PointXYZ(static_cast<float>(m.x()), static_cast<float>(m.y()), static_cast<float>(m.z())));
  }
  return out;
}

std::string fmtPercent(double x) {
  std::ostringstream s;
  s.precision(3);
  s << 100.0 * x << "%";
  return s.str();
}

}  // namespace

// ---------------------------------------------------------------- processing

void validateOptions(const CloudOptions& o) {
  auto fail = [](const std::string& what) { throw InputError("cloud options: " + what); };
  if (!o.up.allFinite() || !(o.up.norm() > 0)) fail("up must be a finite non-zero vector");
  if (o.min_points < 1) fail("min_points must be >= 1");
  if (o.crop.enabled && !(o.crop.min.array() < o.crop.max.array()).all()) fail("crop.min must be below crop.max on every axis");
  if (!(o.voxel_leaf >= 0) || !std::isfinite(o.voxel_leaf)) fail("voxel.leaf_size must be >= 0");
  // Upper bounds on every value that sizes an allocation or a loop (k nearest
  // neighbours per point, RANSAC iterations, threads).
  auto in = [&](long long v, long long lo, long long hi, const std::string& key) {
    if (v < lo || v > hi)
      fail(key + " must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "] (got " + std::to_string(v) + ")");
  };
  in(o.outlier_mean_k, 0, 1000, "outliers.mean_k");
  if (!(o.outlier_std_mul > 0)) fail("outliers.std_mul must be > 0");
  if (!(o.plane.distance_threshold > 0)) fail("plane.distance_threshold must be > 0");
  in(o.plane.max_iterations, 1, 1000000, "plane.max_iterations");
  if (!(o.plane.max_angle_deg > 0 && o.plane.max_angle_deg <= 90)) fail("plane.max_angle_deg must be in (0, 90]");
  if (o.plane.min_inliers < 3) fail("plane.min_inliers must be >= 3");
  if (!(o.plane.min_inlier_fraction >= 0 && o.plane.min_inlier_fraction <= 1)) fail("plane.min_inlier_fraction must be in [0, 1]");
  if (!(o.cluster.tolerance > 0)) fail("cluster.tolerance must be > 0");
  if (o.cluster.min_size < 1 || o.cluster.max_size < o.cluster.min_size) fail("cluster sizes need 1 <= min_size <= max_size");
  if (o.target != "largest" && o.target != "nearest_to_view_centre" && o.target != "index")
    fail("target.choice must be largest, nearest_to_view_centre or index (got '" + o.target + "')");
  if (o.target_index < 0) fail("target.index must be >= 0");
  in(o.normals.k, 3, 1000, "normals.k");
  in(o.normals.threads, 0, 256, "normals.threads");
}

CloudResult processViews(const std::vector<View>& views, const CloudOptions& options) {
  validateOptions(options);
  CloudResult r;
  r.up = options.up.normalized();
  Stopwatch sw;
  auto fail = [&](const std::string& msg) {
    r.ok = false;
    r.status = msg;
    r.points.clear();
    r.normals.clear();
    r.view_of_point.clear();
    return r;
  };
  const int nviews = static_cast<int>(views.size());
  std::vector<Cloud::Ptr> per_view(nviews);
  auto total = [&]() {
    int n = 0;
    for (const auto& c : per_view) n += static_cast<int>(c->size());
    return n;
  };
  auto tooFew = [&](const std::string& step, int n) {
    return "too few points after " + step + ": " + std::to_string(n) + " left, min_points = " +
           std::to_string(options.min_points);
  };

  // 1. Finite points.
  int n_in = 0;
  for (int v = 0; v < nviews; ++v) {
    per_view[v].reset(new Cloud);
    for (const Vec3& q : views[v].points) {
      ++n_in;
      const Vec3 p = views[v].sensor_pose * q;
      if (p.allFinite())
        per_view[v]->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())));
    }
  }
  r.filters.push_back({"finite", n_in, total()});
  if (n_in == 0) return fail("no points: the views hold 0 points");
  if (total() == 0) return fail("no valid points: all " + std::to_string(n_in) + " points are NaN or infinite");
  if (total() < options.min_points) return fail(tooFew("finite", total()));

  // 2. Crop box.
  if (options.crop.enabled) {
    const int before = total();
    for (auto& c : per_view) {
      pcl::CropBox<pcl::PointXYZ> box;
      box.setMin(Eigen::Vector4f(static_cast<float>(options.crop.min.x()), static_cast<float>(options.crop.min.y()),
                                 static_cast<float>(options.crop.min.z()), 1.f));
      box.setMax(Eigen::Vector4f(static_cast<float>(options.crop.max.x()), static_cast<float>(options.crop.max.y()),
                                 static_cast<float>(options.crop.max.z()), 1.f));
      box.setInputCloud(c);
      Cloud::Ptr out(new Cloud);
      box.filter(*out);
      c = out;
    }
    r.filters.push_back({"crop", before, total()});
    if (total() < options.min_points) return fail(tooFew("crop", total()));
  }
  r.timings.add("finite_crop", sw.elapsedMs());
  sw.reset();

  // 3. Voxel grid.
  if (options.voxel_leaf > 0) {
    const int before = total();
    for (auto& c : per_view) {
      if (c->empty()) continue;
      Cloud::Ptr out(new Cloud(voxelGrid(c, options.voxel_leaf)));
      c = out;
    }
    r.filters.push_back({"voxel_grid", before, total()});
    if (total() < options.min_points) return fail(tooFew("voxel_grid", total()));
  }
  r.timings.add("voxel_grid", sw.elapsedMs());
  sw.reset();

  // 4. Statistical outlier removal.
  if (options.outlier_mean_k > 0) {
    const int before = total();
    for (auto& c : per_view) {
      if (static_cast<int>(c->size()) <= options.outlier_mean_k) continue;  // too small to have statistics
      pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
      sor.setInputCloud(c);
      sor.setMeanK(options.outlier_mean_k);
      sor.setStddevMulThresh(options.outlier_std_mul);
      Cloud::Ptr out(new Cloud);
      sor.filter(*out);
      c = out;
    }
    r.filters.push_back({"outliers", before, total()});
    if (total() < options.min_points) return fail(tooFew("outliers", total()));
  }
  r.timings.add("outliers", sw.elapsedMs());
  sw.reset();

  // Merge the views, remembering where each point came from.
  Cloud::Ptr merged(new Cloud);
  std::vector<int> view_of;
  for (int v = 0; v < nviews; ++v) {
    *merged += *per_view[v];
    view_of.insert(view_of.end(), per_view[v]->size(), v);
  }
  merged->width = static_cast<std::uint32_t>(merged->size());
  merged->height = 1;
  merged->is_dense = true;
  const int n_merged = static_cast<int>(merged->size());

  // 5. Support plane.
  std::string plane_note;
  std::vector<int> keep(n_merged);
  std::iota(keep.begin(), keep.end(), 0);
  if (options.plane.enabled) {
    pcl::SACSegmentation<pcl::PointXYZ> seg;
    seg.setOptimizeCoefficients(true);
    const bool constrained = options.plane.max_angle_deg < 90;
    seg.setModelType(constrained ? pcl::SACMODEL_PERPENDICULAR_PLANE : pcl::SACMODEL_PLANE);
    seg.setMethodType(pcl::SAC_RANSAC);
    seg.setDistanceThreshold(options.plane.distance_threshold);
    seg.setMaxIterations(options.plane.max_iterations);
    if (constrained) {
      seg.setAxis(r.up.cast<float>());
      seg.setEpsAngle(options.plane.max_angle_deg * kPi / 180.0);
    }
    seg.setInputCloud(merged);
    pcl::PointIndices inliers;
    pcl::ModelCoefficients coeff;
    seg.segment(inliers, coeff);
    const int need = std::max(options.plane.min_inliers,
                              static_cast<int>(std::ceil(options.plane.min_inlier_fraction * n_merged)));
    const int ninl = static_cast<int>(inliers.indices.size());
    if (coeff.values.size() == 4 && ninl >= need) {
      Eigen::Vector3d n(coeff.values[0], coeff.values[1], coeff.values[2]);
      double d = coeff.values[3];
      const double len = n.norm();
      n /= len;
      d /= len;
      // Towards the sensors.
      double side = 0;
      for (const View& v : views) side += n.dot(v.sensorOrigin()) + d;
      if (side < 0) {
        n = -n;
        d = -d;
      }
      // A support plane carries the object: (almost) nothing clearly below
      // it. "Clearly": more than 3 inlier distances, so the sensor noise's
      // tails on the plane itself do not count.
      const double thr = options.plane.distance_threshold;
      int below = 0, above = 0;
      std::vector<int> above_idx;
      for (int i = 0; i < n_merged; ++i) {
        const auto& p = (*merged)[i];
        const double h = n.dot(Eigen::Vector3d(p.x, p.y, p.z)) + d;
        if (h > thr) {
          ++above;
          above_idx.push_back(i);
        } else if (h < -3 * thr) {
          ++below;
        }
      }
      constexpr double kMaxBelow = 0.05;
      if (below > kMaxBelow * (below + above)) {
        plane_note = "the best plane (" + std::to_string(ninl) + " inliers) has " +
                     fmtPercent(static_cast<double>(below) / (below + above)) +
                     " of the other points more than " + std::to_string(static_cast<int>(std::lround(3000 * thr))) +
                     " mm below it, so it is not a support plane";
      } else {
        r.plane_found = true;
        r.plane_inliers = ninl;
        r.up = n;
        r.ground_height = -d;
        r.plane = Eigen::Vector4d(n.x(), n.y(), n.z(), d);
        r.filters.push_back({"plane", n_merged, n_merged - ninl});
        r.filters.push_back({"below_plane", n_merged - ninl, above});
        keep = std::move(above_idx);
        if (keep.empty())
          return fail("nothing above the support plane: all " + std::to_string(n_merged) + " points are on or below it");
      }
    } else {
      plane_note = coeff.values.size() == 4 ? "the best plane has " + std::to_string(ninl) + " inliers, " +
                                                  std::to_string(need) + " needed"
                                            : "RANSAC found no plane";
    }
  } else {
    plane_note = "plane search disabled";
  }
  r.timings.add("plane", sw.elapsedMs());
  sw.reset();

  // 6. Euclidean clustering of what is left.
  Cloud::Ptr rest(new Cloud);
  std::vector<int> rest_view;
  rest->reserve(keep.size());
  for (int i : keep) {
    rest->push_back((*merged)[i]);
    rest_view.push_back(view_of[i]);
  }
  std::vector<pcl::PointIndices> clusters;
  {
    pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
    tree->setInputCloud(rest);
    pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
    ec.setClusterTolerance(options.cluster.tolerance);
    ec.setMinClusterSize(options.cluster.min_size);
    ec.setMaxClusterSize(options.cluster.max_size);
    ec.setSearchMethod(tree);
    ec.setInputCloud(rest);
    ec.extract(clusters);
  }
  for (auto& c : clusters) std::sort(c.indices.begin(), c.indices.end());
  std::stable_sort(clusters.begin(), clusters.end(), [](const pcl::PointIndices& a, const pcl::PointIndices& b) {
    if (a.indices.size() != b.indices.size()) return a.indices.size() > b.indices.size();
    return a.indices.front() < b.indices.front();
  });
  int clustered = 0;
  for (const auto& c : clusters) {
    r.cluster_sizes.push_back(static_cast<int>(c.indices.size()));
    clustered += static_cast<int>(c.indices.size());
  }
  r.filters.push_back({"cluster", static_cast<int>(rest->size()), clustered});
  r.timings.add("cluster", sw.elapsedMs());
  sw.reset();
  if (clusters.empty())
    return fail("no object: no cluster of at least " + std::to_string(options.cluster.min_size) + " points " +
                (r.plane_found ? "above the support plane" : "in the cloud") + " (" + std::to_string(rest->size()) +
                " points left)");

  // 7. Target.
  int chosen = 0;
  if (options.target == "index") {
    if (options.target_index >= static_cast<int>(clusters.size()))
      return fail("target index " + std::to_string(options.target_index) + " out of range: " +
                  std::to_string(clusters.size()) + " clusters");
    chosen = options.target_index;
  } else if (options.target == "nearest_to_view_centre") {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < clusters.size(); ++c) {
      Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
      for (int i : clusters[c].indices) centroid += (*rest)[i].getVector3fMap().cast<double>();
      centroid /= static_cast<double>(clusters[c].indices.size());
      double dist = 0;
      for (const View& v : views) {
        const Eigen::Vector3d a = v.opticalAxis(), w = centroid - v.sensorOrigin();
        dist += (w - w.dot(a) * a).norm();
      }
      if (dist < best) {
        best = dist;
        chosen = static_cast<int>(c);
      }
    }
  }
  r.chosen_cluster = chosen;
  const auto& idx = clusters[chosen].indices;
  if (static_cast<int>(idx.size()) < options.min_points)
    return fail("too few points in the chosen cluster: " + std::to_string(idx.size()) + ", min_points = " +
                std::to_string(options.min_points));

  // 8. Normals towards each point's own sensor.
  Cloud::Ptr object(new Cloud);
  std::vector<int> object_view;
  for (int i : idx) {
    object->push_back((*rest)[i]);
    object_view.push_back(rest_view[i]);
  }
  pcl::PointCloud<pcl::Normal> normals;
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  tree->setInputCloud(object);
  {
    pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> ne(static_cast<unsigned>(options.normals.threads));
    ne.setInputCloud(object);
    ne.setSearchMethod(tree);
    ne.setKSearch(std::min(options.normals.k, static_cast<int>(object->size())));
    ne.compute(normals);
  }
  for (std::size_t i = 0; i < object->size(); ++i) {
    const auto& nn = normals[i];
    Eigen::Vector3d n(nn.normal_x, nn.normal_y, nn.normal_z);
    if (!n.allFinite() || !(n.norm() > 0.5)) continue;
    const Eigen::Vector3d p = (*object)[i].getVector3fMap().cast<double>();
    if (n.dot(views[object_view[i]].sensorOrigin() - p) < 0) n = -n;
    r.points.push_back(p);
    r.normals.push_back(n.normalized());
    r.view_of_point.push_back(object_view[i]);
  }
  r.filters.push_back({"normals", static_cast<int>(object->size()), static_cast<int>(r.points.size())});
  if (static_cast<int>(r.points.size()) < options.min_points)
    return fail("too few points in the chosen cluster: " + std::to_string(r.points.size()) + " with a normal, min_points = " +
                std::to_string(options.min_points));

  // Mean spacing (nearest neighbour).
  {
    double sum = 0;
    int n = 0;
    std::vector<int> k_idx(2);
    std::vector<float> k_d2(2);
    for (std::size_t i = 0; i < object->size(); ++i)
      if (tree->nearestKSearch((*object)[i], 2, k_idx, k_d2) == 2) {
        sum += std::sqrt(k_d2[1]);
        ++n;
      }
    r.mean_spacing = n > 0 ? sum / n : 0;
  }
  r.timings.add("normals", sw.elapsedMs());

  if (!r.plane_found) {
    double lo = std::numeric_limits<double>::infinity();
    for (const Vec3& p : r.points) lo = std::min(lo, r.up.dot(p));
    r.ground_height = lo;
    r.plane = Eigen::Vector4d(r.up.x(), r.up.y(), r.up.z(), -lo);
    r.status = "ok; no support plane found (" + plane_note +
               "): up from options, ground at the object's lowest point";
  } else {
    r.status = "ok";
  }
  r.ok = true;
  return r;
}

}  // namespace ropecage::sensing
