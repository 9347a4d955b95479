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
#include <pcl/segmentation/extract_polygonal_prism_data.h>
#include <pcl/segmentation/sac_segmentation.h>
#include <pcl/surface/convex_hull.h>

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

std::string fmtLength(double metres) {
  std::ostringstream s;
  s.precision(3);
  if (metres < 1.0)
    s << 100.0 * metres << " cm";
  else
    s << metres << " m";
  return s.str();
}

/// Signed height of `p` above the oriented plane (n, d): n·p + d.
double height(const Eigen::Vector4d& plane, const pcl::PointXYZ& p) {
  return plane[0] * p.x + plane[1] * p.y + plane[2] * p.z + plane[3];
}

/// Mean sensor position of the views.
Eigen::Vector3d meanSensor(const std::vector<View>& views) {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (const View& v : views) s += v.sensorOrigin();
  return views.empty() ? s : Eigen::Vector3d(s / static_cast<double>(views.size()));
}

/// Euclidean clusters of `cloud`, sorted largest first (ties: lowest first index), indices sorted.
std::vector<pcl::PointIndices> euclideanClusters(const Cloud::ConstPtr& cloud, double tolerance, int min_size,
                                                 int max_size) {
  std::vector<pcl::PointIndices> clusters;
  if (cloud->empty()) return clusters;
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  tree->setInputCloud(cloud);
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setClusterTolerance(tolerance);
  ec.setMinClusterSize(min_size);
  ec.setMaxClusterSize(max_size);
  ec.setSearchMethod(tree);
  ec.setInputCloud(cloud);
  ec.extract(clusters);
  for (auto& c : clusters) std::sort(c.indices.begin(), c.indices.end());
  std::stable_sort(clusters.begin(), clusters.end(), [](const pcl::PointIndices& a, const pcl::PointIndices& b) {
    if (a.indices.size() != b.indices.size()) return a.indices.size() > b.indices.size();
    return a.indices.front() < b.indices.front();
  });
  return clusters;
}

/// The 2-D convex hull (pcl::ConvexHull) of `indices` of `cloud` projected onto `plane`.
Cloud::Ptr footprintHull(const Cloud::ConstPtr& cloud, const std::vector<int>& indices, const Eigen::Vector4d& plane) {
  Cloud::Ptr projected(new Cloud);
  projected->reserve(indices.size());
  const Eigen::Vector3d n = plane.head<3>();
  for (int i : indices) {
    const Eigen::Vector3d p = (*cloud)[i].getVector3fMap().cast<double>();
    const Eigen::Vector3d q = p - (n.dot(p) + plane[3]) * n;
    projected->push_back(pcl::PointXYZ(static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z())));
  }
  Cloud::Ptr hull(new Cloud);
  if (projected->size() < 3) return hull;
  pcl::ConvexHull<pcl::PointXYZ> ch;
  ch.setInputCloud(projected);
  ch.setDimension(2);
  ch.reconstruct(*hull);
  return hull;
}

/// Indices of `cloud` inside the prism over `hull` (pcl::ExtractPolygonalPrismData), at any
/// height in [-max_height, max_height] (the sign is taken from the oriented plane afterwards).
std::vector<int> prism(const Cloud::ConstPtr& cloud, const Cloud::ConstPtr& hull, double max_height) {
  std::vector<int> out;
  if (hull->size() < 3) return out;
  pcl::ExtractPolygonalPrismData<pcl::PointXYZ> ex;
  ex.setInputCloud(cloud);
  ex.setInputPlanarHull(hull);
  ex.setHeightLimits(-max_height, max_height);
  pcl::PointIndices idx;
  ex.segment(idx);
  out.assign(idx.indices.begin(), idx.indices.end());
  std::sort(out.begin(), out.end());
  return out;
}

struct SupportSearch {
  std::vector<PlaneCandidate> candidates;
  std::vector<std::vector<int>> inliers;  ///< per candidate, into the merged cloud
  int chosen = -1;
  std::string note;                       ///< why none was chosen
};

