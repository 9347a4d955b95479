// The "fcl" collision checker: the object as an fcl::BVHModel<OBBRSS>, the
// table as an fcl::Halfspace, boxes and cylinders as FCL shapes. Collision
// queries use FCL's default narrow phase (libccd); distances FCL's built-in
// GJK (GST_INDEP): ~1.6× faster than libccd for mesh–box distances and within
// 3e-5 m of it (the clearance only ranks grasps).
#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/bvh/detail/BV_fitter_base.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/halfspace.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include "ropecage/core/plugin.hpp"
#include "ropecage/grasp/collision.hpp"
#include "ropecage/core/log.hpp"

namespace ropecage::grasp::detail {

namespace {

/// A cheaper OBBRSS fitter than FCL's default (which runs a Jacobi eigen
/// solver on the covariance of every node's triangles and fits a tight RSS
/// point by point; ~3.5× the instructions to build on 89k faces):
///  * nodes of more than 16 triangles: the box of their vertices along the
///    world axes (longest first);
///  * axes: for a single triangle (a leaf), its longest edge, the in-plane
///    perpendicular and its normal; otherwise the principal axes of the
///    covariance of the triangle centroids (Eigen's closed-form 3×3 solver;
///    of at most 256 of them, evenly strided, for large nodes), largest
///    variance first (FCL's splitter cuts along axis 0);
///  * OBB: the min/max of every vertex projected on the axes;
///  * RSS: the rectangle of the OBB's two larger sides at mid-thickness,
///    swept by a sphere of half the OBB's thickness — it contains the OBB.
/// Both volumes contain every vertex, hence every triangle (convex), so
/// collision and distance results are FCL's own; only pruning is looser
/// (queries a few per cent slower).
class FastOBBRSSFitter : public fcl::detail::BVFitterBase<fcl::OBBRSSd> {
 public:
  /// `faces`: the model's triangles in the order they were added (FCL's own
  /// fcl::Triangle::operator[] is an out-of-line call, too slow per access).
  explicit FastOBBRSSFitter(const std::vector<core::Tri>& faces) : faces_(faces) {}

  void set(fcl::Vector3d* vertices, fcl::Triangle* triangles, fcl::BVHModelType type) override {
    v_ = vertices;
    t_ = triangles;
    type_ = type;
  }
  void set(fcl::Vector3d* vertices, fcl::Vector3d*, fcl::Triangle* triangles, fcl::BVHModelType type) override {
    set(vertices, triangles, type);
  }
  void clear() override {
    v_ = nullptr;
    t_ = nullptr;
  }

