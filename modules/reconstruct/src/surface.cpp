// ropecage/reconstruct/surface.cpp — trimming, cutting, sampling and
// distances on triangle soups (plain C++; the cap triangulation is in
// cgal_ops.cpp).
#include "ropecage/reconstruct/surface.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <unordered_map>

#include "backends.hpp"

namespace ropecage::reconstruct {

using core::InputError;

namespace {

std::uint64_t edgeKey(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

/// Drops unreferenced vertices, renumbering the faces.
void compact(TriangleSoup& s) {
  std::vector<int> map(s.points.size(), -1);
  std::vector<Vec3> pts;
  for (auto& t : s.triangles)
    for (int& v : t) {
      if (map[v] < 0) {
        map[v] = static_cast<int>(pts.size());
        pts.push_back(s.points[v]);
      }
      v = map[v];
    }
  s.points = std::move(pts);
}

/// Closest point on triangle abc to p (C. Ericson, Real-Time Collision Detection, 5.1.5).
Vec3 closestOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  return a + ab * v + ac * w;
}

}  // namespace

int trimByDensity(TriangleSoup& soup, const std::vector<double>& densities, double quantile, int* faces_removed) {
  if (faces_removed) *faces_removed = 0;
  if (quantile <= 0 || densities.empty()) return 0;
  if (densities.size() != soup.points.size())
    throw InputError("trim: " + std::to_string(densities.size()) + " densities for " +
                     std::to_string(soup.points.size()) + " vertices");
  std::vector<double> sorted = densities;
  const std::size_t k = std::min(sorted.size() - 1, static_cast<std::size_t>(quantile * sorted.size()));
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(k), sorted.end());
  const double threshold = sorted[k];
  int removed = 0;
  std::vector<char> drop(soup.points.size(), 0);
  for (std::size_t v = 0; v < densities.size(); ++v)
    if (densities[v] < threshold) {
      drop[v] = 1;
      ++removed;
    }
  if (removed == 0) return 0;
  std::vector<core::Tri> kept;
  for (const auto& t : soup.triangles)
    if (!drop[t[0]] && !drop[t[1]] && !drop[t[2]]) kept.push_back(t);
  if (faces_removed) *faces_removed = static_cast<int>(soup.triangles.size() - kept.size());
  soup.triangles = std::move(kept);
  compact(soup);
  return removed;
}

