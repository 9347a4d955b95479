#include "ropecage/core/shapes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include <Eigen/Geometry>

namespace ropecage::core::shapes {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::uint64_t edgeKey(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

void requireSegments(int segments, const char* what) {
  if (segments < 3)
    throw std::invalid_argument(std::string(what) + ": segments must be >= 3 (got " + std::to_string(segments) + ")");
}

}  // namespace

TriangleSoup translate(TriangleSoup soup, const Vec3& offset) {
  for (Vec3& p : soup.points) p += offset;
  return soup;
}

TriangleSoup subdivideMidpoint(const TriangleSoup& soup) {
  TriangleSoup out;
  out.points = soup.points;
  out.points.reserve(soup.points.size() + soup.triangles.size() * 3 / 2 + 1);
  out.triangles.reserve(soup.triangles.size() * 4);
  std::unordered_map<std::uint64_t, int> mid;
  mid.reserve(soup.triangles.size() * 2);
  auto midpoint = [&](int a, int b) {
    const auto [it, inserted] = mid.emplace(edgeKey(a, b), static_cast<int>(out.points.size()));
    if (inserted) out.points.push_back(0.5 * (soup.points[a] + soup.points[b]));
    return it->second;
  };
  for (const Tri& t : soup.triangles) {
    const int ab = midpoint(t[0], t[1]);
    const int bc = midpoint(t[1], t[2]);
    const int ca = midpoint(t[2], t[0]);
    out.triangles.push_back({t[0], ab, ca});
    out.triangles.push_back({ab, t[1], bc});
    out.triangles.push_back({ca, bc, t[2]});
    out.triangles.push_back({ab, bc, ca});
  }
  return out;
}

TriangleSoup icosphere(double radius, int subdivisions, const Vec3& centre) {
  if (!(radius > 0)) throw std::invalid_argument("icosphere: radius must be > 0");
  if (subdivisions < 0) throw std::invalid_argument("icosphere: subdivisions must be >= 0");
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
  TriangleSoup s;
  s.points = {{-1, phi, 0}, {1, phi, 0}, {-1, -phi, 0}, {1, -phi, 0}, {0, -1, phi}, {0, 1, phi},
              {0, -1, -phi}, {0, 1, -phi}, {phi, 0, -1}, {phi, 0, 1}, {-phi, 0, -1}, {-phi, 0, 1}};
  s.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                 {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  // Make every face point outward (the icosahedron is convex around 0).
  for (Tri& t : s.triangles) {
    const Vec3& a = s.points[t[0]];
    const Vec3 n = (s.points[t[1]] - a).cross(s.points[t[2]] - a);
    if (n.dot(a + s.points[t[1]] + s.points[t[2]]) < 0) std::swap(t[1], t[2]);
  }
  for (Vec3& p : s.points) p.normalize();
  for (int i = 0; i < subdivisions; ++i) {
    s = subdivideMidpoint(s);
    for (Vec3& p : s.points) p.normalize();
  }
  for (Vec3& p : s.points) p = centre + radius * p;
  return s;
}

TriangleSoup revolveProfile(const std::vector<std::pair<double, double>>& profile, double z_bottom, double z_top,
                            int segments) {
  requireSegments(segments, "revolveProfile");
  if (profile.empty()) throw std::invalid_argument("revolveProfile: empty profile");
  for (std::size_t i = 0; i < profile.size(); ++i) {
    const double r = profile[i].first;
    if (!(r > 0) || !std::isfinite(r) || !std::isfinite(profile[i].second))
      throw std::invalid_argument("revolveProfile: ring " + std::to_string(i) + " has radius " + std::to_string(r) +
                                  " (must be finite and > 0)");
  }
  const int n = static_cast<int>(profile.size());
  TriangleSoup s;
  s.points.reserve(static_cast<std::size_t>(n) * segments + 2);
  s.triangles.reserve(static_cast<std::size_t>(2) * n * segments);
  std::vector<double> c(segments), sn(segments);
  for (int j = 0; j < segments; ++j) {
    const double a = 2.0 * kPi * j / segments;
    c[j] = std::cos(a);
    sn[j] = std::sin(a);
  }
  for (const auto& [r, z] : profile)
    for (int j = 0; j < segments; ++j) s.points.emplace_back(r * c[j], r * sn[j], z);
  const int bottom = static_cast<int>(s.points.size());
  s.points.emplace_back(0, 0, z_bottom);
  const int top = bottom + 1;
  s.points.emplace_back(0, 0, z_top);
  auto v = [segments](int ring, int j) { return ring * segments + (j % segments); };
  for (int j = 0; j < segments; ++j) s.triangles.push_back({bottom, v(0, j + 1), v(0, j)});
  for (int i = 0; i + 1 < n; ++i) {
    for (int j = 0; j < segments; ++j) {
      const int a = v(i, j), b = v(i, j + 1), cc = v(i + 1, j + 1), d = v(i + 1, j);
      s.triangles.push_back({a, b, cc});
      s.triangles.push_back({a, cc, d});
    }
  }
  for (int j = 0; j < segments; ++j) s.triangles.push_back({top, v(n - 1, j), v(n - 1, j + 1)});
  return s;
}

TriangleSoup revolution(const std::function<double(double)>& radius, double z0, double z1, int rings, int segments) {
  requireSegments(segments, "revolution");
  if (rings < 1) throw std::invalid_argument("revolution: rings must be >= 1");
  if (!(z0 < z1)) throw std::invalid_argument("revolution: need z0 < z1");
  std::vector<std::pair<double, double>> profile;
  profile.reserve(rings);
  for (int i = 1; i <= rings; ++i) {
    const double z = z0 + (z1 - z0) * (static_cast<double>(i) / (rings + 1));
    const double r = radius(z);
    if (!(r > 0) || !std::isfinite(r))
      throw std::invalid_argument("revolution: radius(" + std::to_string(z) + ") = " + std::to_string(r) +
                                  " on an interior ring (must be finite and > 0)");
    profile.emplace_back(r, z);
  }
  return revolveProfile(profile, z0, z1, segments);
}

TriangleSoup spool(double flange_radius, double neck_radius, double height, int rings, int segments) {
  const double R = flange_radius, r = neck_radius, h = height;
  requireSegments(segments, "spool");
  if (!(r > 0) || !(R > r) || !std::isfinite(R)) throw std::invalid_argument("spool: need 0 < neck_radius < flange_radius");
  if (!(h > 0) || !std::isfinite(h)) throw std::invalid_argument("spool: height must be > 0");
  if (rings < 1) throw std::invalid_argument("spool: rings must be >= 1");
  const int m = std::max(1, rings / 2);
  const int nc = std::max(1, rings / 4);
  std::vector<std::pair<double, double>> profile;
  profile.reserve(2 * m + 1 + 2 * nc);
  for (int k = 1; k <= nc; ++k) profile.emplace_back(R * k / (nc + 1), 0.0);  // bottom cap, inward to rim
  for (int i = 0; i <= 2 * m; ++i) {
    double z, rad;
    if (i == 0) {
      z = 0.0, rad = R;
    } else if (i == m) {
      z = 0.5 * h, rad = r;
    } else if (i == 2 * m) {
      z = h, rad = R;
    } else {
      const double u = static_cast<double>(i) / (2 * m);
      z = h * u;
      rad = r + (R - r) * 0.5 * (1.0 + std::cos(2.0 * kPi * u));
    }
    profile.emplace_back(rad, z);
  }
  for (int k = nc; k >= 1; --k) profile.emplace_back(R * k / (nc + 1), h);  // top cap, rim to pole
  return revolveProfile(profile, 0.0, h, segments);
}

TriangleSoup dumbbell(double bulb_radius, double neck_radius, double gap, int rings, int segments) {
  const double Rb = bulb_radius, rn = neck_radius;
  requireSegments(segments, "dumbbell");
  if (!(rn > 0) || !(Rb > rn) || !std::isfinite(Rb))
    throw std::invalid_argument("dumbbell: need 0 < neck_radius < bulb_radius");
  if (!(gap > 0) || !std::isfinite(gap)) throw std::invalid_argument("dumbbell: gap must be > 0");
  if (rings < 3) throw std::invalid_argument("dumbbell: rings must be >= 3");
  const int n = rings % 2 == 1 ? rings : rings + 1;
  const double d = 2 * Rb + gap, c1 = Rb, c2 = Rb + d, zm = Rb + 0.5 * d, height = 2 * Rb + d;
  const double c = 4 * (Rb - rn) / (d * d);
  auto radius = [&](double z) {
    auto sphere = [&](double centre) { return std::sqrt(std::max(0.0, Rb * Rb - (z - centre) * (z - centre))); };
    double r = std::max(sphere(c1), sphere(c2));
    if (z > c1 && z < c2) r = std::max(r, rn + c * (z - zm) * (z - zm));
    return r;
  };
  std::vector<std::pair<double, double>> profile;
  profile.reserve(n);
  for (int i = 1; i <= n; ++i) {
    const double z = i == (n + 1) / 2 ? zm : height * i / (n + 1);
    profile.emplace_back(i == (n + 1) / 2 ? rn : radius(z), z);
  }
  return revolveProfile(profile, 0.0, height, segments);
}

TriangleSoup torus(double major_radius, double minor_radius, int major_segments, int minor_segments, const Vec3& axis) {
  const double R = major_radius, r = minor_radius;
  requireSegments(major_segments, "torus");
  requireSegments(minor_segments, "torus");
  if (!(r > 0) || !(R > r) || !std::isfinite(R)) throw std::invalid_argument("torus: need 0 < minor < major radius");
  const double len = axis.norm();
  if (!(len > 0) || !std::isfinite(len)) throw std::invalid_argument("torus: axis must be a non-zero vector");
  const Vec3 a = axis / len;
  // e1: "down" (-z) off the axis, or +x when the axis is vertical.
  Vec3 e1 = -Vec3::UnitZ() + a.z() * a;  // -z minus its component along a
  if (e1.norm() < 1e-9) e1 = Vec3::UnitX() - a.x() * a;
  if (e1.norm() < 1e-9) e1 = Vec3::UnitY() - a.y() * a;
  e1.normalize();
  // Exact axis-aligned frames stay exact (no 1e-17 noise in the lowest point).
  for (int k = 0; k < 3; ++k)
    if (std::abs(e1[k]) < 1e-15) e1[k] = 0;
  const Vec3 e2 = a.cross(e1);
  const int nu = major_segments, nv = minor_segments;
  TriangleSoup s;
  s.points.reserve(static_cast<std::size_t>(nu) * nv);
  for (int i = 0; i < nu; ++i) {
    const double u = 2.0 * kPi * i / nu;
    const Vec3 radial = std::cos(u) * e1 + std::sin(u) * e2;
    for (int j = 0; j < nv; ++j) {
      const double w = 2.0 * kPi * j / nv;
      s.points.push_back((R + r * std::cos(w)) * radial + r * std::sin(w) * a);
    }
  }
  auto v = [nu, nv](int i, int j) { return (i % nu) * nv + (j % nv); };
  s.triangles.reserve(static_cast<std::size_t>(2) * nu * nv);
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      const int p = v(i, j), q = v(i + 1, j), t = v(i + 1, j + 1), d = v(i, j + 1);
      // d/du x d/dv is the outward normal.
      s.triangles.push_back({p, q, t});
      s.triangles.push_back({p, t, d});
    }
  }
  return s;
}

