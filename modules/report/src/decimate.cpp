// Vertex clustering (Rossignac & Borrel 1993); see decimate.hpp.
#include "ropecage/report/decimate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <tuple>

namespace ropecage::report {

using core::InputError;
using core::Tri;
using core::TriangleSoup;
using core::Vec3;

namespace {

void validate(const TriangleSoup& soup, const ClusterOptions& o) {
  if (o.max_triangles < 1 || o.max_triangles > 50'000'000)
    throw InputError("clusterVertices: max_triangles must be in [1, 50000000] (got " + std::to_string(o.max_triangles) +
                     ")");
  if (!(o.growth > 1.0 && o.growth <= 4.0))
    throw InputError("clusterVertices: growth must be in (1, 4] (got " + std::to_string(o.growth) + ")");
  if (o.max_passes < 1 || o.max_passes > 100)
    throw InputError("clusterVertices: max_passes must be in [1, 100] (got " + std::to_string(o.max_passes) + ")");
  for (size_t i = 0; i < soup.points.size(); ++i)
    if (!soup.points[i].allFinite())
      throw InputError("clusterVertices: vertex " + std::to_string(i) + " has a non-finite coordinate");
  const long n = static_cast<long>(soup.points.size());
  for (size_t f = 0; f < soup.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k)
      if (soup.triangles[f][k] < 0 || soup.triangles[f][k] >= n)
        throw InputError("clusterVertices: triangle " + std::to_string(f) + " has vertex index " +
                         std::to_string(soup.triangles[f][k]) + " out of range (" + std::to_string(n) + " vertices)");
}

double area(const TriangleSoup& s) {
  double a = 0;
  for (const auto& t : s.triangles) a += 0.5 * (s.points[t[1]] - s.points[t[0]]).cross(s.points[t[2]] - s.points[t[0]]).norm();
  return a;
}

// One pass with cube side h: every vertex to its cube, cubes to mean
// vertices, triangles over three distinct cubes (first of each cube triple).
TriangleSoup clusterOnce(const TriangleSoup& in, const Vec3& lo, double h) {
  const size_t n = in.points.size();
  std::vector<std::pair<std::uint64_t, int>> keyed(n);
  for (size_t i = 0; i < n; ++i) {
    const Vec3 c = ((in.points[i] - lo) / h).array().floor();
    keyed[i] = {(static_cast<std::uint64_t>(c.x()) << 42) | (static_cast<std::uint64_t>(c.y()) << 21) |
                    static_cast<std::uint64_t>(c.z()),
                static_cast<int>(i)};
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<int> cluster(n);
  std::vector<Vec3> sum;
  std::vector<int> count;
  for (size_t i = 0; i < n; ++i) {
    if (i == 0 || keyed[i].first != keyed[i - 1].first) {
      sum.push_back(Vec3::Zero());
      count.push_back(0);
    }
    cluster[keyed[i].second] = static_cast<int>(sum.size()) - 1;
    sum.back() += in.points[keyed[i].second];
    ++count.back();
  }
  // Surviving triangles, one per unordered cube triple (the first in input order).
  std::vector<std::tuple<int, int, int, int>> tris;  // sorted cube triple, triangle index
  tris.reserve(in.triangles.size());
  for (size_t f = 0; f < in.triangles.size(); ++f) {
    int a = cluster[in.triangles[f][0]], b = cluster[in.triangles[f][1]], c = cluster[in.triangles[f][2]];
    if (a == b || b == c || a == c) continue;
    if (a > b) std::swap(a, b);
    if (b > c) std::swap(b, c);
    if (a > b) std::swap(a, b);
    tris.emplace_back(a, b, c, static_cast<int>(f));
  }
  std::sort(tris.begin(), tris.end());
  std::vector<int> kept;
  for (size_t i = 0; i < tris.size(); ++i)
    if (i == 0 || std::get<0>(tris[i]) != std::get<0>(tris[i - 1]) || std::get<1>(tris[i]) != std::get<1>(tris[i - 1]) ||
        std::get<2>(tris[i]) != std::get<2>(tris[i - 1]))
      kept.push_back(std::get<3>(tris[i]));
  std::sort(kept.begin(), kept.end());
  // Output: only the cubes some kept triangle uses, numbered in first use.
  TriangleSoup out;
  std::vector<int> index(sum.size(), -1);
  out.triangles.reserve(kept.size());
  for (int f : kept) {
    Tri t;
    for (int k = 0; k < 3; ++k) {
      const int c = cluster[in.triangles[f][k]];
      if (index[c] < 0) {
        index[c] = static_cast<int>(out.points.size());
        out.points.push_back(sum[c] / count[c]);
      }
      t[k] = index[c];
    }
    out.triangles.push_back(t);
  }
  return out;
}

}  // namespace

ClusterResult clusterVertices(const TriangleSoup& soup, const ClusterOptions& options) {
  validate(soup, options);
  ClusterResult r;
  if (soup.triangles.size() <= static_cast<size_t>(options.max_triangles)) {
    r.mesh = soup;
    return r;
  }
  const auto box = core::boundingBox(soup.points);
  const double extent = (box.max - box.min).maxCoeff();
  // Cube indices must fit 21 bits per axis.
  const double finest = extent / double((1 << 20) - 1);
  double h = std::max(std::sqrt(2.0 * area(soup) / options.max_triangles), finest);
  if (!(h > 0)) h = std::max(extent, 1e-300);
  r.decimated = true;
  for (r.passes = 1;; ++r.passes) {
    r.mesh = clusterOnce(soup, box.min, h);
    r.cell = h;
    if (r.mesh.triangles.size() <= static_cast<size_t>(options.max_triangles) || r.passes >= options.max_passes) break;
    h *= options.growth;
  }
  return r;
}

}  // namespace ropecage::report