CutResult cutBelowPlane(const TriangleSoup& soup, const Vec3& up_in, double height) {
  const Vec3 up = up_in.normalized();
  CutResult r;
  // Vertices this close to the plane are moved onto it, so no clipped face is a sliver.
  const double eps = 1e-6 * std::max(1e-9, core::boundingBox(soup.points).diagonal());
  TriangleSoup& out = r.mesh;
  out.points = soup.points;
  std::vector<double> s(soup.points.size());
  std::vector<int> cls(soup.points.size());
  std::vector<char> on_plane(soup.points.size(), 0);
  for (std::size_t i = 0; i < soup.points.size(); ++i) {
    s[i] = up.dot(soup.points[i]) - height;
    cls[i] = s[i] > eps ? 1 : (s[i] < -eps ? -1 : 0);
    if (cls[i] == 0) {
      out.points[i] -= s[i] * up;  // exactly on the plane
      s[i] = 0;
      on_plane[i] = 1;
    }
  }
  bool any_below = false;
  for (const auto& t : soup.triangles)
    for (int v : t) any_below = any_below || cls[v] < 0;
  if (!any_below) {
    r.mesh = soup;
    return r;
  }
  std::unordered_map<std::uint64_t, int> cut_vertex;
  auto crossing = [&](int a, int b) {
    const auto key = edgeKey(a, b);
    auto it = cut_vertex.find(key);
    if (it != cut_vertex.end()) return it->second;
    const int lo = std::min(a, b), hi = std::max(a, b);  // same result from both faces
    const double t = s[lo] / (s[lo] - s[hi]);
    Vec3 p = soup.points[lo] + t * (soup.points[hi] - soup.points[lo]);
    p -= (up.dot(p) - height) * up;
    const int id = static_cast<int>(out.points.size());
    out.points.push_back(p);
    on_plane.push_back(1);
    cut_vertex.emplace(key, id);
    return id;
  };
  for (const auto& t : soup.triangles) {
    const int c0 = cls[t[0]], c1 = cls[t[1]], c2 = cls[t[2]];
    if (c0 >= 0 && c1 >= 0 && c2 >= 0 && (c0 + c1 + c2) > 0) {
      out.triangles.push_back(t);
      continue;
    }
    if (c0 <= 0 && c1 <= 0 && c2 <= 0) {
      ++r.faces_removed;
      continue;
    }
    ++r.faces_split;
    std::vector<int> poly;
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (cls[a] >= 0) poly.push_back(a);
      if (cls[a] * cls[b] < 0) poly.push_back(crossing(a, b));
    }
    for (std::size_t k = 2; k < poly.size(); ++k) out.triangles.push_back({poly[0], poly[k - 1], poly[k]});
  }
  if (out.triangles.empty()) throw InputError("cut: nothing of the surface is above the cut plane");

  // Border halfedges lying on the plane: the cut loops.
  std::unordered_map<std::uint64_t, int> edge_uses;
  for (const auto& t : out.triangles)
    for (int k = 0; k < 3; ++k) ++edge_uses[edgeKey(t[k], t[(k + 1) % 3])];
  std::vector<std::pair<int, int>> cut_edges;  // (a, b) as the mesh runs them
  for (const auto& t : out.triangles)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (on_plane[a] && on_plane[b] && edge_uses[edgeKey(a, b)] == 1) cut_edges.emplace_back(a, b);
    }
  if (!cut_edges.empty()) {
    std::map<int, int> local;  // mesh vertex -> cap point
    std::vector<int> global;
    auto id = [&](int v) {
      auto [it, fresh] = local.emplace(v, static_cast<int>(global.size()));
      if (fresh) global.push_back(v);
      return it->second;
    };
    std::vector<std::pair<int, int>> edges;
    for (const auto& [a, b] : cut_edges) edges.emplace_back(id(a), id(b));
    Vec3 e1 = up.unitOrthogonal();
    const Vec3 e2 = up.cross(e1);
    std::vector<Eigen::Vector2d> pts;
    for (int v : global) pts.emplace_back(e1.dot(out.points[v]), e2.dot(out.points[v]));
    std::vector<std::array<int, 3>> tris;
    try {
      tris = detail::triangulateRegion(pts, edges);
    } catch (const InputError& e) {
      throw InputError(std::string("cut: ") + e.what());
    }
    // Loops: connected components of the cut edges.
    {
      std::vector<int> parent(global.size());
      for (std::size_t i = 0; i < parent.size(); ++i) parent[i] = static_cast<int>(i);
      std::function<int(int)> find = [&](int x) { return parent[x] == x ? x : parent[x] = find(parent[x]); };
      for (const auto& [a, b] : edges) parent[find(a)] = find(b);
      for (std::size_t i = 0; i < parent.size(); ++i) r.loops += find(static_cast<int>(i)) == static_cast<int>(i);
    }
    // Counter-clockwise in (e1, e2) = normal +up: reversed to face down.
    for (const auto& t : tris) out.triangles.push_back({global[t[0]], global[t[2]], global[t[1]]});
    r.cap_faces = static_cast<int>(tris.size());
  }
  compact(out);
  return r;
}

std::vector<Vec3> sampleSurface(const TriangleSoup& soup, int n, std::uint64_t seed) {
  std::vector<double> cdf;
  double total = 0;
  for (const auto& t : soup.triangles) {
    total += 0.5 * (soup.points[t[1]] - soup.points[t[0]]).cross(soup.points[t[2]] - soup.points[t[0]]).norm();
    cdf.push_back(total);
  }
  std::vector<Vec3> out;
  if (cdf.empty() || !(total > 0) || n <= 0) return out;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  out.reserve(n);
  for (int i = 0; i < n; ++i) {
    const double x = u01(rng) * total;
    const std::size_t f = std::min(cdf.size() - 1, static_cast<std::size_t>(std::upper_bound(cdf.begin(), cdf.end(), x) - cdf.begin()));
    const auto& t = soup.triangles[f];
    const double r1 = std::sqrt(u01(rng)), r2 = u01(rng);
    out.push_back((1 - r1) * soup.points[t[0]] + r1 * (1 - r2) * soup.points[t[1]] + r1 * r2 * soup.points[t[2]]);
  }
  return out;
}