TriangleSoup implicitSurface(const std::function<double(const Vec3&)>& f, const Vec3& lo, const Vec3& hi, int cells) {
  if (cells < 1) throw std::invalid_argument("implicitSurface: cells must be >= 1");
  if (!((hi - lo).minCoeff() > 0)) throw std::invalid_argument("implicitSurface: need lo < hi on every axis");
  const int n = cells + 1;  // nodes per axis
  const Vec3 step = (hi - lo) / cells;
  auto nodeIndex = [n](int i, int j, int k) {
    return static_cast<std::int64_t>(i) + static_cast<std::int64_t>(n) * (j + static_cast<std::int64_t>(n) * k);
  };
  auto nodePos = [&](int i, int j, int k) {
    return Vec3(i == cells ? hi.x() : lo.x() + step.x() * i, j == cells ? hi.y() : lo.y() + step.y() * j,
                k == cells ? hi.z() : lo.z() + step.z() * k);
  };
  // Grid values; 0 and NaN count as outside, boundary nodes are forced outside.
  std::vector<double> val(static_cast<std::size_t>(n) * n * n);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        double x = f(nodePos(i, j, k));
        if (std::isnan(x)) x = 0;
        const bool boundary = i == 0 || j == 0 || k == 0 || i == cells || j == cells || k == cells;
        if (boundary && x < 0) x = 0;
        val[nodeIndex(i, j, k)] = x;
      }

  TriangleSoup s;
  std::unordered_map<std::int64_t, int> edgeVertex;
  // Crossing vertex on the grid edge from node (i,j,k) to (i,j,k)+d, d in {0,1}^3.
  auto crossing = [&](const std::array<int, 3>& p, const std::array<int, 3>& q) {
    const int code = (q[0] - p[0]) | ((q[1] - p[1]) << 1) | ((q[2] - p[2]) << 2);
    const std::int64_t np = nodeIndex(p[0], p[1], p[2]);
    const std::int64_t key = np * 8 + code;
    const auto [it, inserted] = edgeVertex.emplace(key, static_cast<int>(s.points.size()));
    if (inserted) {
      const double fp = val[np], fq = val[nodeIndex(q[0], q[1], q[2])];
      double t = fp / (fp - fq);
      if (!std::isfinite(t)) t = 0.5;
      t = std::clamp(t, 1e-3, 1.0 - 1e-3);
      const Vec3 a = nodePos(p[0], p[1], p[2]), b = nodePos(q[0], q[1], q[2]);
      s.points.push_back(a + t * (b - a));
    }
    return it->second;
  };
  // Add triangle (a, b, c), oriented so its normal points away from grid
  // node `ref` (an inside node), or toward it when `away` is false (an
  // outside node). The sign test is robust: ref, a, b, c span a tetrahedron
  // of volume >= ~1e-9 of the grid tetrahedron (t is clamped off the nodes).
  auto emit = [&](int a, int b, int c, const Vec3& ref, bool away = true) {
    const Vec3& pa = s.points[a];
    const Vec3 nrm = (s.points[b] - pa).cross(s.points[c] - pa);
    if ((nrm.dot(ref - pa) > 0) == away)
      s.triangles.push_back({a, c, b});
    else
      s.triangles.push_back({a, b, c});
  };

  static const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int k = 0; k < cells; ++k)
    for (int j = 0; j < cells; ++j)
      for (int i = 0; i < cells; ++i) {
        // Quick reject: all 8 corners on one side.
        int nin = 0;
        for (int c = 0; c < 8; ++c) nin += val[nodeIndex(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1))] < 0;
        if (nin == 0 || nin == 8) continue;
        for (const auto& perm : perms) {
          std::array<std::array<int, 3>, 4> tv;
          tv[0] = {i, j, k};
          for (int m = 0; m < 3; ++m) {
            tv[m + 1] = tv[m];
            ++tv[m + 1][perm[m]];
          }
          // Tet edge (vi, vj), i < j, always goes "up" the grid: key by its lower node.
          auto cross = [&](int x, int y) { return x < y ? crossing(tv[x], tv[y]) : crossing(tv[y], tv[x]); };
          std::array<bool, 4> in;
          int cnt = 0;
          for (int m = 0; m < 4; ++m) {
            in[m] = val[nodeIndex(tv[m][0], tv[m][1], tv[m][2])] < 0;
            cnt += in[m];
          }
          if (cnt == 0 || cnt == 4) continue;
          auto pos = [&](int m) { return nodePos(tv[m][0], tv[m][1], tv[m][2]); };
          if (cnt == 1 || cnt == 3) {
            const bool lone_in = cnt == 1;
            int L = 0;
            while (in[L] != lone_in) ++L;
            int o[3], q = 0;
            for (int m = 0; m < 4; ++m)
              if (m != L) o[q++] = m;
            const int a = cross(L, o[0]), b = cross(L, o[1]), c = cross(L, o[2]);
            emit(a, b, c, pos(L), lone_in);
          } else {
            int A = -1, B = -1, C = -1, D = -1;
            for (int m = 0; m < 4; ++m) {
              if (in[m])
                (A < 0 ? A : B) = m;
              else
                (C < 0 ? C : D) = m;
            }
            const int ac = cross(A, C), ad = cross(A, D), bd = cross(B, D), bc = cross(B, C);
            // Quad ac-ad-bd-bc; split along the shorter diagonal.
            const double d1 = (s.points[ac] - s.points[bd]).squaredNorm();
            const double d2 = (s.points[ad] - s.points[bc]).squaredNorm();
            if (d1 <= d2) {
              emit(ac, ad, bd, pos(A));
              emit(ac, bd, bc, pos(B));
            } else {
              emit(ac, ad, bc, pos(A));
              emit(ad, bd, bc, pos(B));
            }
          }
        }
      }
  return s;
}

