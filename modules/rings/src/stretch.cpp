#include "ropecage/rings/stretch.hpp"

#include <algorithm>
#include <functional>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "ropecage/rings/certificate.hpp"

namespace ropecage::rings {

using core::SurfaceMesh;
using Vec2 = Eigen::Vector2d;

namespace {

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

/// The sleeve laid out in the plane: portal i has 2D endpoints L[i], R[i]
/// (i = 0..n, portal n being portal 0 again after one turn). Endpoints that
/// are the same vertex in consecutive portals share a node id (and the
/// exact same coordinates).
struct Unfolding {
  std::vector<Vec2> L, R;
  std::vector<int> nodeL, nodeR;
};

void unfold(const SurfaceMesh& m, const std::vector<int>& p, Unfolding& u) {
  const int n = static_cast<int>(p.size());
  u.L.resize(n + 1);
  u.R.resize(n + 1);
  u.nodeL.resize(n + 1);
  u.nodeR.resize(n + 1);
  u.L[0] = Vec2(0, 0);
  u.R[0] = Vec2((m.position(m.head(p[0])) - m.position(m.tail(p[0]))).norm(), 0);
  int node = 0;
  u.nodeL[0] = node++;
  u.nodeR[0] = node++;
  for (int i = 0; i < n; ++i) {
    const int h = p[i];
    // The face's third vertex, from the portal's 2D edge e (its length is |h|).
    const Vec2 e = u.R[i] - u.L[i];
    const Vec2 perp(-e.y(), e.x());
    const Vec2& apex = m.apex(h);
    const Vec2 C = u.L[i] + apex.x() * e + apex.y() * perp;
    const int exit = m.twin(p[i + 1 < n ? i + 1 : 0]);
    if (exit == SurfaceMesh::next(h)) {  // leaves through b→c: next portal c→b
      u.L[i + 1] = C;
      u.nodeL[i + 1] = node++;
      u.R[i + 1] = u.R[i];
      u.nodeR[i + 1] = u.nodeR[i];
    } else {  // leaves through c→a: next portal a→c
      u.L[i + 1] = u.L[i];
      u.nodeL[i + 1] = u.nodeL[i];
      u.R[i + 1] = C;
      u.nodeR[i + 1] = node++;
    }
  }
}

struct Corner {
  int portal;  ///< the path touches an endpoint of this portal
  bool left;   ///< which endpoint
};

struct Path {
  std::vector<Corner> corners;
  double length = 0;
  double derivative = 0;  ///< d length / d t
};

/// Shortest path from P0 = L0 + t(R0 − L0) to its copy on portal n through
/// portals 1..n−1 (simple stupid funnel algorithm, with node identities).
/// Point at parameter t on portal i, exactly an endpoint at t = 0 and 1.
Vec2 onPortal(const Unfolding& u, int i, double t) {
  if (t == 0.0) return u.L[i];
  if (t == 1.0) return u.R[i];
  return u.L[i] + t * (u.R[i] - u.L[i]);
}

void measure(const Unfolding& u, double t, Path& path);

void funnel(const Unfolding& u, double t, Path& path) {
  const int n = static_cast<int>(u.L.size()) - 1;
  const Vec2 p0 = onPortal(u, 0, t);
  const Vec2 pn = onPortal(u, n, t);
  // At t = 0 or 1 the ends are vertices: give them their node identity so
  // portals sharing that vertex compare equal to the apex exactly.
  const int startNode = t == 0.0 ? u.nodeL[0] : (t == 1.0 ? u.nodeR[0] : -1);
  const int endNode = t == 0.0 ? u.nodeL[n] : (t == 1.0 ? u.nodeR[n] : -2);
  path.corners.clear();
  path.length = 0;
  Vec2 apex = p0, pl = p0, pr = p0;
  int apexNode = startNode, plNode = startNode, prNode = startNode;
  int li = 0, ri = 0;
  // Consecutive portals share one endpoint. A shared endpoint the last step
  // left outside the funnel (not its side point) stays outside: same apex,
  // same side point, same coordinates. It is skipped unless the funnel has
  // just restarted (`fresh`).
  bool fresh = true;
  for (int i = 1; i <= n; ++i) {
    const Vec2 left = i < n ? u.L[i] : pn;
    const Vec2 right = i < n ? u.R[i] : pn;
    const int lnode = i < n ? u.nodeL[i] : endNode;
    const int rnode = i < n ? u.nodeR[i] : endNode;
    const bool skip_right = !fresh && i < n && rnode == u.nodeR[i - 1] && rnode != prNode;
    const bool skip_left = !fresh && i < n && lnode == u.nodeL[i - 1] && lnode != plNode;
    fresh = false;
    // Right side.
    if (!skip_right && cross2(pr - apex, right - apex) >= 0) {
      if (apexNode == prNode || pr == apex || cross2(pl - apex, right - apex) < 0) {
        pr = right;
        prNode = rnode;
        ri = i;
      } else {
        if (li > 0 && li < n) path.corners.push_back({li, true});  // 0 / n: the end points themselves
        apex = pl;
        apexNode = plNode;
        pr = pl = apex;
        prNode = plNode = apexNode;
        ri = li;
        i = li;
        fresh = true;
        continue;
      }
    }
    // Left side.
    if (!skip_left && cross2(pl - apex, left - apex) <= 0) {
      if (apexNode == plNode || pl == apex || cross2(pr - apex, left - apex) > 0) {
        pl = left;
        plNode = lnode;
        li = i;
      } else {
        if (ri > 0 && ri < n) path.corners.push_back({ri, false});
        apex = pr;
        apexNode = prNode;
        pr = pl = apex;
        prNode = plNode = apexNode;
        li = ri;
        i = ri;
        fresh = true;
        continue;
      }
    }
  }
  measure(u, t, path);
}

/// Length of the path with these corners from portal 0 at t to portal n at t,
/// and its derivative in t (first variation at both ends).
void measure(const Unfolding& u, double t, Path& path) {
  const int n = static_cast<int>(u.L.size()) - 1;
  const Vec2 p0 = onPortal(u, 0, t);
  const Vec2 pn = onPortal(u, n, t);
  path.length = 0;
  const size_t nc = path.corners.size();
  auto corner = [&](size_t k) -> Vec2 {  // k = 0: P0, 1..nc: corners, nc+1: Pn
    if (k == 0) return p0;
    if (k == nc + 1) return pn;
    const Corner& c = path.corners[k - 1];
    return c.left ? u.L[c.portal] : u.R[c.portal];
  };
  Vec2 prev = p0;
  Vec2 first = Vec2::Zero(), last = Vec2::Zero();
  for (size_t k = 1; k <= nc + 1; ++k) {
    const Vec2 q = corner(k);
    const Vec2 d = q - prev;
    const double len = d.norm();
    path.length += len;
    if (len > 0) {
      if (first == Vec2::Zero() && (q - p0).norm() > 0) first = (q - p0).normalized();
      last = d / len;
    }
    prev = q;
  }
  path.derivative = -first.dot(u.R[0] - u.L[0]) + last.dot(u.R[n] - u.L[n]);
}

/// Crossing parameter s (0 = left endpoint, 1 = right) of the path on every
/// portal 0..n−1. Exact 0 or 1 where the path passes through the vertex.
/// A point of the path's polyline: P0 (portal 0), a corner, or Pn (portal n).
struct PathPoint {
  Vec2 p;
  int portal;
  int node;  // node id of the vertex the path touches there, -1 none
  int side;  // 0 left, 1 right
};

/// `q` is scratch.
void crossings(const Unfolding& u, const Path& path, double t, std::vector<double>& s, std::vector<PathPoint>& q) {
  const int n = static_cast<int>(u.L.size()) - 1;
  constexpr double kSnap = 1e-8;  // relative to the edge: far below any mesh feature
  s.assign(n, 0.0);
  s[0] = t;
  q.clear();
  const int n0 = t == 0.0 ? u.nodeL[0] : (t == 1.0 ? u.nodeR[0] : -1);
  const int nn = t == 0.0 ? u.nodeL[n] : (t == 1.0 ? u.nodeR[n] : -1);
  q.push_back({onPortal(u, 0, t), 0, n0, t == 1.0});
  for (const Corner& c : path.corners)
    q.push_back({c.left ? u.L[c.portal] : u.R[c.portal], c.portal, c.left ? u.nodeL[c.portal] : u.nodeR[c.portal],
                 c.left ? 0 : 1});
  q.push_back({onPortal(u, n, t), n, nn, t == 1.0});
  size_t k = 0;
  for (int i = 1; i < n; ++i) {
    while (k + 2 < q.size() && q[k + 1].portal < i) ++k;
    // Passing through an endpoint of this portal: exact 0 or 1.
    bool snapped = false;
    for (size_t j : {k, k + 1}) {
      if (q[j].node < 0) continue;
      if (q[j].node == u.nodeL[i]) {
        s[i] = 0.0;
        snapped = true;
      } else if (q[j].node == u.nodeR[i]) {
        s[i] = 1.0;
        snapped = true;
      }
    }
    if (snapped) continue;
    const Vec2 d = q[k + 1].p - q[k].p;
    const Vec2 e = u.R[i] - u.L[i];
    const double den = cross2(e, d);
    double si;
    if (std::abs(den) > 0) {
      si = cross2(q[k].p - u.L[i], d) / den;
    } else {
      si = (q[k].p - u.L[i]).dot(e) / e.squaredNorm();
    }
    // A path running straight through a vertex (within rounding) passes
    // through the vertex.
    s[i] = si <= kSnap ? 0.0 : (si >= 1 - kSnap ? 1.0 : si);
  }
}

/// Best crossing t on portal 0: the length is convex in t, so bisect on
/// the sign of its derivative. The path is never evaluated exactly at an
/// endpoint (a vertex), where the funnel's start would be degenerate;
/// `at_end` says when the minimum is there.
/// Crossing on portal 0 that is optimal for a fixed first corner q1 and last
/// corner qm: the straight line from q1 to qm carried back through the
/// sleeve's rigid motion (portal n → portal 0) cuts portal 0 there.
double straightT(const Unfolding& u, const Vec2& q1, const Vec2& qm) {
  const int n = static_cast<int>(u.L.size()) - 1;
  const Vec2 e0 = u.R[0] - u.L[0], en = u.R[n] - u.L[n];
  // Rotation taking en to e0 (both have the same length).
  const double c = e0.dot(en), s = cross2(en, e0);
  const double norm = std::hypot(c, s);
  Eigen::Matrix2d rot;
  rot << c / norm, -s / norm, s / norm, c / norm;
  const Vec2 back = u.L[0] + rot * (qm - u.L[n]);  // qm in portal 0's frame
  const Vec2 d = back - q1;
  const double den = cross2(e0, d);
  if (std::abs(den) < 1e-300) return -1;
  return std::clamp(cross2(q1 - u.L[0], d) / den, 0.0, 1.0);
}

/// The funnel at t when it has the same corners as `path` (the funnel at
/// another t): only the two end segments move, and the corners between
/// them form the shortest path from the first corner to the last whatever
/// t is. That holds when each end segment crosses the portals before its
/// corner strictly inside, and the path still wraps round the first and
/// last corner (turns towards its vertex). Then `path` is re-measured at t
/// and true is returned; false (path unchanged) when that cannot be
/// shown, for the full funnel to decide.
bool keepCorners(const Unfolding& u, double t, Path& path) {
  const int n = static_cast<int>(u.L.size()) - 1;
  const size_t nc = path.corners.size();
  if (nc == 0 || !(t > 1e-9 && t < 1 - 1e-9)) return false;
  const Vec2 p0 = onPortal(u, 0, t);
  const Vec2 pn = onPortal(u, n, t);
  auto at = [&](const Corner& c) -> const Vec2& { return c.left ? u.L[c.portal] : u.R[c.portal]; };
  auto node = [&](int i, bool left) { return left ? u.nodeL[i] : u.nodeR[i]; };
  constexpr double kInside = 1e-9;  // crossing parameter margin from either endpoint
  // The segment a→b crosses portals [from, to] strictly inside.
  auto inside = [&](const Vec2& a, const Vec2& b, int from, int to) {
    const Vec2 d = b - a;
    for (int i = from; i <= to; ++i) {
      const Vec2 e = u.R[i] - u.L[i];
      const double den = cross2(e, d);
      if (!(std::abs(den) > 0)) return false;
      const double si = cross2(a - u.L[i], d) / den;
      if (!(si > kInside && si < 1 - kInside)) return false;
    }
    return true;
  };
  // Turn at corner c from a to b: towards its vertex (left: counter-clockwise).
  auto wraps = [&](const Corner& c, const Vec2& a, const Vec2& b) {
    const Vec2 q = at(c);
    const Vec2 in = q - a, out = b - q;
    const double turn = cross2(in, out);
    const double scale = in.norm() * out.norm();
    return c.left ? turn > 1e-12 * scale : turn < -1e-12 * scale;
  };
  const Corner& f = path.corners.front();
  const Corner& l = path.corners.back();
  int first = f.portal;  // first portal with the first corner's vertex
  while (first > 1 && node(first - 1, f.left) == node(f.portal, f.left)) --first;
  int last = l.portal;  // last portal with the last corner's vertex
  while (last < n - 1 && node(last + 1, l.left) == node(l.portal, l.left)) ++last;
  // A corner at an endpoint of portal 0 (n): the end segment would run along that portal.
  if (node(first - 1, f.left) == node(f.portal, f.left) || node(last + 1, l.left) == node(l.portal, l.left))
    return false;
  const Vec2& second = nc > 1 ? at(path.corners[1]) : pn;
  const Vec2& before_last = nc > 1 ? at(path.corners[nc - 2]) : p0;
  if (!inside(p0, at(f), 1, first - 1) || !inside(at(l), pn, last + 1, n - 1)) return false;
  if (!wraps(f, p0, second) || !wraps(l, before_last, pn)) return false;
  measure(u, t, path);
  return true;
}

/// Fixed point on the funnel's combinatorics: solve for t with the current
/// first and last corners, recompute the funnel, repeat until the corners
/// stop changing (usually two or three funnels). Returns −1 if it does not
/// settle, leaving the search to optimiseT.
double combinatorialT(const Unfolding& u, double t0, Path& work, double& work_t) {
  const int n = static_cast<int>(u.L.size()) - 1;
  double t = t0;
  auto ends = [&](const Path& p, Vec2& q1, Vec2& qm) {
    if (p.corners.empty()) {
      // No corner: the ring is straight all round; minimise |T(P) − P|.
      const Vec2 A = u.L[n] - u.L[0];
      const Vec2 B = (u.R[n] - u.L[n]) - (u.R[0] - u.L[0]);
      const double bb = B.squaredNorm();
      return bb > 0 ? std::clamp(-A.dot(B) / bb, 0.0, 1.0) : t;
    }
    const Corner& f = p.corners.front();
    const Corner& l = p.corners.back();
    q1 = f.left ? u.L[f.portal] : u.R[f.portal];
    qm = l.left ? u.L[l.portal] : u.R[l.portal];
    return -2.0;
  };
  std::pair<int, int> prev{-1, -1};
  for (int it = 0; it < 8; ++it) {
    funnel(u, t, work);
    work_t = t;
    const std::pair<int, int> key =
        work.corners.empty() ? std::pair<int, int>{-3, -3}
                             : std::pair<int, int>{2 * work.corners.front().portal + work.corners.front().left,
                                                   2 * work.corners.back().portal + work.corners.back().left};
    if (key == prev) return t;
    prev = key;
    Vec2 q1 = Vec2::Zero(), qm = Vec2::Zero();
    const double direct = ends(work, q1, qm);
    const double next = direct > -2.0 ? direct : straightT(u, q1, qm);
    if (next < 0) return -1;
    if (next == t) return t;  // the funnel at next is `work` itself: same corners, same t
    t = next;
    if (keepCorners(u, t, work)) {  // the funnel at next has these corners too: the fixed point
      work_t = t;
      return t;
    }
  }
  return -1;
}

/// `work` ends as funnel(u, work_t): the caller reuses it when work_t is
/// the t returned (most rounds: the combinatorial search's last funnel).
double optimiseT(const Unfolding& u, int iterations, bool* at_end, double hint, double tolerance, Path& work,
                 double& work_t, bool end_restart = false) {
  auto D = [&](double t) {
    funnel(u, t, work);
    work_t = t;
    return work.derivative;
  };
  auto L = [&](double t) {
    funnel(u, t, work);
    work_t = t;
    return work.length;
  };
  *at_end = true;
  {
    const double tc = combinatorialT(u, hint > 0 && hint < 1 ? hint : 0.5, work, work_t);
    // Near an endpoint the minimum may be a kink at the vertex: leave that
    // to the bracketed search below.
    if (tc > 1e-9 && tc < 1 - 1e-9) {
      *at_end = false;
      return tc;
    }
    // The corners' fixed point clamped to an end of the portal: the ring
    // runs through (or next to) that endpoint's vertex. With `end_restart`
    // the caller starts the strip at a portal crossed inside instead (where
    // that vertex is an ordinary corner) and searches there, `work` being
    // the funnel at this end; otherwise, the length being convex in t, the
    // warm bracket around the hint cannot hold the minimum, so go straight
    // to the ends' test below (two funnels fewer).
    if ((tc == 0.0 || tc == 1.0) && end_restart && work_t == tc) return tc;
    if (tc == 0.0 || tc == 1.0) hint = -1;
  }
  double a = 0, fa = 0, b = 1, fb = 0;
  bool bracketed = false;
  if (hint > 0 && hint < 1) {  // warm start: the crossing moved little since the last round
    a = std::max(0.0, hint - 0.02);
    b = std::min(1.0, hint + 0.02);
    fa = D(a);
    fb = D(b);
    bracketed = fa < 0 && fb > 0;
  }
  if (!bracketed) {
    a = 0;
    fa = D(0.0);
    if (fa >= 0) return 0.0;
    b = 1;
    fb = D(1.0);
    if (fb <= 0) return 1.0;
  }
  // Illinois regula falsi on the (continuous, increasing) derivative, with
  // a bisection step whenever the secant step leaves the bracket.
  const double scale = (u.R[0] - u.L[0]).norm();
  int side = 0;
  double t = 0.5;
  for (int it = 0; it < iterations && b - a > tolerance; ++it) {
    t = (a * fb - b * fa) / (fb - fa);
    if (!(t > a && t < b)) t = 0.5 * (a + b);
    const double ft = D(t);
    if (std::abs(ft) <= std::max(1e-14, 0.1 * tolerance) * scale) break;
    if (ft < 0) {
      a = t;
      fa = ft;
      if (side == -1) fb *= 0.5;
      side = -1;
    } else {
      b = t;
      fb = ft;
      if (side == 1) fa *= 0.5;
      side = 1;
    }
  }
  if (t < 1e-12) return 0.0;
  if (t > 1 - 1e-12) return 1.0;
  // A minimum at a vertex is a kink: take the endpoint itself when it is no longer.
  if (t < 1e-9 && L(0.0) <= L(t)) return 0.0;
  if (t > 1 - 1e-9 && L(1.0) <= L(t)) return 1.0;
  *at_end = false;
  return t;
}

/// A ring whose pushes stall is converged when no vertex angle is below
/// π − this: the residual a certified ring may have (certificate.hpp).
constexpr double kStallResidual = 1e-6;

/// Removes U-turns (a portal followed by its own twin) until none is left
/// (`st` is scratch).
void cancelUturns(const SurfaceMesh& m, std::vector<int>& p, std::vector<int>& st) {
  st.clear();
  for (int h : p) {
    if (!st.empty() && h == m.twin(st.back()))
      st.pop_back();
    else
      st.push_back(h);
  }
  size_t b = 0;
  while (st.size() - b >= 2 && st[b] == m.twin(st.back())) {
    st.pop_back();
    ++b;
  }
  p.assign(st.begin() + b, st.end());
}

/// A run of consecutive portals (cyclic) sharing vertex v on one side.
struct Run {
  int vertex;
  bool left;
  int first, last;  ///< portal indices, first may be > last when it wraps
  double outer;     ///< angle on the side away from the sleeve (rad)
  int point;        ///< index in the ring's point list
};

/// The angle at a run's vertex on the sleeve's side of the ring, measured in
/// the unfolding: between the ring's points before and after the run, within
/// the fan of sleeve faces at the vertex (faces first−1 .. last: the inner
/// ones whole, the two end ones in part), which picks the turn when the fan
/// is wider than π (or, at a saddle, than 2π). A neighbouring point may be a
/// vertex itself (the ring runs along an edge): it is a portal's endpoint in
/// the unfolding. NaN where the unfolding cannot tell: the seam (portal 0)
/// lies between the neighbouring points, the sleeve leaves none of the
/// vertex's faces outside (it may wrap round the vertex), or the turn falls
/// outside the fan.
double sleeveSideAngle(const SurfaceMesh& m, const Unfolding& u, const std::vector<int>& p, const std::vector<double>& s,
                       const Run& run, int prev_portal, int next_portal) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!(run.first >= 1 && run.first <= run.last && prev_portal < run.first && next_portal > run.last)) return nan;
  if (m.tail(SurfaceMesh::prev(p[run.first - 1])) != run.vertex) return nan;
  if (run.last - run.first + 2 >= m.valence(run.vertex)) return nan;  // no face left outside: the sleeve may wrap round it
  double whole = 0;
  for (int i = run.first; i < run.last; ++i) whole += m.cornerAngle(run.left ? p[i] : SurfaceMesh::next(p[i]));
  const double in_part = m.cornerAngle(SurfaceMesh::prev(p[run.first - 1]));
  const double out_part = m.cornerAngle(run.left ? p[run.last] : SurfaceMesh::next(p[run.last]));
  const Vec2& v = run.left ? u.L[run.first] : u.R[run.first];
  const Vec2 a = onPortal(u, prev_portal, s[prev_portal]) - v;
  const Vec2 b = onPortal(u, next_portal, s[next_portal]) - v;
  // From a to b through the sleeve: counter-clockwise round a vertex on its
  // left side, clockwise round one on its right.
  double turn = std::atan2(cross2(a, b), a.dot(b));  // (−π, π], counter-clockwise from a to b
  if (!run.left) turn = -turn;
  if (turn < 0) turn += 2 * M_PI;
  const double lo = whole - 1e-12, hi = whole + in_part + out_part + 1e-12;
  while (turn < lo) turn += 2 * M_PI;
  if (turn > hi) return nan;
  return std::min(turn, m.angleSum(run.vertex));
}