/// The largest planes, one after the other, and the one that carries objects.
SupportSearch findSupportPlane(const Cloud::Ptr& merged, const std::vector<View>& views, const CloudOptions& options) {
  const PlaneOptions& po = options.plane;
  SupportSearch out;
  const double thr = po.distance_threshold;
  const double leaf = std::max(po.search_leaf, options.voxel_leaf);
  Cloud::Ptr coarse = po.search_leaf > 0 && po.search_leaf > options.voxel_leaf ? Cloud::Ptr(new Cloud(voxelGrid(merged, leaf)))
                                                                                : Cloud::Ptr(new Cloud(*merged));
  const Eigen::Vector3d sensor = meanSensor(views);
  const int n_merged = static_cast<int>(merged->size());
  const int need = std::max(po.min_inliers, static_cast<int>(std::ceil(po.min_inlier_fraction * n_merged)));
  const bool constrained = options.up_given && po.max_angle_deg < 90;
  std::vector<char> taken(n_merged, 0);  // inlier of an earlier candidate
  for (int k = 0; k < po.max_planes && coarse->size() >= 3; ++k) {
    pcl::SACSegmentation<pcl::PointXYZ> seg;
    seg.setOptimizeCoefficients(true);
    seg.setModelType(constrained ? pcl::SACMODEL_PERPENDICULAR_PLANE : pcl::SACMODEL_PLANE);
    seg.setMethodType(pcl::SAC_RANSAC);
    seg.setDistanceThreshold(std::max(thr, 0.5 * leaf));
    seg.setMaxIterations(po.max_iterations);
    if (constrained) {
      seg.setAxis(options.up.normalized().cast<float>());
      seg.setEpsAngle(po.max_angle_deg * kPi / 180.0);
    }
    seg.setInputCloud(coarse);
    pcl::PointIndices coarse_inl;
    pcl::ModelCoefficients coeff;
    seg.segment(coarse_inl, coeff);
    if (coeff.values.size() != 4 || coarse_inl.indices.size() < 3) break;
    Eigen::Vector3d n(coeff.values[0], coeff.values[1], coeff.values[2]);
    double d = coeff.values[3];
    const double len = n.norm();
    if (!(len > 0)) break;
    n /= len;
    d /= len;
    if (n.dot(sensor) + d < 0) {  // towards the sensors
      n = -n;
      d = -d;
    }
    PlaneCandidate pc;
    pc.plane = Eigen::Vector4d(n.x(), n.y(), n.z(), d);
    std::vector<int> inl;
    for (int i = 0; i < n_merged; ++i)
      if (!taken[i] && std::abs(height(pc.plane, (*merged)[i])) <= thr) inl.push_back(i);
    pc.inliers = static_cast<int>(inl.size());
    {  // the next candidate from what is left
      std::vector<char> drop(coarse->size(), 0);
      for (int i : coarse_inl.indices) drop[i] = 1;
      Cloud::Ptr left(new Cloud);
      for (std::size_t i = 0; i < coarse->size(); ++i)
        if (!drop[i]) left->push_back((*coarse)[i]);
      coarse = left;
    }
    if (pc.inliers < need) {
      pc.verdict = "too small: " + std::to_string(pc.inliers) + " inliers, " + std::to_string(need) + " needed";
      out.candidates.push_back(pc);
      out.inliers.push_back({});
      break;  // the next ones are smaller still
    }
    for (int i : inl) taken[i] = 1;
    out.candidates.push_back(pc);
    out.inliers.push_back(std::move(inl));
  }
  // Judge each: points below it inside its footprint, objects standing on it.
  for (std::size_t k = 0; k < out.candidates.size(); ++k) {
    PlaneCandidate& pc = out.candidates[k];
    if (!pc.verdict.empty()) continue;
    const Cloud::Ptr hull = footprintHull(merged, out.inliers[k], pc.plane);
    const std::vector<int> in = prism(merged, hull, options.workspace.max_height);
    int below = 0, above = 0;
    Cloud::Ptr up_pts(new Cloud);
    for (int i : in) {
      // Not excluding the other candidates' inliers: planar patches of the objects themselves are candidates too.
      const double h = height(pc.plane, (*merged)[i]);
      if (h < -3 * thr) {
        ++below;
      } else if (h > thr) {
        ++above;
        up_pts->push_back((*merged)[i]);
      }
    }
    pc.below_fraction = below + above > 0 ? static_cast<double>(below) / (below + above) : 0.0;
    if (pc.below_fraction > po.max_below_fraction) {
      pc.verdict = "points below it: " + fmtPercent(pc.below_fraction) + " of its footprint's points more than " +
                   fmtLength(3 * thr) + " below it";
      continue;
    }
    // The footprint's width: the diagonal of its bounding box in plane coordinates (u, v).
    const Eigen::Vector3d nrm = pc.plane.head<3>();
    const Eigen::Vector3d u = nrm.unitOrthogonal(), v = nrm.cross(u);
    auto inPlaneWidth = [&](const Cloud& cl, const std::vector<int>* idx) {
      Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
      const std::size_t n = idx ? idx->size() : cl.size();
      for (std::size_t j = 0; j < n; ++j) {
        const Eigen::Vector3d p = cl[idx ? (*idx)[j] : j].getVector3fMap().cast<double>();
        const Eigen::Vector2d q(u.dot(p), v.dot(p));
        lo = lo.cwiseMin(q);
        hi = hi.cwiseMax(q);
      }
      return n ? (hi - lo).norm() : 0.0;
    };
    const double footprint_width = inPlaneWidth(*hull, nullptr);
    // Object-sized clusters (coarse) whose lowest point touches the plane and that the footprint is
    // wider than (a flat patch of an object does not carry the rest of it).
    Cloud::Ptr c = leaf > options.voxel_leaf && !up_pts->empty() ? Cloud::Ptr(new Cloud(voxelGrid(up_pts, leaf))) : up_pts;
    const auto clusters = euclideanClusters(c, std::max(options.cluster.tolerance, 1.5 * leaf), 3,
                                            std::numeric_limits<int>::max());
    for (const auto& cl : clusters) {
      Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
      double lowest = std::numeric_limits<double>::infinity();
      for (int i : cl.indices) {
        const Eigen::Vector3d p = (*c)[i].getVector3fMap().cast<double>();
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
        lowest = std::min(lowest, height(pc.plane, (*c)[i]));
      }
      const double extent = (hi - lo).norm();
      if (extent < options.cluster.min_extent || extent > options.cluster.max_extent) continue;
      const bool stands = lowest <= po.contact_height &&
                          footprint_width >= po.min_support_ratio * inPlaneWidth(*c, &cl.indices);
      (stands ? pc.object_points : pc.floating_points) += static_cast<int>(cl.indices.size());
    }
    pc.verdict = pc.object_points > 0    ? "carries objects"
                 : pc.floating_points > 0 ? "nothing stands on it (" + std::to_string(pc.floating_points) +
                                                " points of object-sized clusters above it do not touch it or are wider)"
                                          : "carries nothing";
  }
  int best = -1;
  for (std::size_t k = 0; k < out.candidates.size(); ++k) {
    const PlaneCandidate& pc = out.candidates[k];
    if (pc.verdict != "carries objects") continue;
    if (best < 0 || pc.object_points > out.candidates[best].object_points) best = static_cast<int>(k);
  }
  // Nothing stands anywhere: the largest plane with nothing object-sized above it (the errors then say
  // what is there: nothing, an empty workspace, clusters too small); never one with floating objects.
    // It must also hold most of the frame (a table seen alone), so that a flat patch of an object is never taken.
    for (std::size_t k = 0; k < out.candidates.size() && best < 0; ++k)
      if (out.candidates[k].verdict == "carries nothing" && 2 * out.candidates[k].inliers >= n_merged)
        best = static_cast<int>(k);
  if (best >= 0) {
    out.chosen = best;
    out.candidates[best].verdict = "support";
    return out;
  }
  if (out.candidates.empty()) {
    out.note = "RANSAC found no plane";
  } else if (out.candidates.size() == 1 && out.candidates[0].verdict.rfind("too small", 0) == 0) {
    out.note = "the best plane has " + std::to_string(out.candidates[0].inliers) + " inliers, " + std::to_string(need) +
               " needed";
  } else {
    out.note = "none of the " + std::to_string(out.candidates.size()) + " largest planes can carry an object (";
    for (std::size_t k = 0; k < out.candidates.size(); ++k)
      out.note += (k ? "; " : "") + std::to_string(out.candidates[k].inliers) + " inliers, " + out.candidates[k].verdict;
    out.note += ")";
  }
  return out;
}