TriangleSoup pretzel(int holes, int cells) {
  if (holes < 1) throw std::invalid_argument("pretzel: holes must be >= 1");
  if (cells < 8) throw std::invalid_argument("pretzel: cells must be >= 8");
  const double R = 0.4, r = 0.2, k = 0.05;
  const double half = 0.4 * (holes - 1);
  auto torusSdf = [R, r](const Vec3& p, double cx) {
    const double q = std::hypot(p.x() - cx, p.y()) - R;
    return std::hypot(q, p.z()) - r;
  };
  auto f = [&](const Vec3& p) {
    double d = torusSdf(p, -half);
    for (int i = 1; i < holes; ++i) {
      const double b = torusSdf(p, -half + 0.8 * i);
      const double hh = std::max(k - std::abs(d - b), 0.0) / k;
      d = std::min(d, b) - hh * hh * k * 0.25;
    }
    return d;
  };
  return implicitSurface(f, Vec3(-half - 0.85, -0.75, -0.35), Vec3(half + 0.85, 0.75, 0.35), cells);
}

TriangleSoup plateWithHole(double a, double t, double r, int segments, int rings, int layers) {
  if (!(r > 0) || !(a > r) || !(t > 0) || !std::isfinite(a) || !std::isfinite(t))
    throw std::invalid_argument("plateWithHole: need 0 < r < a and t > 0");
  if (segments < 8 || segments % 4 != 0)
    throw std::invalid_argument("plateWithHole: segments must be a multiple of 4, >= 8");
  if (rings < 1 || layers < 1) throw std::invalid_argument("plateWithHole: rings and layers must be >= 1");
  const int n = segments, m = rings + 1;  // radial index 0 (hole) .. m (square)
  TriangleSoup s;
  // Top (z = t) and bottom (z = 0) annular grids: vertex (i, j), i around, j radial.
  auto planar = [&](int i, int j) {
    const double th = 2 * kPi * i / n;
    const double c = std::cos(th), sn = std::sin(th);
    const double sq = a / std::max(std::abs(c), std::abs(sn));
    const double u = static_cast<double>(j) / m;
    const double rad = (1 - u) * r + u * sq;
    double x = rad * c, y = rad * sn;
    if (j == m) {  // exactly on the square (corners exact)
      if (std::abs(c) >= std::abs(sn)) x = c > 0 ? a : -a;
      else y = sn > 0 ? a : -a;
    }
    return std::pair<double, double>(x, y);
  };
  std::vector<int> top((m + 1) * n), bottom((m + 1) * n);
  for (int j = 0; j <= m; ++j)
    for (int i = 0; i < n; ++i) {
      const auto [x, y] = planar(i, j);
      top[j * n + i] = static_cast<int>(s.points.size());
      s.points.emplace_back(x, y, t);
      bottom[j * n + i] = static_cast<int>(s.points.size());
      s.points.emplace_back(x, y, 0.0);
    }
  // Wall vertices between bottom and top (interior layers only).
  auto wall = [&](int j) {
    std::vector<int> w((layers + 1) * n);
    for (int i = 0; i < n; ++i) {
      w[i] = bottom[j * n + i];
      w[layers * n + i] = top[j * n + i];
    }
    for (int k = 1; k < layers; ++k)
      for (int i = 0; i < n; ++i) {
        const auto [x, y] = planar(i, j);
        w[k * n + i] = static_cast<int>(s.points.size());
        s.points.emplace_back(x, y, t * k / layers);
      }
    return w;
  };
  const std::vector<int> inner = wall(0), outer = wall(m);
  auto quad = [&](int p, int q, int u, int v) {  // p q u v counter-clockwise seen from outside
    s.triangles.push_back({p, q, u});
    s.triangles.push_back({p, u, v});
  };
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) {
      const int i1 = (i + 1) % n;
      // Top, seen from +z: (j,i) → (j+1,i) → (j+1,i1) → (j,i1) is counter-clockwise.
      quad(top[j * n + i], top[(j + 1) * n + i], top[(j + 1) * n + i1], top[j * n + i1]);
      quad(bottom[j * n + i], bottom[j * n + i1], bottom[(j + 1) * n + i1], bottom[(j + 1) * n + i]);
    }
  for (int k = 0; k < layers; ++k)
    for (int i = 0; i < n; ++i) {
      const int i1 = (i + 1) % n;
      // Outer wall, normal away from the axis.
      quad(outer[k * n + i], outer[k * n + i1], outer[(k + 1) * n + i1], outer[(k + 1) * n + i]);
      // Hole wall, normal toward the axis.
      quad(inner[k * n + i], inner[(k + 1) * n + i], inner[(k + 1) * n + i1], inner[k * n + i1]);
    }
  return s;
}