int sharedVertexAll(const SurfaceMesh& m, const std::vector<int>& p) {
  bool allL = true, allR = true;
  const int a = m.tail(p[0]), b = m.head(p[0]);
  for (int h : p) {
    allL = allL && m.tail(h) == a;
    allR = allR && m.head(h) == b;
    if (!allL && !allR) return -1;
  }
  return allL ? a : (allR ? b : -1);
}

/// The replacement portals that carry the ring around the other side of the
/// run's vertex: from face(p[first−1]) to face(p[last]).
bool otherSide(const SurfaceMesh& m, const std::vector<int>& p, int first, int last, bool left,
               std::vector<int>& out) {
  const int n = static_cast<int>(p.size());
  const int start = m.twin(p[first]);  // in face(p[first-1])
  const int end_face = SurfaceMesh::faceOf(p[last]);
  const int v = left ? m.tail(p[first]) : m.head(p[first]);
  out.clear();
  // The fan winds all the way round v: the ring enters and leaves it through
  // the same face, so it simply cuts across that face.
  if (SurfaceMesh::faceOf(p[(first + n - 1) % n]) == end_face) return true;
  int q = left ? m.twin(SurfaceMesh::next(start)) : m.twin(SurfaceMesh::prev(start));
  // A full turn round v without reaching the face: not a fan of v (the
  // valence is counted only past ordinary fans).
  for (int k = 0;; ++k) {
    if (k >= 32 && k >= m.valence(v) + 2) return false;
    out.push_back(q);
    if (SurfaceMesh::faceOf(q) == end_face) return true;
    q = left ? m.twin(SurfaceMesh::next(q)) : m.twin(SurfaceMesh::prev(q));
  }
}