/// Indices (of `merged`) of `above` (points above the plane) that are over the plane's footprint, up to max_height.
std::vector<int> workspace(const Cloud::Ptr& merged, const std::vector<int>& inliers, const Eigen::Vector4d& plane,
                           const std::vector<int>& above, const CloudOptions& options) {
  std::vector<int> out;
  const double hmax = options.workspace.max_height;
  if (!options.workspace.footprint) {
    for (int i : above)
      if (height(plane, (*merged)[i]) <= hmax) out.push_back(i);
    return out;
  }
  const Cloud::Ptr hull = footprintHull(merged, inliers, plane);
  const std::vector<int> in = prism(merged, hull, hmax);
  std::vector<char> is_above(merged->size(), 0);
  for (int i : above) is_above[i] = 1;
  for (int i : in)
    if (is_above[i] && height(plane, (*merged)[i]) <= hmax) out.push_back(i);
  return out;
}

/// One object's points, normals (towards each point's sensor), box, spacing.
ObjectCloud objectCloud(const Cloud::Ptr& rest, const std::vector<int>& rest_view, const std::vector<int>& idx,
                        const std::vector<View>& views, const CloudOptions& options) {
  ObjectCloud o;
  o.cluster_points = static_cast<int>(idx.size());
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
  o.bbox_min = Vec3::Constant(std::numeric_limits<double>::infinity());
  o.bbox_max = -o.bbox_min;
  for (std::size_t i = 0; i < object->size(); ++i) {
    const Eigen::Vector3d p = (*object)[i].getVector3fMap().cast<double>();
    o.bbox_min = o.bbox_min.cwiseMin(p);
    o.bbox_max = o.bbox_max.cwiseMax(p);
    o.centroid += p;
    const auto& nn = normals[i];
    Eigen::Vector3d n(nn.normal_x, nn.normal_y, nn.normal_z);
    if (!n.allFinite() || !(n.norm() > 0.5)) continue;
    if (n.dot(views[object_view[i]].sensorOrigin() - p) < 0) n = -n;
    o.points.push_back(p);
    o.normals.push_back(n.normalized());
    o.view_of_point.push_back(object_view[i]);
  }
  o.centroid /= static_cast<double>(std::max<std::size_t>(1, object->size()));
  double sum = 0;
  int cnt = 0;
  std::vector<int> k_idx(2);
  std::vector<float> k_d2(2);
  for (std::size_t i = 0; i < object->size(); ++i)
    if (tree->nearestKSearch((*object)[i], 2, k_idx, k_d2) == 2) {
      sum += std::sqrt(k_d2[1]);
      ++cnt;
    }
  o.mean_spacing = cnt > 0 ? sum / cnt : 0;
  o.range = std::numeric_limits<double>::infinity();
  for (const View& v : views) {
    const Eigen::Vector3d a = v.opticalAxis(), w = o.centroid - v.sensorOrigin();
    o.distance_to_view_axis += (w - w.dot(a) * a).norm() / static_cast<double>(views.size());
    o.range = std::min(o.range, w.norm());
  }
  return o;
}

