#include "ropecage/grasp/section.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>

#include "ropecage/core/log.hpp"

namespace ropecage::grasp {

using core::Vec3;

namespace {

constexpr int kLeafSize = 4;

struct Node {
  Vec3 centre = Vec3::Zero(), half = Vec3::Zero();  ///< the bounding box
  int left = -1, right = -1;  ///< children (inner nodes)
  int first = 0, count = 0;   ///< range in the face order (leaves: count > 0)
};

/// Squared distance from point c to the box (centre, half sides).
double squaredDistance(const Vec3& centre, const Vec3& half, const Vec3& c) {
  return ((c - centre).cwiseAbs() - half).cwiseMax(0.0).squaredNorm();
}
/// Squared distance from c to the box's farthest corner.
double squaredFarthest(const Vec3& centre, const Vec3& half, const Vec3& c) {
  return ((c - centre).cwiseAbs() + half).squaredNorm();
}

struct Segment {
  int from_edge, to_edge;
  Vec2 from, to;
};

}  // namespace

namespace {
/// Spreads the low 10 bits of x to every third bit (Morton code).
std::uint32_t spread(std::uint32_t x) {
  x &= 0x3ff;
  x = (x | (x << 16)) & 0x030000ff;
  x = (x | (x << 8)) & 0x0300f00f;
  x = (x | (x << 4)) & 0x030c30c3;
  x = (x | (x << 2)) & 0x09249249;
  return x;
}
}  // namespace

struct MeshSlicer::Impl {
  const core::SurfaceMesh& mesh;
  std::vector<Node> nodes;
  /// Per face, in the hierarchy's order: its corners, its box, its edges
  /// (contiguous for the traversal).
  struct Leaf {
    Vec3 p[3];
    Vec3 centre, half;
    int face;
    int v[3];
    int edge[3];
  };
  std::vector<Leaf> leaves;
  double build_ms = 0;

  // A linear BVH: faces sorted along a Morton curve of their centroids, the
  // ranges halved recursively, boxes united bottom-up.
  explicit Impl(const core::SurfaceMesh& m) : mesh(m) {
    const int F = m.numFaces();
    if (F == 0) return;
    std::vector<Vec3> centroid(F);
    Eigen::AlignedBox3d all;
    for (int f = 0; f < F; ++f) {
      const auto& t = m.face(f);
      centroid[f] = (m.position(t[0]) + m.position(t[1]) + m.position(t[2])) / 3;
      all.extend(centroid[f]);
    }
    const Vec3 lo = all.min(), scale = (1023.0 / (all.max() - all.min()).array().max(1e-300)).matrix();
    std::vector<std::pair<std::uint32_t, int>> code(F);
    for (int f = 0; f < F; ++f) {
      const Vec3 q = (centroid[f] - lo).cwiseProduct(scale);
      code[f] = {spread(static_cast<std::uint32_t>(q.x())) | spread(static_cast<std::uint32_t>(q.y())) << 1 |
                     spread(static_cast<std::uint32_t>(q.z())) << 2,
                 f};
    }
    std::sort(code.begin(), code.end());
    codes.resize(F);
    for (int i = 0; i < F; ++i) codes[i] = code[i].first;
    leaves.reserve(F);
    for (int i = 0; i < F; ++i) {
      const int f = code[i].second;
      Leaf l;
      l.face = f;
      Eigen::AlignedBox3d b;
      for (int k = 0; k < 3; ++k) {
        l.v[k] = m.face(f)[k];
        l.p[k] = m.position(l.v[k]);
        l.edge[k] = m.edge(3 * f + k);
        b.extend(l.p[k]);
      }
      l.centre = b.center();
      l.half = 0.5 * (b.max() - b.min());
      leaves.push_back(l);
    }
    nodes.reserve(2 * F + 2);
    build(0, F);
    codes.clear();
    codes.shrink_to_fit();
  }

  std::vector<std::uint32_t> codes;  ///< sorted Morton codes while building