  fcl::OBBRSSd fit(unsigned int* prim, int n) override {
    const bool tris = type_ == fcl::BVH_MODEL_TRIANGLES;
    if (n > kAxisAligned) return axisAligned(prim, n, tris);
    Eigen::Matrix3d axis;
    bool have_axes = false;
    if (tris && n == 1) {
      const core::Tri& t = faces_[prim[0]];
      const fcl::Vector3d e[3] = {v_[t[1]] - v_[t[0]], v_[t[2]] - v_[t[1]], v_[t[0]] - v_[t[2]]};
      int k = 0;
      for (int i = 1; i < 3; ++i)
        if (e[i].squaredNorm() > e[k].squaredNorm()) k = i;
      const fcl::Vector3d normal = e[0].cross(e[1]);
      if (normal.norm() > 0 && e[k].norm() > 0) {
        axis.col(0) = e[k].normalized();
        axis.col(2) = normal.normalized();
        axis.col(1) = axis.col(2).cross(axis.col(0));
        have_axes = true;
      }
    }
    if (!have_axes) {
      double sx = 0, sy = 0, sz = 0, sxx = 0, sxy = 0, sxz = 0, syy = 0, syz = 0, szz = 0;
      auto add = [&](const fcl::Vector3d& p) {
        sx += p[0], sy += p[1], sz += p[2];
        sxx += p[0] * p[0], sxy += p[0] * p[1], sxz += p[0] * p[2];
        syy += p[1] * p[1], syz += p[1] * p[2], szz += p[2] * p[2];
      };
      // The axes only orient the box (its extents below come from every
      // vertex, so it always contains them): a strided sample of at most 256
      // primitives is enough for them.
      const int stride = std::max(1, n / 256);
      int m = 0;
      for (int i = 0; i < n; i += stride, ++m) {
        if (tris) {
          const core::Tri& t = faces_[prim[i]];
          add((v_[t[0]] + v_[t[1]] + v_[t[2]]) / 3);
        } else {
          add(v_[prim[i]]);
        }
      }
      const Eigen::Vector3d mean = Eigen::Vector3d(sx, sy, sz) / m;
      Eigen::Matrix3d cov;
      cov << sxx, sxy, sxz, sxy, syy, syz, sxz, syz, szz;
      cov = cov / m - mean * mean.transpose();
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
      es.computeDirect(cov);  // eigenvalues in increasing order
      axis.col(0) = es.eigenvectors().col(2).normalized();
      const Eigen::Vector3d a1 = es.eigenvectors().col(1);
      axis.col(1) = (a1 - a1.dot(axis.col(0)) * axis.col(0)).normalized();
      axis.col(2) = axis.col(0).cross(axis.col(1));
    }
    if (!axis.allFinite() || std::abs(axis.determinant() - 1) > 1e-6) axis.setIdentity();
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    auto extend = [&](const fcl::Vector3d& p) {
      const Eigen::Vector3d q = axis.transpose() * p;
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    };
    for (int i = 0; i < n; ++i) {
      if (tris) {
        const core::Tri& t = faces_[prim[i]];
        extend(v_[t[0]]);
        extend(v_[t[1]]);
        extend(v_[t[2]]);
      } else {
        extend(v_[prim[i]]);
      }
    }
    fcl::OBBRSSd bv;
    bv.obb.axis = axis;
    bv.obb.To = axis * (0.5 * (lo + hi));
    bv.obb.extent = 0.5 * (hi - lo);
    bv.rss.axis = axis;
    bv.rss.r = 0.5 * (hi[2] - lo[2]);
    bv.rss.l[0] = hi[0] - lo[0];
    bv.rss.l[1] = hi[1] - lo[1];
    bv.rss.To = axis * Eigen::Vector3d(lo[0], lo[1], 0.5 * (lo[2] + hi[2]));
    return bv;
  }

 private:
  /// Nodes with more primitives than this get world-axis boxes: no
  /// covariance, no rotation of every vertex (they are the costly ones to
  /// fit, and their volumes prune little anyway).
  static constexpr int kAxisAligned = 16;

  /// The box of every vertex, its axes the world's ordered longest first
  /// (FCL's splitter cuts along axis 0), right-handed.
  fcl::OBBRSSd axisAligned(const unsigned int* prim, int n, bool tris) const {
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (int i = 0; i < n; ++i) {
      if (tris) {
        const core::Tri& t = faces_[prim[i]];
        for (int k = 0; k < 3; ++k) {
          lo = lo.cwiseMin(v_[t[k]]);
          hi = hi.cwiseMax(v_[t[k]]);
        }
      } else {
        lo = lo.cwiseMin(v_[prim[i]]);
        hi = hi.cwiseMax(v_[prim[i]]);
      }
    }
    const Eigen::Vector3d ext = hi - lo;
    int a0 = 0;
    ext.maxCoeff(&a0);
    const int a1 = (a0 + 1) % 3, a2 = (a0 + 2) % 3;  // cyclic: right-handed
    Eigen::Matrix3d axis = Eigen::Matrix3d::Zero();
    axis(a0, 0) = axis(a1, 1) = axis(a2, 2) = 1;
    const Eigen::Vector3d l(lo[a0], lo[a1], lo[a2]), h(hi[a0], hi[a1], hi[a2]);
    fcl::OBBRSSd bv;
    bv.obb.axis = axis;
    bv.obb.To = 0.5 * (lo + hi);
    bv.obb.extent = 0.5 * (h - l);
    bv.rss.axis = axis;
    bv.rss.r = 0.5 * (h[2] - l[2]);
    bv.rss.l[0] = h[0] - l[0];
    bv.rss.l[1] = h[1] - l[1];
    bv.rss.To = axis * Eigen::Vector3d(l[0], l[1], 0.5 * (l[2] + h[2]));
    return bv;
  }