struct PushScratch {
  std::vector<int> run_at;   // the chosen run starting at portal i
  std::vector<char> inside;  // portal i is in a chosen run
  std::vector<int> repl;
};

/// The sleeve with every chosen run replaced by the other side of its vertex.
/// `s` (the crossings of this round) picks where the new sleeve starts: at
/// the portal crossed farthest inside, away from every push, so that the
/// next round's portal 0 is crossed in its interior again (no restart at a
/// vertex) and this crossing is a good first guess for it. Returns that
/// portal and its crossing through `start` (portal −1: none found, the
/// start is arbitrary).
bool applyPushes(const SurfaceMesh& m, const std::vector<int>& p, const std::vector<Run>& chosen,
                 const std::vector<double>& s, std::vector<int>& next_p, std::pair<int, double>& start,
                 PushScratch& scratch) {
  const int n = static_cast<int>(p.size());
  std::vector<int>& run_at = scratch.run_at;
  std::vector<char>& inside = scratch.inside;
  run_at.assign(n, -1);
  inside.assign(n, 0);
  for (size_t k = 0; k < chosen.size(); ++k) {
    const Run& run = chosen[k];
    run_at[run.first] = static_cast<int>(k);
    const int len = (run.last - run.first + n) % n + 1;
    for (int j = 0, i = run.first; j < len; ++j, i = i + 1 < n ? i + 1 : 0) inside[i] = 1;
  }
  // Start at a portal outside every chosen run and not next to one, crossed
  // nearest to its middle; failing that, the first portal outside every run.
  int origin = -1;
  start = {-1, -1.0};
  double best = 0.5 - 1e-6;  // |s − ½| below this: crossed at least 1e-6 of the edge inside
  for (int i = 0; i < n; ++i) {
    if (inside[i] || inside[i + 1 < n ? i + 1 : 0] || inside[i > 0 ? i - 1 : n - 1]) continue;
    const double d = std::abs(s[i] - 0.5);
    if (d < best) {
      best = d;
      origin = i;
      if (d < 0.25) break;  // good enough: well inside the edge
    }
  }
  if (origin >= 0) {
    start = {p[origin], s[origin]};
  } else {
    origin = 0;
    for (int i = 0; i < n; ++i)
      if (!inside[i]) {
        origin = i;
        break;
      }
  }
  next_p.clear();
  next_p.reserve(n + 16);
  std::vector<int>& repl = scratch.repl;
  int i = 0;
  while (i < n) {
    const int idx = origin + i < n ? origin + i : origin + i - n;
    const Run* run = run_at[idx] >= 0 ? &chosen[run_at[idx]] : nullptr;
    if (!run) {
      next_p.push_back(p[idx]);
      ++i;
      continue;
    }
    if (!otherSide(m, p, run->first, run->last, run->left, repl)) return false;
    next_p.insert(next_p.end(), repl.begin(), repl.end());
    i += (run->last - run->first + n) % n + 1;
  }
  return true;
}