  /// Where to split leaves [first, first + count): at the highest bit in
  /// which their (sorted) codes differ, so that each half is one octree
  /// cell; the middle when they are all equal.
  int split(int first, int count) const {
    const std::uint32_t a = codes[first], b = codes[first + count - 1];
    if (a == b) return count / 2;
    const int bit = 31 - __builtin_clz(a ^ b);
    // The first code with that bit set.
    int lo = first, hi = first + count - 1;
    while (lo < hi) {
      const int mid = (lo + hi) / 2;
      if ((codes[mid] >> bit) & 1u)
        hi = mid;
      else
        lo = mid + 1;
    }
    return lo - first;
  }

  /// Builds the node of leaves [first, first + count); returns its index.
  int build(int first, int count) {
    const int id = static_cast<int>(nodes.size());
    nodes.emplace_back();
    Eigen::AlignedBox3d box;
    if (count <= kLeafSize) {
      for (int i = first; i < first + count; ++i) {
        box.extend(leaves[i].centre - leaves[i].half);
        box.extend(leaves[i].centre + leaves[i].half);
      }
      nodes[id].first = first;
      nodes[id].count = count;
    } else {
      const int half = split(first, count);
      const int l = build(first, half);
      const int r = build(first + half, count - half);
      for (const int c : {l, r}) {
        box.extend(nodes[c].centre - nodes[c].half);
        box.extend(nodes[c].centre + nodes[c].half);
      }
      nodes[id].left = l;
      nodes[id].right = r;
    }
    nodes[id].centre = box.center();
    nodes[id].half = 0.5 * (box.max() - box.min());
    return id;
  }
};

MeshSlicer::MeshSlicer(const core::SurfaceMesh& mesh) {
  core::Stopwatch sw;
  impl_ = std::make_unique<Impl>(mesh);
  impl_->build_ms = sw.elapsedMs();
}
MeshSlicer::~MeshSlicer() = default;
MeshSlicer::MeshSlicer(MeshSlicer&&) noexcept = default;
MeshSlicer& MeshSlicer::operator=(MeshSlicer&&) noexcept = default;
double MeshSlicer::buildMs() const { return impl_->build_ms; }

Section MeshSlicer::slice(const Vec3& origin, const Vec3& e1, const Vec3& e2, const Vec3& ball_centre,
                          double radius) const {
  Section out;
  const Impl& I = *impl_;
  if (I.nodes.empty()) return out;
  const core::SurfaceMesh& m = I.mesh;
  const Vec3 n = e1.cross(e2), n_abs = n.cwiseAbs();
  const double n0 = n.dot(origin);
  const bool bounded = std::isfinite(radius);
  const double r2 = bounded ? radius * radius : 0.0;
  std::vector<Segment> segs;
  segs.reserve(256);
  auto project = [&](const Vec3& p) { return Vec2((p - origin).dot(e1), (p - origin).dot(e2)); };
  // The crossing point of edge (a, b), computed in a canonical vertex order so
  // that both faces of the edge give the same coordinates.
  auto edgePoint = [&](int a, const Vec3& pa, double da, int b, const Vec3& pb, double db) {
    if (a > b) return project(pb + (db / (db - da)) * (pa - pb));
    return project(pa + (da / (da - db)) * (pb - pa));
  };
  // Whether the plane may meet a box: conservative by a relative 1e-9, so
  // that a face whose vertices straddle the plane only by rounding noise is
  // never culled (its neighbours' segments would not link).
  auto planeMeets = [&](const Vec3& c, const Vec3& h) {
    const double dc = n.dot(c) - n0;
    return std::abs(dc) <= n_abs.dot(h) + 1e-9 * (h.sum() + (c - origin).cwiseAbs().sum()) + 1e-300;
  };
  // Depth-first; `inside`: the node's box lies in the ball (no test below it).
  std::pair<int, bool> stack[128];
  int top = 0;
  stack[top++] = {0, !bounded};
  while (top > 0) {
    const auto [id, in] = stack[--top];
    const Node& node = I.nodes[id];
    if (!planeMeets(node.centre, node.half)) continue;
    bool inside = in;
    if (!inside) {
      if (squaredDistance(node.centre, node.half, ball_centre) > r2) continue;
      inside = squaredFarthest(node.centre, node.half, ball_centre) <= r2;
    }
    if (node.count == 0) {
      stack[top++] = {node.left, inside};
      stack[top++] = {node.right, inside};
      continue;
    }
    for (int i = node.first; i < node.first + node.count; ++i) {
      const Impl::Leaf& l = I.leaves[i];
      const double d[3] = {n.dot(l.p[0]) - n0, n.dot(l.p[1]) - n0, n.dot(l.p[2]) - n0};
      const bool above[3] = {d[0] > 0, d[1] > 0, d[2] > 0};
      if (above[0] == above[1] && above[1] == above[2]) continue;
      if (!inside && squaredDistance(l.centre, l.half, ball_centre) > r2) continue;
      Segment s{-1, -1, Vec2::Zero(), Vec2::Zero()};
      for (int k = 0; k < 3; ++k) {
        const int k1 = k == 2 ? 0 : k + 1;
        if (above[k] == above[k1]) continue;
        const Vec2 p = edgePoint(l.v[k], l.p[k], d[k], l.v[k1], l.p[k1], d[k1]);
        if (above[k]) {  // descending (above -> below, counter-clockwise): the curve enters here
          s.from_edge = l.edge[k];
          s.from = p;
        } else {
          s.to_edge = l.edge[k];
          s.to = p;
        }
      }
      segs.push_back(s);
    }
  }
  out.faces = static_cast<int>(segs.size());
  // Link segments by edge: next(s) is the segment that starts at s's end
  // edge. A per-thread table indexed by edge (reset after use) keeps this
  // linear in the number of segments.
  thread_local std::vector<int> starts, ends;
  if (starts.size() < static_cast<size_t>(m.numEdges())) {
    starts.assign(m.numEdges(), -1);
    ends.assign(m.numEdges(), -1);
  }
  for (size_t i = 0; i < segs.size(); ++i) {
    starts[segs[i].from_edge] = static_cast<int>(i);
    ends[segs[i].to_edge] = static_cast<int>(i);
  }
  std::vector<char> used(segs.size(), 0);
  auto walk = [&](int start, bool open) {
    SectionChain c;
    int s = start;
    while (s >= 0 && !used[s]) {
      used[s] = 1;
      c.points.push_back(segs[s].from);
      const int next = starts[segs[s].to_edge];
      if (next < 0) {  // leaves the ball
        c.points.push_back(segs[s].to);
        break;
      }
      s = next;
    }
    c.closed = !open;
    for (const Vec2& p : c.points) c.box.extend(p);
    if (c.closed) c.area = signedArea(c.points);
    out.chains.push_back(std::move(c));
  };
  // Open chains first (their first segment has no predecessor), then cycles.
  for (size_t i = 0; i < segs.size(); ++i)
    if (!used[i] && ends[segs[i].from_edge] < 0) walk(static_cast<int>(i), true);
  for (size_t i = 0; i < segs.size(); ++i)
    if (!used[i]) walk(static_cast<int>(i), false);
  for (const Segment& sg : segs) starts[sg.from_edge] = ends[sg.to_edge] = -1;
  return out;
}

double signedArea(const std::vector<Vec2>& p) {
  double a = 0;
  for (size_t i = 0, j = p.size() - 1; i < p.size(); j = i++) a += p[j].x() * p[i].y() - p[i].x() * p[j].y();
  return 0.5 * a;
}

double polylineLength(const std::vector<Vec2>& p, bool closed) {
  double l = 0;
  for (size_t i = 1; i < p.size(); ++i) l += (p[i] - p[i - 1]).norm();
  if (closed && p.size() > 1) l += (p.front() - p.back()).norm();
  return l;
}

bool insidePolygon(const std::vector<Vec2>& poly, const Vec2& q) {
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[j];
    if ((a.y() > q.y()) != (b.y() > q.y())) {
      const double x = a.x() + (q.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (q.x() < x) in = !in;
    }
  }
  return in;
}

std::vector<Vec2> convexHull(std::vector<Vec2> p) {
  std::sort(p.begin(), p.end(), [](const Vec2& a, const Vec2& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  auto cross = [](const Vec2& o, const Vec2& a, const Vec2& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Vec2> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

namespace {

double pointSegment(const Vec2& q, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0 ? std::clamp((q - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (a + t * ab - q).norm();
}

double orient(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

/// Proper or touching intersection of segments ab and cd.
bool segmentsMeet(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0))) return true;
  auto on = [](const Vec2& p, const Vec2& q, const Vec2& r) {  // r on segment pq, given collinear
    return std::min(p.x(), q.x()) <= r.x() && r.x() <= std::max(p.x(), q.x()) && std::min(p.y(), q.y()) <= r.y() &&
           r.y() <= std::max(p.y(), q.y());
  };
  return (o1 == 0 && on(a, b, c)) || (o2 == 0 && on(a, b, d)) || (o3 == 0 && on(c, d, a)) || (o4 == 0 && on(c, d, b));
}

}  // namespace

double distanceToPolyline(const std::vector<Vec2>& p, bool closed, const Vec2& q) {
  if (p.empty()) return std::numeric_limits<double>::infinity();
  if (p.size() == 1) return (p[0] - q).norm();
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 1; i < p.size(); ++i) best = std::min(best, pointSegment(q, p[i - 1], p[i]));
  if (closed) best = std::min(best, pointSegment(q, p.back(), p.front()));
  return best;
}

double distanceBetween(const std::vector<Vec2>& a, bool a_closed, const std::vector<Vec2>& b, bool b_closed) {
  double best = std::numeric_limits<double>::infinity();
  const size_t na = a.size(), nb = b.size();
  if (na < 2 || nb < 2) return best;
  const size_t ea = a_closed ? na : na - 1, eb = b_closed ? nb : nb - 1;
  // Segment boxes of b, to skip pairs whose boxes are already farther apart than the best so far.
  std::vector<Eigen::AlignedBox2d> boxes(eb);
  for (size_t j = 0; j < eb; ++j) {
    boxes[j] = Eigen::AlignedBox2d(b[j]);
    boxes[j].extend(b[(j + 1) % nb]);
  }
  for (size_t i = 0; i < ea; ++i) {
    const Vec2 &p = a[i], &q = a[(i + 1) % na];
    Eigen::AlignedBox2d pb(p);
    pb.extend(q);
    for (size_t j = 0; j < eb; ++j) {
      if (pb.exteriorDistance(boxes[j]) >= best) continue;
      const Vec2 &r = b[j], &s = b[(j + 1) % nb];
      if (segmentsMeet(p, q, r, s)) return 0;
      best = std::min({best, pointSegment(p, r, s), pointSegment(q, r, s), pointSegment(r, p, q), pointSegment(s, p, q)});
    }
  }
  return best;
}

namespace {

/// The edges of a closed polygon in a uniform grid over its box, so that a
/// segment is tested only against the edges near it.
class EdgeGrid {
 public:
  explicit EdgeGrid(const std::vector<Vec2>& loop) : loop_(loop) {
    for (const Vec2& p : loop) box_.extend(p);
    const size_t m = loop.size();
    n_ = std::clamp(static_cast<int>(std::sqrt(static_cast<double>(m))), 1, 32);
    const Vec2 size = (box_.max() - box_.min()).cwiseMax(1e-12);
    inv_ = Vec2(n_ / size.x(), n_ / size.y());
    cells_.resize(static_cast<size_t>(n_) * n_);
    for (size_t i = 0; i < m; ++i) {
      Eigen::AlignedBox2d e(loop[i]);
      e.extend(loop[(i + 1) % m]);
      int x0, x1, y0, y1;
      range(e, x0, x1, y0, y1);
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) cells_[static_cast<size_t>(y) * n_ + x].push_back(static_cast<int>(i));
    }
  }
  const Eigen::AlignedBox2d& box() const { return box_; }
  /// Whether segment cd meets an edge of the polygon.
  bool meets(const Vec2& c, const Vec2& d) const {
    Eigen::AlignedBox2d sb(c);
    sb.extend(d);
    if (!sb.intersects(box_)) return false;
    const size_t m = loop_.size();
    int x0, x1, y0, y1;
    range(sb, x0, x1, y0, y1);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
        for (int i : cells_[static_cast<size_t>(y) * n_ + x]) {
          const Vec2& a = loop_[i];
          const Vec2& b = loop_[(i + 1) % m];
          if (std::max(a.x(), b.x()) < sb.min().x() || std::min(a.x(), b.x()) > sb.max().x() ||
              std::max(a.y(), b.y()) < sb.min().y() || std::min(a.y(), b.y()) > sb.max().y())
            continue;
          if (segmentsMeet(a, b, c, d)) return true;
        }
    return false;
  }

 private:
  /// The cells a box overlaps (clamped to the grid).
  void range(const Eigen::AlignedBox2d& b, int& x0, int& x1, int& y0, int& y1) const {
    auto cell = [&](double v, double lo, double inv) {
      return std::clamp(static_cast<int>(std::floor((v - lo) * inv)), 0, n_ - 1);
    };
    x0 = cell(b.min().x(), box_.min().x(), inv_.x());
    x1 = cell(b.max().x(), box_.min().x(), inv_.x());
    y0 = cell(b.min().y(), box_.min().y(), inv_.y());
    y1 = cell(b.max().y(), box_.min().y(), inv_.y());
  }
  const std::vector<Vec2>& loop_;
  Eigen::AlignedBox2d box_;
  int n_ = 1;
  Vec2 inv_ = Vec2::Ones();
  std::vector<std::vector<int>> cells_;
};

bool crossesIndexed(const EdgeGrid& grid, const SectionChain& chain) {
  if (!grid.box().intersects(chain.box)) return false;
  const size_t n = chain.points.size();
  const size_t edges = chain.closed ? n : n - 1;
  for (size_t j = 0; j < edges; ++j)
    if (grid.meets(chain.points[j], chain.points[(j + 1) % n])) return true;
  return false;
}

}  // namespace

bool crosses(const std::vector<Vec2>& loop, const SectionChain& chain) {
  if (loop.size() < 2 || chain.points.size() < 2) return false;
  return crossesIndexed(EdgeGrid(loop), chain);
}

LoopEvidence classifyLoop(const Section& section, const std::vector<Vec2>& loop, const Vec2& ring_point) {
  LoopEvidence ev;
  const auto& ch = section.chains;
  for (size_t i = 0; i < ch.size(); ++i) {
    if (ch[i].points.size() < 2) continue;
    const double d = distanceToPolyline(ch[i].points, ch[i].closed, ring_point);
    if (d < ev.ring_distance) {
      ev.ring_distance = d;
      ev.ring_chain = static_cast<int>(i);
    }
  }
  if (ev.ring_chain >= 0) {
    const SectionChain& rc = ch[ev.ring_chain];
    if (!rc.closed) {
      ev.ring_piece = ev.ring_chain;
    } else if (rc.area > 0) {
      ev.ring_piece = ev.ring_chain;
      ev.ring_piece_closed = true;
    } else {  // a hole: the piece is the smallest outer boundary around it
      double best = std::numeric_limits<double>::infinity();
      for (size_t i = 0; i < ch.size(); ++i)
        if (ch[i].closed && ch[i].area > 0 && ch[i].area < best && insidePolygon(ch[i].points, rc.points[0])) {
          best = ch[i].area;
          ev.ring_piece = static_cast<int>(i);
        }
      // The hole may sit in a piece that leaves the ball: then the piece is not closed.
      ev.ring_piece_closed = ev.ring_piece >= 0;
    }
  }
  if (loop.size() < 3) return ev;
  const EdgeGrid grid(loop);
  const Eigen::AlignedBox2d& lb = grid.box();
  for (size_t i = 0; i < ch.size(); ++i) {
    const SectionChain& c = ch[i];
    if (c.points.size() < 2) continue;
    if (crossesIndexed(grid, c)) {
      ++ev.crossed;
      continue;
    }
    if (!c.closed || !(c.area > 0)) continue;
    if (lb.contains(c.box) && insidePolygon(loop, c.points[0])) {
      ++ev.enclosed_pieces;
      if (static_cast<int>(i) == ev.ring_piece) ev.ring_piece_enclosed = true;
    }
  }
  return ev;
}

}  // namespace ropecage::grasp