TriangleSoup vase(int rings, int segments) {
  if (rings < 8) throw std::invalid_argument("vase: rings must be >= 8");
  requireSegments(segments, "vase");
  const double h = 1.125;
  auto radius = [](double z) { return 0.3 - 0.12 * std::cos(4 * kPi * z) - 0.05 * z; };
  std::vector<std::pair<double, double>> profile;
  const int nc = std::max(1, rings / 8);
  for (int k = 1; k <= nc; ++k) profile.emplace_back(radius(0) * k / (nc + 1), 0.0);  // bottom cap, pole to rim
  for (int i = 0; i < rings; ++i) {
    const double z = h * i / (rings - 1);
    profile.emplace_back(radius(z), z);
  }
  for (int k = nc; k >= 1; --k) profile.emplace_back(radius(h) * k / (nc + 1), h);  // top cap, rim to pole
  return revolveProfile(profile, 0.0, h, segments);
}

TriangleSoup genus2(int cells) {
  const double R = 0.4, r = 0.2, k = 0.05;
  auto torusSdf = [R, r](const Vec3& p, double cx) {
    const double q = std::hypot(p.x() - cx, p.y()) - R;
    return std::hypot(q, p.z()) - r;
  };
  auto f = [&](const Vec3& p) {
    const double a = torusSdf(p, -R), b = torusSdf(p, R);
    const double hh = std::max(k - std::abs(a - b), 0.0) / k;
    return std::min(a, b) - hh * hh * k * 0.25;
  };
  return implicitSurface(f, Vec3(-1.25, -0.75, -0.35), Vec3(1.25, 0.75, 0.35), cells);
}