/// Per-face marks cleared by a new token instead of refilled.
struct FaceStamps {
  std::vector<unsigned> stamp;
  unsigned token = 0;
};

bool crossesAFaceTwice(const SurfaceMesh& m, const std::vector<int>& p, FaceStamps& marks) {
  std::vector<unsigned>& stamp = marks.stamp;
  unsigned& token = marks.token;
  if (stamp.size() < static_cast<size_t>(m.numFaces())) {
    stamp.assign(m.numFaces(), 0);
    token = 0;
  }
  if (++token == 0) {
    std::fill(stamp.begin(), stamp.end(), 0);
    token = 1;
  }
  for (int h : p) {
    unsigned& s = stamp[SurfaceMesh::faceOf(h)];
    if (s == token) return true;
    s = token;
  }
  return false;
}

/// Everything a stretchRing call reuses from the last one on its thread
/// (one thread-local lookup per call, not per round).
struct Scratch {
  Unfolding u;
  Path path;
  std::vector<double> s;
  std::vector<PathPoint> polyline;
  std::vector<int> uturns;
  PushScratch pushes;
  FaceStamps faces;
  std::vector<unsigned> blocked;  // vertices a push of this round blocks, by round token
  unsigned block_token = 0;
  std::vector<Run> runs, push, chosen;
  std::vector<char> taken;
  std::vector<int> point_portal;  // per ring point, the portal it is at
};