/// Holes of a single-view object's silhouette where the sensor measured
/// nothing (NaN depth: dark, specular or out-of-range surface) are filled
/// with points at the depth of their border, so that no hole is invented
/// from missing depth; holes through which the sensor saw something farther
/// (the support, the background: a handle seen through) are kept. Works in
/// the view's angular image: cells of about 1.5 × the object's spacing.
void fillMissingDepth(ObjectCloud& o, const Cloud::Ptr& merged, const std::vector<int>& view_of,
                      const std::vector<View>& views) {
  if (o.points.size() < 10) return;
  const int v = o.view_of_point.front();
  for (int w : o.view_of_point)
    if (w != v) return;  // fused views: nothing to fill from one image
  const Eigen::Vector3d s = views[v].sensorOrigin();
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  for (const Vec3& p : o.points) a += (p - s).normalized();
  a.normalize();
  const Eigen::Vector3d e1 = a.unitOrthogonal(), e2 = a.cross(e1);
  double mean_depth = 0, nearest = std::numeric_limits<double>::infinity();
  for (const Vec3& p : o.points) {
    mean_depth += a.dot(p - s);
    nearest = std::min(nearest, a.dot(p - s));
  }
  mean_depth /= static_cast<double>(o.points.size());
  if (!(mean_depth > 0) || !(o.mean_spacing > 0)) return;
  const double cell = 1.5 * o.mean_spacing / mean_depth;  // angular (tangent-plane) units
  auto coords = [&](const Eigen::Vector3d& p, double* depth) {
    const Eigen::Vector3d w = p - s;
    *depth = a.dot(w);
    return Eigen::Vector2d(e1.dot(w) / *depth, e2.dot(w) / *depth);
  };
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  std::vector<Eigen::Vector2d> uv(o.points.size());
  std::vector<double> dep(o.points.size());
  for (std::size_t i = 0; i < o.points.size(); ++i) {
    uv[i] = coords(o.points[i], &dep[i]);
    lo = lo.cwiseMin(uv[i]);
    hi = hi.cwiseMax(uv[i]);
  }
  lo -= Eigen::Vector2d::Constant(6 * cell);  // room for the closing below
  hi += Eigen::Vector2d::Constant(6 * cell);
  const int W = static_cast<int>(std::ceil((hi.x() - lo.x()) / cell)) + 1;
  const int H = static_cast<int>(std::ceil((hi.y() - lo.y()) / cell)) + 1;
  if (W <= 2 || H <= 2 || static_cast<long long>(W) * H > 4000000) return;
  auto at = [&](const Eigen::Vector2d& q) {
    const int x = static_cast<int>((q.x() - lo.x()) / cell), y = static_cast<int>((q.y() - lo.y()) / cell);
    return std::make_pair(x, y);
  };
  std::vector<double> depth_sum(static_cast<std::size_t>(W) * H, 0.0);
  std::vector<int> count(static_cast<std::size_t>(W) * H, 0);
  std::vector<Eigen::Vector3d> normal_sum(static_cast<std::size_t>(W) * H, Eigen::Vector3d::Zero());
  for (std::size_t i = 0; i < o.points.size(); ++i) {
    const auto [x, y] = at(uv[i]);
    const std::size_t c = static_cast<std::size_t>(y) * W + x;
    depth_sum[c] += dep[i];
    normal_sum[c] += o.normals[i];
    ++count[c];
  }
  // The silhouette closed (dilation then erosion by kClose cells): narrow openings of a hole to the
  // outside (a handle's hole whose missing depth reaches the outline) close, so the hole is enclosed.
  constexpr int kClose = 3;
  std::vector<char> closed(count.size(), 0);
  {
    // One 1-D pass of a (2·kClose + 1)-cell max (dilate) or min (erode) filter, along x or y;
    // cells beyond the grid count as empty for a dilation and as full for an erosion.
    auto pass = [&](const std::vector<char>& in, bool dilate, bool along_x) {
      std::vector<char> out(in.size(), 0);
      for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
          bool any = !dilate;
          for (int d = -kClose; d <= kClose; ++d) {
            const int xx = along_x ? x + d : x, yy = along_x ? y : y + d;
            const bool v = xx >= 0 && xx < W && yy >= 0 && yy < H ? in[static_cast<std::size_t>(yy) * W + xx] != 0 : !dilate;
            any = dilate ? (any || v) : (any && v);
          }
          out[static_cast<std::size_t>(y) * W + x] = any;
        }
      return out;
    };
    auto morph = [&](const std::vector<char>& in, bool dilate) { return pass(pass(in, dilate, true), dilate, false); };
    std::vector<char> mask(count.size(), 0);
    for (std::size_t c = 0; c < count.size(); ++c) mask[c] = count[c] > 0;
    closed = morph(morph(mask, true), false);
    for (std::size_t c = 0; c < count.size(); ++c) closed[c] = closed[c] || mask[c];
  }
  // The cells connected to the grid's border through cells not `blocked` (4-neighbour flood fill).
  auto outsideOf = [&](const auto& blocked) {
    std::vector<char> out(count.size(), 0);
    std::vector<std::size_t> stack;
    for (int x = 0; x < W; ++x) stack.push_back(x), stack.push_back(static_cast<std::size_t>(H - 1) * W + x);
    for (int y = 0; y < H; ++y) stack.push_back(static_cast<std::size_t>(y) * W), stack.push_back(static_cast<std::size_t>(y) * W + W - 1);
    while (!stack.empty()) {
      const std::size_t c = stack.back();
      stack.pop_back();
      if (out[c] || blocked(c)) continue;
      out[c] = 1;
      const int x = static_cast<int>(c % W), y = static_cast<int>(c / W);
      if (x > 0) stack.push_back(c - 1);
      if (x + 1 < W) stack.push_back(c + 1);
      if (y > 0) stack.push_back(c - W);
      if (y + 1 < H) stack.push_back(c + W);
    }
    return out;
  };
  // Outside: the cells outside the closed silhouette connected to the border.
  const std::vector<char> outside = outsideOf([&](std::size_t c) { return closed[c] != 0; });
  // What the sensor saw in the hole cells: anything of the scene farther than the object there.
  std::vector<char> seen_behind(count.size(), 0);
  std::vector<char> hole(count.size(), 0);
  bool any = false;
  for (std::size_t c = 0; c < count.size(); ++c) {
    hole[c] = !count[c] && !outside[c];
    any = any || hole[c];
  }
  o.see_through_holes = 0;
  if (!any) return;
  for (std::size_t i = 0; i < merged->size(); ++i) {
    if (view_of[i] != v) continue;
    double d;
    const Eigen::Vector2d q = coords((*merged)[i].getVector3fMap().cast<double>(), &d);
    if (!(d > 0) || q.x() < lo.x() || q.y() < lo.y() || q.x() >= hi.x() || q.y() >= hi.y()) continue;
    const auto [x, y] = at(q);
    if (x < 0 || y < 0 || x >= W || y >= H) continue;
    const std::size_t c = static_cast<std::size_t>(y) * W + x;
    if (hole[c] && d > nearest) seen_behind[c] = 1;  // farther than the object's front: seen through
  }
  // Fill the unseen hole cells at the mean depth (and normal) of the object cells around them.
  int added = 0;
  for (std::size_t c = 0; c < count.size(); ++c) {
    if (!hole[c] || seen_behind[c]) continue;
    const int x = static_cast<int>(c % W), y = static_cast<int>(c / W);
    double dsum = 0;
    int n = 0;
    Eigen::Vector3d nsum = Eigen::Vector3d::Zero();
    for (int r = 1; r <= 6 && n == 0; ++r)
      for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx) {
          const int xx = x + dx, yy = y + dy;
          if (xx < 0 || yy < 0 || xx >= W || yy >= H) continue;
          const std::size_t cc = static_cast<std::size_t>(yy) * W + xx;
          if (!count[cc]) continue;
          dsum += depth_sum[cc];
          n += count[cc];
          nsum += normal_sum[cc];
        }
    if (n == 0 || !(nsum.norm() > 0)) continue;
    const double d = dsum / n;
    const Eigen::Vector2d q = lo + Eigen::Vector2d((x + 0.5) * cell, (y + 0.5) * cell);
    const Eigen::Vector3d p = s + d * (a + q.x() * e1 + q.y() * e2);
    o.points.push_back(p);
    o.normals.push_back(nsum.normalized());
    o.view_of_point.push_back(v);
    ++added;
  }
  o.filled_points = added;

  // Holes the sensor saw through: enclosed holes of the silhouette itself (not openings the closing
  // made: a notch of the outline showing the floor is no hole), with something farther seen in at
  // least kMinCells of their cells.
  const std::vector<char> outside0 = outsideOf([&](std::size_t c) { return count[c] != 0; });
  constexpr int kMinCells = 4;
  std::vector<char> done(count.size(), 0);
  std::vector<std::size_t> stack;
  int holes = 0;
  for (std::size_t c0 = 0; c0 < count.size(); ++c0) {
    if (!hole[c0] || !seen_behind[c0] || outside0[c0] || done[c0]) continue;
    int cells = 0;
    stack.assign(1, c0);
    while (!stack.empty()) {
      const std::size_t c = stack.back();
      stack.pop_back();
      if (done[c] || !hole[c] || !seen_behind[c] || outside0[c]) continue;
      done[c] = 1;
      ++cells;
      const int x = static_cast<int>(c % W), y = static_cast<int>(c / W);
      for (int dy = -2; dy <= 2; ++dy)  // unseen cells between seen-through ones do not split a hole
        for (int dx = -2; dx <= 2; ++dx) {
          const int xx = x + dx, yy = y + dy;
          if (xx >= 0 && yy >= 0 && xx < W && yy < H) stack.push_back(static_cast<std::size_t>(yy) * W + xx);
        }
    }
    if (cells >= kMinCells) ++holes;
  }
  o.see_through_holes = holes;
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
  in(o.plane.max_planes, 1, 64, "plane.max_planes");
  if (!(o.plane.search_leaf >= 0) || !std::isfinite(o.plane.search_leaf)) fail("plane.search_leaf must be >= 0");
  if (!(o.plane.contact_height > 0) || !std::isfinite(o.plane.contact_height)) fail("plane.contact_height must be > 0");
  if (!(o.plane.max_below_fraction >= 0 && o.plane.max_below_fraction <= 1)) fail("plane.max_below_fraction must be in [0, 1]");
  if (!(o.plane.min_support_ratio >= 0) || !std::isfinite(o.plane.min_support_ratio)) fail("plane.min_support_ratio must be >= 0");
  if (!(o.workspace.max_height > 0) || !std::isfinite(o.workspace.max_height)) fail("workspace.max_height must be > 0");
  if (!(o.cluster.min_extent >= 0) || !(o.cluster.max_extent > o.cluster.min_extent) || !std::isfinite(o.cluster.max_extent))
    fail("cluster extents need 0 <= min_extent < max_extent (finite)");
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
    r.objects.clear();
    return r;
  };
  const int nviews = static_cast<int>(views.size());
  for (const View& v : views) r.sensor_origins.push_back(v.sensorOrigin());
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

  // 5. Support plane, 6. workspace.
  std::string plane_note;
  std::vector<int> keep;
  if (options.plane.enabled) {
    SupportSearch search = findSupportPlane(merged, views, options);
    r.plane_candidates = search.candidates;
    if (search.chosen >= 0) {
      const PlaneCandidate& pc = search.candidates[search.chosen];
      const Eigen::Vector3d n = pc.plane.head<3>();
      const double d = pc.plane[3];
      r.plane_found = true;
      r.plane_inliers = pc.inliers;
      r.up = n;
      r.ground_height = -d;
      r.plane = pc.plane;
      r.filters.push_back({"plane", n_merged, n_merged - pc.inliers});
      const double thr = options.plane.distance_threshold;
      std::vector<int> above_idx;
      for (int i = 0; i < n_merged; ++i)
        if (height(pc.plane, (*merged)[i]) > thr) above_idx.push_back(i);
      r.filters.push_back({"below_plane", n_merged - pc.inliers, static_cast<int>(above_idx.size())});
      if (above_idx.empty())
        return fail("nothing above the support plane: all " + std::to_string(n_merged) + " points are on or below it");
      keep = workspace(merged, search.inliers[search.chosen], pc.plane, above_idx, options);
      r.filters.push_back({"workspace", static_cast<int>(above_idx.size()), static_cast<int>(keep.size())});
      r.workspace_points = static_cast<int>(keep.size());
      if (keep.empty())
        return fail("empty workspace: no point above the support plane's footprint up to " +
                    fmtLength(options.workspace.max_height) + " (" + std::to_string(above_idx.size()) +
                    " points above the plane outside it)");
    } else {
      plane_note = search.note;
    }
  } else {
    plane_note = "plane search disabled";
  }
  if (!r.plane_found) {
    if (!options.up_given) return fail("no support plane: " + plane_note);
    keep.resize(n_merged);
    std::iota(keep.begin(), keep.end(), 0);
    r.workspace_points = n_merged;
  }
  r.timings.add("plane", sw.elapsedMs());
  sw.reset();

  // 7. Euclidean clustering of the workspace, size limits.
  Cloud::Ptr rest(new Cloud);
  std::vector<int> rest_view;
  rest->reserve(keep.size());
  for (int i : keep) {
    rest->push_back((*merged)[i]);
    rest_view.push_back(view_of[i]);
  }
  std::vector<pcl::PointIndices> clusters = euclideanClusters(rest, options.cluster.tolerance, options.cluster.min_size,
                                                              options.cluster.max_size);
  int clustered = 0;
  std::vector<pcl::PointIndices> objects;
  for (auto& c : clusters) {
    clustered += static_cast<int>(c.indices.size());
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo,
                    centroid = Eigen::Vector3d::Zero();
    for (int i : c.indices) {
      const Eigen::Vector3d p = (*rest)[i].getVector3fMap().cast<double>();
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
      centroid += p;
    }
    centroid /= static_cast<double>(c.indices.size());
    const double extent = (hi - lo).norm();
    std::string why;
    if (extent < options.cluster.min_extent)
      why = "too small: " + fmtLength(extent) + " diagonal, min_extent " + fmtLength(options.cluster.min_extent);
    else if (extent > options.cluster.max_extent)
      why = "too large: " + fmtLength(extent) + " diagonal, max_extent " + fmtLength(options.cluster.max_extent);
    else if (static_cast<int>(c.indices.size()) < options.min_points)
      why = "too few points: " + std::to_string(c.indices.size()) + ", min_points = " + std::to_string(options.min_points);
    if (why.empty()) {
      objects.push_back(std::move(c));
    } else {
      r.rejected.push_back({static_cast<int>(c.indices.size()), extent, centroid, why});
    }
  }
  for (const auto& c : objects) r.cluster_sizes.push_back(static_cast<int>(c.indices.size()));
  r.filters.push_back({"cluster", static_cast<int>(rest->size()), clustered});
  r.timings.add("cluster", sw.elapsedMs());
  sw.reset();
  if (clusters.empty())
    return fail("no object: no cluster of at least " + std::to_string(options.cluster.min_size) + " points " +
                (r.plane_found ? "above the support plane" : "in the cloud") + " (" + std::to_string(rest->size()) +
                " points left)");
  if (objects.empty()) {
    const RejectedCluster& big = r.rejected.front();  // clusters come largest first
    return fail("no object: the largest cluster (" + std::to_string(big.points) + " points) is " + big.reason);
  }

  // 8. Normals of every object, towards each point's own sensor.
  for (std::size_t k = 0; k < objects.size(); ++k) {
    ObjectCloud obj = objectCloud(rest, rest_view, objects[k].indices, views, options);
    obj.id = static_cast<int>(k);
    if (options.fill_missing_depth) fillMissingDepth(obj, merged, view_of, views);
    r.objects.push_back(std::move(obj));
  }
  r.timings.add("normals", sw.elapsedMs());

  // 9. Target (the single-object interface).
  int chosen = 0;
  if (options.target == "index") {
    if (options.target_index >= static_cast<int>(r.objects.size()))
      return fail("target index " + std::to_string(options.target_index) + " out of range: " +
                  std::to_string(r.objects.size()) + " clusters");
    chosen = options.target_index;
  } else if (options.target == "nearest_to_view_centre") {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < r.objects.size(); ++c)
      if (r.objects[c].distance_to_view_axis < best) {
        best = r.objects[c].distance_to_view_axis;
        chosen = static_cast<int>(c);
      }
  }
  r.chosen_cluster = chosen;
  const ObjectCloud& target = r.objects[chosen];
  r.filters.push_back({"normals", target.cluster_points, static_cast<int>(target.points.size())});
  if (static_cast<int>(target.points.size()) < options.min_points)
    return fail("too few points in the chosen cluster: " + std::to_string(target.points.size()) +
                " with a normal, min_points = " + std::to_string(options.min_points));
  r.points = target.points;
  r.normals = target.normals;
  r.view_of_point = target.view_of_point;
  r.mean_spacing = target.mean_spacing;
  r.see_through_holes = target.see_through_holes;

  if (!r.plane_found) {
    double lo = std::numeric_limits<double>::infinity();
    for (const ObjectCloud& o : r.objects)
      for (const Vec3& p : o.points) lo = std::min(lo, r.up.dot(p));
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