TriangleSoup concatenate(const std::vector<TriangleSoup>& parts) {
  TriangleSoup out;
  for (const auto& part : parts) {
    const int base = static_cast<int>(out.points.size());
    out.points.insert(out.points.end(), part.points.begin(), part.points.end());
    for (const auto& t : part.triangles) out.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  }
  return out;
}

namespace {

/// Smooth minimum (polynomial, k = blend radius).
double smoothMin(double a, double b, double k) {
  const double h = std::clamp(0.5 + 0.5 * (b - a) / k, 0.0, 1.0);
  return b + (a - b) * h - k * h * (1.0 - h);
}

/// Bounding-box centre onto the z axis, lowest point onto z = 0.
TriangleSoup standOnTable(TriangleSoup soup) {
  const BoundingBox b = boundingBox(soup.points);
  return translate(std::move(soup), Vec3(-(b.min.x() + b.max.x()) / 2, -(b.min.y() + b.max.y()) / 2, -b.min.z()));
}

}  // namespace

std::vector<std::string> testObjectNames() { return {"bottle", "genus2", "mug", "sphere", "spool"}; }

TriangleSoup testObject(const std::string& name) {
  if (name == "sphere") return standOnTable(icosphere(0.05, 4));
  if (name == "bottle") {
    const std::vector<std::pair<double, double>> profile{
        {0.031, 0.0},   {0.035, 0.004}, {0.035, 0.04},  {0.035, 0.08},  {0.035, 0.12},  {0.033, 0.132},
        {0.028, 0.145}, {0.021, 0.156}, {0.015, 0.165}, {0.013, 0.172}, {0.013, 0.195}, {0.012, 0.2}};
    return standOnTable(revolveProfile(profile, 0.0, 0.2, 96));
  }
  if (name == "spool") return standOnTable(spool(0.04, 0.02, 0.10, 48, 64));
  if (name == "mug") {
    const double R = 0.04, H = 0.1, round = 0.004;
    auto f = [=](const Vec3& p) {
      // Rounded solid cylinder standing on z = 0.
      const double dr = std::hypot(p.x(), p.y()) - (R - round);
      const double dz = std::abs(p.z() - H / 2) - (H / 2 - round);
      const double body = std::min(std::max(dr, dz), 0.0) + std::hypot(std::max(dr, 0.0), std::max(dz, 0.0)) - round;
      // Handle: torus around the y axis through (0.055, 0, 0.05).
      const double qx = std::hypot(p.x() - 0.055, p.z() - 0.05) - 0.03;
      const double handle = std::hypot(qx, p.y()) - 0.008;
      return smoothMin(body, handle, 0.004);
    };
    // Kept where marching tetrahedra put it (the body's axis is the z axis),
    // only lifted onto the table.
    TriangleSoup soup = implicitSurface(f, Vec3(-0.05, -0.05, -0.01), Vec3(0.1, 0.05, 0.11), 48);
    const double lowest = boundingBox(soup.points).min.z();
    return translate(std::move(soup), Vec3(0, 0, -lowest));
  }
  if (name == "genus2") {
    TriangleSoup soup = genus2(48);
    for (auto& p : soup.points) p *= 0.1;
    return standOnTable(std::move(soup));
  }
  std::string known;
  for (const auto& n : testObjectNames()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown test object '" + name + "' (known: " + known + ")");
}

}  // namespace ropecage::core::shapes