/// This thread's scratch. Not inlined: a thread-local the compiler can see
/// gets its address looked up again (__tls_get_addr) in every helper it
/// specialises for it — 5 % of the planner's time.
__attribute__((noinline)) Scratch& threadScratch() {
  thread_local Scratch scratch;
  return scratch;
}

}  // namespace

StretchResult stretchRing(const SurfaceMesh& m, const Sleeve& initial, double diagonal, const StretchOptions& o,
                          const std::function<bool(const StretchResult&)>& stop, const std::atomic<bool>* cancel) {
  if (!isValidSleeve(m, initial)) throw std::invalid_argument("stretchRing: the initial curve is not a closed strip");
  StretchResult r;
  std::vector<int> p = initial.portals;
  const double collapse = o.collapse_length * diagonal;
  Scratch& S = threadScratch();
  // Vertices a push of this round blocks (itself and its neighbours), by round token.
  std::vector<unsigned>& blocked = S.blocked;
  unsigned& block_token = S.block_token;
  if (blocked.size() < static_cast<size_t>(m.numVertices())) {
    blocked.assign(m.numVertices(), 0);
    block_token = 0;
  }
  double best_length = std::numeric_limits<double>::infinity();
  int last_portal0 = -1;
  double last_t = -1;
  int stalls = 0;
  std::vector<int> next_p;  // the next round's portals (buffers swapped with p)
  // This round's crossings `s` and points `at` describe p (false once p has been pushed).
  bool current = false;
  // The vertex the ring passes through at portal i (crossed at an endpoint), else −1.
  auto vertexAt = [&](int i) -> int {
    const std::vector<double>& s = S.s;
    if (s[i] == 0.0) return m.tail(p[i]);
    if (s[i] == 1.0) return m.head(p[i]);
    return -1;
  };
  // The ring point at portal i: its vertex where crossed there, else the edge point.
  auto pointAt = [&](int i) {
    const int v = vertexAt(i);
    return v >= 0 ? vertexPoint(m, v) : edgePoint(m, m.tail(p[i]), m.head(p[i]), S.s[i]);
  };
  auto materialize = [&] {
    r.points.clear();
    for (int i : S.point_portal) r.points.push_back(pointAt(i));
    r.length = closedLength(r.points);
  };
  cancelUturns(m, p, S.uturns);  // after that, each round's push step leaves none
  for (r.rounds = 0;; ++r.rounds) {
    if (cancel && cancel->load(std::memory_order_relaxed)) {
      r.stopped = true;
      break;
    }
    if (p.size() < 3) {
      r.collapsed = true;
      r.collapse_reason = "collapsed into one face";
      break;
    }
    const int around = sharedVertexAll(m, p);
    if (around >= 0) {
      r.collapsed = true;
      r.collapse_reason = "shrank to a point around vertex " + std::to_string(around);
      break;
    }
    Unfolding& u = S.u;
    unfold(m, p, u);
    bool at_end = false;
    Path& path = S.path;
    double path_t = -1;
    const double hint = p[0] == last_portal0 ? last_t : -1;
    double t = optimiseT(u, o.bisection_iterations, &at_end, hint, 1e-15, path, path_t, true);
    if (path_t != t) funnel(u, t, path);
    std::vector<double>& s = S.s;
    crossings(u, path, t, s, S.polyline);
    if (at_end) {
      // The ring passes through an endpoint of portal 0: start the strip at
      // a portal it crosses in the interior instead, so that vertex becomes
      // an ordinary corner of the funnel.
      const int nn = static_cast<int>(p.size());
      bool rotated = false;
      for (int j = 1; j < nn; ++j) {
        if (s[j] > 1e-9 && s[j] < 1 - 1e-9) {
          const double guess = s[j];  // the ring found crosses the new portal 0 there
          std::rotate(p.begin(), p.begin() + j, p.end());
          unfold(m, p, u);
          t = optimiseT(u, o.bisection_iterations, &at_end, guess, 1e-15, path, path_t);
          if (path_t != t) funnel(u, t, path);
          crossings(u, path, t, s, S.polyline);
          rotated = true;
          break;
        }
      }
      if (!rotated) {  // no portal crossed inside: the search on portal 0 decides, as without the restart
        t = optimiseT(u, o.bisection_iterations, &at_end, hint, 1e-15, path, path_t);
        if (path_t != t) funnel(u, t, path);
        crossings(u, path, t, s, S.polyline);
      }
    }
    last_portal0 = p[0];
    last_t = t;
    const int n = static_cast<int>(p.size());
    // Ring points (as the portal each one is at); runs of portals crossed at
    // one vertex become one point. SurfacePoints are made only where needed.
    std::vector<int>& at = S.point_portal;
    at.clear();
    std::vector<Run>& runs = S.runs;
    runs.clear();
    // Start at a portal that does not continue the previous one's vertex.
    int start = 0;
    for (int i = 0; i < n; ++i) {
      const int v = vertexAt(i), w = vertexAt(i > 0 ? i - 1 : n - 1);
      if (v < 0 || v != w) {
        start = i;
        break;
      }
    }
    for (int j = 0, i = start; j < n; ++j, i = i + 1 < n ? i + 1 : 0) {
      const int v = vertexAt(i);
      if (v >= 0) {
        if (!runs.empty() && runs.back().vertex == v && runs.back().last == (i > 0 ? i - 1 : n - 1)) {
          runs.back().last = i;
          continue;
        }
        runs.push_back({v, s[i] == 0.0, i, i, 0.0, static_cast<int>(at.size())});
      }
      at.push_back(i);
    }
    current = true;
    r.length = path.length;  // the 3D length of the points once they are made (to rounding)
    if (r.length < collapse) {
      r.collapsed = true;
      r.collapse_reason = "shorter than the collapse length";
      break;
    }
    // Node operator: vertices whose outer angle is below π.
    const int np = static_cast<int>(at.size());
    std::vector<Run>& push = S.push;
    push.clear();
    for (Run& run : runs) {
      const int prev_portal = at[(run.point + np - 1) % np], next_portal = at[(run.point + 1) % np];
      const double strip = sleeveSideAngle(m, u, p, s, run, prev_portal, next_portal);
      if (std::isnan(strip)) {  // the unfolding cannot tell (see sleeveSideAngle): measured on the mesh
        double ccw = 0, cw = 0;
        if (!vertexSideAngles(m, run.vertex, pointAt(prev_portal), pointAt(next_portal), &ccw, &cw)) continue;
        run.outer = std::min(ccw, cw);
      } else {
        run.outer = std::min(strip, m.angleSum(run.vertex) - strip);
      }
      if (run.outer < M_PI - o.angle_tolerance) {
        // The fan to replace is every consecutive portal with v on this side,
        // including those crossed elsewhere (a ring running along an edge
        // into v crosses the edge's portal at its other end).
        auto has = [&](int i) { return (run.left ? m.tail(p[i]) : m.head(p[i])) == run.vertex; };
        int len = (run.last - run.first + n) % n + 1;
        while (len < n && has((run.first + n - 1) % n)) {
          run.first = (run.first + n - 1) % n;
          ++len;
        }
        while (len < n && has((run.last + 1) % n)) {
          run.last = (run.last + 1) % n;
          ++len;
        }
        push.push_back(run);
      }
    }
    if (push.empty()) {
      r.converged = true;
      break;
    }
    if (stop) {
      materialize();  // what the callback sees
      r.sleeve.portals = p;
      if (stop(r)) {
        r.stopped = true;
        break;
      }
    }
    // Pushes that no longer shorten the ring beyond rounding (a vertex whose
    // angles are both within a hair of π), or that swap it between strips of
    // the same length: converged to machine precision. Measured against the
    // shortest length so far, so that an oscillation cannot reset it.
    if (r.length < best_length * (1 - 1e-13)) {
      best_length = r.length;
      stalls = 0;
    } else if (++stalls >= 3) {
      // Converged only if every vertex left to push is within the residual
      // a certified ring may have (1e-6 rad below π), the worst one included.
      double worst = M_PI;
      for (const Run& run : push) worst = std::min(worst, run.outer);
      r.converged = worst >= M_PI - kStallResidual;
      break;
    }
    if (r.rounds >= o.max_rounds) break;
    // Push the worst first; skip runs that touch one already chosen.
    std::sort(push.begin(), push.end(), [](const Run& a, const Run& b) { return a.outer < b.outer; });
    // Pushes in one round must not interact: their vertices are pairwise
    // non-adjacent (their outer fans share no face) and their runs are apart.
    std::vector<char>& taken = S.taken;
    taken.assign(n, 0);
    std::vector<Run>& chosen = S.chosen;
    chosen.clear();
    if (++block_token == 0) {
      std::fill(blocked.begin(), blocked.end(), 0);
      block_token = 1;
    }
    for (const Run& run : push) {
      const int len = (run.last - run.first + n) % n + 1;
      if (len + 2 > n) continue;
      if (blocked[run.vertex] == block_token) continue;
      bool free = true;
      const int from = run.first > 0 ? run.first - 1 : n - 1;  // the run and a portal either side
      for (int k = 0, i = from; k < len + 2 && free; ++k, i = i + 1 < n ? i + 1 : 0) free = !taken[i];
      if (!free) continue;
      for (int k = 0, i = from; k < len + 2; ++k, i = i + 1 < n ? i + 1 : 0) taken[i] = 1;
      chosen.push_back(run);
      blocked[run.vertex] = block_token;
      const int h0 = m.vertexHalfedge(run.vertex);
      int h = h0;
      do {
        blocked[m.head(h)] = block_token;
        h = m.rotateCCW(h);
      } while (h != h0);
    }
    if (chosen.empty()) chosen.push_back(push.front());
    std::pair<int, double> next_start{-1, -1.0};
    bool failed = false;
    // Several pushes at once can make the strip cross itself where one at a
    // time would not: then fall back to the worst vertex alone.
    for (int attempt = 0; attempt < 2; ++attempt) {
      if (attempt == 1) chosen.resize(1);
      failed = !applyPushes(m, p, chosen, s, next_p, next_start, S.pushes);
      if (!failed) cancelUturns(m, next_p, S.uturns);
      if (failed || chosen.size() == 1 || !crossesAFaceTwice(m, next_p, S.faces) ||
          crossesAFaceTwice(m, p, S.faces))
        break;
    }
    if (failed) break;
    r.pushes += static_cast<int>(chosen.size());
    p.swap(next_p);  // U-turns already cancelled
    current = false;
    if (!p.empty() && p[0] == next_start.first) {  // the new portal 0 (unless cancelUturns removed it): its hint
      last_portal0 = next_start.first;
      last_t = next_start.second;
    }
#ifndef NDEBUG  // every round in debug builds (the sanitizer runs); release builds check the result once
    if (p.size() >= 3 && !isValidStrip(m, p))
      throw std::logic_error("stretchRing: push produced an invalid strip");
#endif
  }
  if (p.size() >= 3 && !isValidStrip(m, p)) throw std::logic_error("stretchRing: push produced an invalid strip");
  if (current)
    materialize();
  else
    r.points.clear();  // collapsed before this strip was measured
  r.sleeve.portals = p;
  return r;
}

}  // namespace ropecage::rings