std::vector<double> distancesToSurface(const std::vector<Vec3>& points, const TriangleSoup& soup) {
  std::vector<double> d(points.size(), std::numeric_limits<double>::infinity());
  if (soup.triangles.empty() || points.empty()) return d;
  // Uniform grid over the soup's bounding box, each triangle in every cell its box overlaps.
  const core::BoundingBox box = core::boundingBox(soup.points);
  const Vec3 ext = (box.max - box.min).cwiseMax(Vec3::Constant(1e-9));
  double mean_edge = 0;
  for (const auto& t : soup.triangles) mean_edge += (soup.points[t[1]] - soup.points[t[0]]).norm();
  mean_edge /= static_cast<double>(soup.triangles.size());
  const double cell = std::max({2.0 * mean_edge, ext.maxCoeff() / 128.0, 1e-12});
  const Eigen::Vector3i dims = ((ext / cell).array().floor().cast<int>() + 1).matrix();
  auto cellOf = [&](const Vec3& p) {
    Eigen::Vector3i c = ((p - box.min) / cell).array().floor().cast<int>().matrix();
    return c.cwiseMax(Eigen::Vector3i::Zero()).cwiseMin(dims - Eigen::Vector3i::Ones()).eval();
  };
  auto flat = [&](const Eigen::Vector3i& c) {
    return static_cast<std::size_t>(c.x()) + static_cast<std::size_t>(dims.x()) * (c.y() + static_cast<std::size_t>(dims.y()) * c.z());
  };
  const std::size_t ncells = static_cast<std::size_t>(dims.x()) * dims.y() * dims.z();
  std::vector<int> start(ncells + 1, 0);
  auto forCells = [&](const core::Tri& t, auto&& fn) {
    const Vec3 lo = soup.points[t[0]].cwiseMin(soup.points[t[1]]).cwiseMin(soup.points[t[2]]);
    const Vec3 hi = soup.points[t[0]].cwiseMax(soup.points[t[1]]).cwiseMax(soup.points[t[2]]);
    const Eigen::Vector3i a = cellOf(lo), b = cellOf(hi);
    for (int z = a.z(); z <= b.z(); ++z)
      for (int y = a.y(); y <= b.y(); ++y)
        for (int x = a.x(); x <= b.x(); ++x) fn(flat(Eigen::Vector3i(x, y, z)));
  };
  for (const auto& t : soup.triangles) forCells(t, [&](std::size_t c) { ++start[c + 1]; });
  for (std::size_t c = 0; c < ncells; ++c) start[c + 1] += start[c];
  std::vector<int> items(start.back());
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (std::size_t f = 0; f < soup.triangles.size(); ++f)
      forCells(soup.triangles[f], [&](std::size_t c) { items[fill[c]++] = static_cast<int>(f); });
  }
  std::vector<int> stamp(soup.triangles.size(), -1);
  const int maxr = dims.maxCoeff();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3& p = points[i];
    const Eigen::Vector3i c = cellOf(p);
    // Distance from p to the box of its (clamped) cell; rings beyond r are at least r·cell + that away.
    double best2 = std::numeric_limits<double>::infinity();
    for (int r = 0; r <= maxr; ++r) {
      for (int z = c.z() - r; z <= c.z() + r; ++z)
        for (int y = c.y() - r; y <= c.y() + r; ++y)
          for (int x = c.x() - r; x <= c.x() + r; ++x) {
            if (std::max({std::abs(x - c.x()), std::abs(y - c.y()), std::abs(z - c.z())}) != r) continue;
            if (x < 0 || y < 0 || z < 0 || x >= dims.x() || y >= dims.y() || z >= dims.z()) continue;
            const std::size_t cc = flat(Eigen::Vector3i(x, y, z));
            for (int k = start[cc]; k < start[cc + 1]; ++k) {
              const int f = items[k];
              if (stamp[f] == static_cast<int>(i)) continue;
              stamp[f] = static_cast<int>(i);
              const auto& t = soup.triangles[f];
              best2 = std::min(best2, (closestOnTriangle(p, soup.points[t[0]], soup.points[t[1]], soup.points[t[2]]) - p).squaredNorm());
            }
          }
      // Every triangle not yet seen lies in cells at ring ≥ r + 1, at least r·cell away.
      if (std::isfinite(best2) && std::sqrt(best2) <= r * cell) break;
    }
    d[i] = std::sqrt(best2);
  }
  return d;
}

double chamferDistance(const TriangleSoup& a, const TriangleSoup& b, int samples, std::uint64_t seed) {
  const auto sa = sampleSurface(a, samples, seed), sb = sampleSurface(b, samples, seed + 1);
  if (sa.empty() || sb.empty()) return std::numeric_limits<double>::infinity();
  const auto da = distancesToSurface(sa, b), db = distancesToSurface(sb, a);
  double ma = 0, mb = 0;
  for (double x : da) ma += x;
  for (double x : db) mb += x;
  return 0.5 * (ma / static_cast<double>(da.size()) + mb / static_cast<double>(db.size()));
}

}  // namespace ropecage::reconstruct