  fcl::Vector3d* v_ = nullptr;
  fcl::Triangle* t_ = nullptr;
  const std::vector<core::Tri>& faces_;
  fcl::BVHModelType type_ = fcl::BVH_MODEL_TRIANGLES;
};

fcl::Transform3d transformOf(const Part& p) {
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.linear() = p.rotation;
  tf.translation() = p.centre;
  return tf;
}

std::shared_ptr<fcl::CollisionGeometryd> shapeOf(const Part& p) {
  std::shared_ptr<fcl::CollisionGeometryd> g;
  if (p.shape == Part::Shape::Cylinder)
    g = std::make_shared<fcl::Cylinderd>(p.size.x(), p.size.z());
  else
    g = std::make_shared<fcl::Boxd>(p.size);
  g->computeLocalAABB();
  return g;
}

class FclChecker final : public CollisionChecker {
 public:
  FclChecker(const core::SurfaceMesh& mesh, const TablePlane& table, const CollisionOptions& options)
      : ground_(table.up.normalized(), table.ground_height) {
    core::Stopwatch sw;
    if (options.fast_bvh_fit) object_.bv_fitter = std::make_shared<FastOBBRSSFitter>(mesh.faces());
    std::vector<fcl::Vector3d> points(mesh.positions().begin(), mesh.positions().end());
    std::vector<fcl::Triangle> tris;
    tris.reserve(mesh.numFaces());
    for (const auto& f : mesh.faces()) tris.emplace_back(f[0], f[1], f[2]);
    object_.beginModel(static_cast<int>(tris.size()), static_cast<int>(points.size()));
    object_.addSubModel(points, tris);
    object_.endModel();
    object_.computeLocalAABB();
    ground_.computeLocalAABB();
    build_ms_ = sw.elapsedMs();
  }

  int firstObjectContact(const std::vector<Part>& parts) const override {
    const fcl::CollisionRequestd request;  // one contact is enough
    const fcl::Transform3d identity = fcl::Transform3d::Identity();
    for (size_t i = 0; i < parts.size(); ++i) {
      const auto shape = shapeOf(parts[i]);
      fcl::CollisionResultd result;
      if (fcl::collide(&object_, identity, shape.get(), transformOf(parts[i]), request, result) > 0)
        return static_cast<int>(i);
    }
    return -1;
  }

  int firstTableContact(const std::vector<Part>& parts) const override {
    const fcl::CollisionRequestd request;
    const fcl::Transform3d identity = fcl::Transform3d::Identity();
    for (size_t i = 0; i < parts.size(); ++i) {
      const auto shape = shapeOf(parts[i]);
      fcl::CollisionResultd result;
      if (fcl::collide(shape.get(), transformOf(parts[i]), &ground_, identity, request, result) > 0)
        return static_cast<int>(i);
    }
    return -1;
  }

  double objectClearance(const std::vector<Part>& parts, double cap) const override {
    fcl::DistanceRequestd request;
    request.gjk_solver_type = fcl::GST_INDEP;
    const fcl::Transform3d identity = fcl::Transform3d::Identity();
    double best = cap;
    for (const Part& p : parts) {
      const auto shape = shapeOf(p);
      fcl::DistanceResultd result;
      result.min_distance = best;  // FCL only looks for pairs closer than this
      const double d = fcl::distance(&object_, identity, shape.get(), transformOf(p), request, result);
      best = std::min(best, std::max(d, 0.0));
    }
    return best;
  }

  double buildMs() const override { return build_ms_; }

 private:
  fcl::BVHModel<fcl::OBBRSSd> object_;
  fcl::Halfspaced ground_;
  double build_ms_ = 0;
};

}  // namespace

/// The "fcl" back-end (no options of its own).
class FclBackend final : public CollisionBackend {
 public:
  explicit FclBackend(const YAML::Node& options) { core::OptionReader(options).finish(); }
  std::unique_ptr<CollisionChecker> build(const core::SurfaceMesh& mesh, const TablePlane& table,
                                          const CollisionOptions& options) const override {
    return std::make_unique<FclChecker>(mesh, table, options);
  }
};

}  // namespace ropecage::grasp::detail

ROPECAGE_PLUGIN(registrar) {
  registrar.add(ropecage::grasp::collisionCheckers(), "fcl",
                [](const YAML::Node& o) { return std::make_unique<ropecage::grasp::detail::FclBackend>(o); });
}
