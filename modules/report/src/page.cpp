// The result page (page.hpp): reads a result in rc-plan's format, checks
// every key it uses, reduces it to what the page draws, and fills the
// embedded template (assets/viewer.html, viewer.css, viewer.js) with three.js.
#include "ropecage/report/page.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>

#include "ropecage/report/decimate.hpp"

namespace ropecage::report {
namespace assets {
extern const char kViewerHtml[];
extern const char kViewerCss[];
extern const char kViewerJs[];
extern const char kThreeJs[];
extern const char kOrbitControlsJs[];
}  // namespace assets

using core::InputError;
using core::Vec3;
using nlohmann::json;

std::string base64(const void* data, size_t size) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* b = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < size; i += 3) {
    const unsigned v = (b[i] << 16) | (b[i + 1] << 8) | b[i + 2];
    out += k[v >> 18];
    out += k[(v >> 12) & 63];
    out += k[(v >> 6) & 63];
    out += k[v & 63];
  }
  if (i + 1 == size) {
    const unsigned v = b[i] << 16;
    out += k[v >> 18];
    out += k[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == size) {
    const unsigned v = (b[i] << 16) | (b[i + 1] << 8);
    out += k[v >> 18];
    out += k[(v >> 12) & 63];
    out += k[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

namespace {

// ---- reading the result, key by key --------------------------------------

[[noreturn]] void bad(const std::string& path, const std::string& what) {
  throw InputError("result: " + path + ": " + what);
}

const json& member(const json& j, const std::string& path, const char* key) {
  const auto it = j.find(key);
  if (it == j.end()) bad(path, std::string("missing key '") + key + "'");
  return *it;
}

double number(const json& j, const std::string& path) {
  if (!j.is_number()) bad(path, "expected a number, got " + std::string(j.type_name()));
  const double x = j.get<double>();
  if (!std::isfinite(x)) bad(path, "not a finite number");
  return x;
}

// A number, or NaN for null (the format's "infinite or undefined").
double numberOrNull(const json& j, const std::string& path) {
  return j.is_null() ? std::nan("") : number(j, path);
}

int integer(const json& j, const std::string& path) {
  if (!j.is_number_integer()) bad(path, "expected an integer, got " + std::string(j.type_name()));
  return j.get<int>();
}

bool boolean(const json& j, const std::string& path) {
  if (!j.is_boolean()) bad(path, "expected true or false, got " + std::string(j.type_name()));
  return j.get<bool>();
}

std::string text(const json& j, const std::string& path) {
  if (!j.is_string()) bad(path, "expected a string, got " + std::string(j.type_name()));
  return j.get<std::string>();
}

Vec3 vec3(const json& j, const std::string& path) {
  if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() || !j[2].is_number())
    bad(path, "expected [x, y, z] of finite numbers");
  const Vec3 v(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
  if (!v.allFinite()) bad(path, "expected [x, y, z] of finite numbers");
  return v;
}

std::vector<Vec3> vec3List(const json& j, const std::string& path) {
  if (!j.is_array()) bad(path, "expected an array of [x, y, z], got " + std::string(j.type_name()));
  std::vector<Vec3> v;
  v.reserve(j.size());
  for (size_t i = 0; i < j.size(); ++i) v.push_back(vec3(j[i], path + "[" + std::to_string(i) + "]"));
  return v;
}

std::string cageKind(const json& ring, const std::string& path) {
  const auto it = ring.find("cage");
  if (it != ring.end()) {
    const std::string c = text(*it, path + ".cage");
    if (c == "linked" || c == "topological") return "linked";
    if (c == "waist" || c == "length") return "waist";
    if (c == "none" || c == "unknown") return "none";
    bad(path + ".cage", "unknown cage kind '" + c +
                            "' (expected linked, waist or none, or the older topological, length, unknown)");
  }
  // Without `cage` (e.g. rings from a ring_set_t): from simple / separating.
  const auto s = ring.find("simple"), sep = ring.find("separating");
  if (s == ring.end() && sep == ring.end()) bad(path, "has neither 'cage' nor 'simple' / 'separating'");
  if (s != ring.end() && !boolean(*s, path + ".simple")) return "none";
  if (sep == ring.end() || sep->is_null()) return "none";
  return boolean(*sep, path + ".separating") ? "waist" : "linked";
}

// ---- the page's data ------------------------------------------------------

struct Quantum {
  double q = 1e-6;  // positions are rounded to this (a power of ten, ~1e-6 of the scene)
  double operator()(double x) const { return std::round(x / q) * q; }
  json vec(const Vec3& v) const { return json::array({(*this)(v.x()), (*this)(v.y()), (*this)(v.z())}); }
};

// To 1e-9; null when not finite.
json rounded(double x) { return std::isfinite(x) ? json(std::round(x * 1e9) / 1e9) : json(nullptr); }

std::string b64floats(const std::vector<Vec3>& v) {
  std::vector<float> f;
  f.reserve(3 * v.size());
  for (const auto& p : v)
    for (int k = 0; k < 3; ++k) f.push_back(static_cast<float>(p[k]));
  return base64(f.data(), f.size() * sizeof(float));
}

// Consecutive ring points closer than `eps` are drawn as one (vertex points
// come with edge points a hair away from them).
std::vector<Vec3> dedupe(const std::vector<Vec3>& pts, double eps) {
  std::vector<Vec3> out;
  for (const auto& p : pts)
    if (out.empty() || (p - out.back()).norm() > eps) out.push_back(p);
  while (out.size() > 2 && (out.back() - out.front()).norm() <= eps) out.pop_back();
  return out;
}

// Douglas–Peucker on a closed polyline: the fewest points (kept in order)
// such that every dropped point is within `tol` of the chord that replaces
// it. Anchored at point 0 and the point farthest from it.
std::vector<Vec3> simplifyClosed(const std::vector<Vec3>& p, double tol) {
  const size_t n = p.size();
  if (n < 4 || !(tol > 0)) return p;
  size_t far = 0;
  for (size_t i = 1; i < n; ++i)
    if ((p[i] - p[0]).squaredNorm() > (p[far] - p[0]).squaredNorm()) far = i;
  if (far == 0) return {p[0], p[n / 2]};
  std::vector<char> keep(n, 0);
  keep[0] = keep[far] = 1;
  std::vector<std::pair<size_t, size_t>> todo{{0, far}, {far, n}};  // index n stands for point 0 again
  auto at = [&](size_t i) -> const Vec3& { return p[i % n]; };
  while (!todo.empty()) {
    const auto [a, b] = todo.back();
    todo.pop_back();
    if (b <= a + 1) continue;
    const Vec3 A = at(a), d = at(b) - A;
    const double len2 = d.squaredNorm();
    double worst = -1;
    size_t wi = a;
    for (size_t i = a + 1; i < b; ++i) {
      const Vec3 v = at(i) - A;
      const double t = len2 > 0 ? std::clamp(v.dot(d) / len2, 0.0, 1.0) : 0.0;
      const double dist = (v - t * d).norm();
      if (dist > worst) {
        worst = dist;
        wi = i;
      }
    }
    if (worst > tol) {
      keep[wi] = 1;
      todo.push_back({a, wi});
      todo.push_back({wi, b});
    }
  }
  std::vector<Vec3> out;
  for (size_t i = 0; i < n; ++i)
    if (keep[i]) out.push_back(p[i]);
  return out;
}

struct Gripper {
  bool known = false;
};

/// result.json's "gripper" (plan::gripperJson): its kind, name and the
/// dimensions the page draws — the palm box of a two-finger hand (keys
/// palm.x, palm.y, palm.z) and the finger length (the approach arrow); the
/// fingers themselves are drawn by each grasp's hand_loop.
json readGripper(const json& result, Gripper& g) {
  const auto it = result.find("gripper");
  if (it == result.end() || it->is_null()) return nullptr;
  const json& j = *it;
  const std::string p = "gripper";
  if (!j.is_object()) bad(p, "expected an object");
  const json& dims = member(j, p, "dimensions");
  if (!dims.is_object()) bad(p + ".dimensions", "expected an object");
  g.known = true;
  auto dim = [&](const char* k) -> json {
    return dims.contains(k) ? json(number(dims[k], p + ".dimensions." + k)) : json(nullptr);
  };
  json out{{"name", j.contains("name") ? text(j["name"], p + ".name") : std::string()},
           {"type", j.contains("type") ? text(j["type"], p + ".type") : std::string()},
           {"reach", j.contains("reach") ? json(number(j["reach"], p + ".reach")) : json(nullptr)},
           {"finger_length", dim("finger.length")}};
  if (dims.contains("palm.x") && dims.contains("palm.y") && dims.contains("palm.z"))
    out["palm"] = {dim("palm.x"), dim("palm.y"), dim("palm.z")};
  return out;
}

// Columns x_p, y_p, z_p of the hand rotation: from `rotation` (rows of
// [x_p y_p z_p]) or, failing that, from `quaternion` [w, x, y, z].
std::array<Vec3, 3> handAxes(const json& g, const std::string& path) {
  Eigen::Matrix3d R;
  if (g.contains("rotation")) {
    const json& r = g["rotation"];
    if (!r.is_array() || r.size() != 3) bad(path + ".rotation", "expected 3 rows of 3 numbers");
    for (int i = 0; i < 3; ++i) R.row(i) = vec3(r[i], path + ".rotation[" + std::to_string(i) + "]").transpose();
  } else if (g.contains("quaternion")) {
    const json& q = g["quaternion"];
    if (!q.is_array() || q.size() != 4) bad(path + ".quaternion", "expected [w, x, y, z]");
    Eigen::Quaterniond quat(number(q[0], path + ".quaternion[0]"), number(q[1], path + ".quaternion[1]"),
                            number(q[2], path + ".quaternion[2]"), number(q[3], path + ".quaternion[3]"));
    if (!(quat.norm() > 1e-9)) bad(path + ".quaternion", "zero quaternion");
    R = quat.normalized().toRotationMatrix();
  } else {
    bad(path, "has neither 'rotation' nor 'quaternion'");
  }
  return {R.col(0), R.col(1), R.col(2)};
}

struct Extent {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = -Vec3::Constant(std::numeric_limits<double>::infinity());
  void add(const Vec3& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  bool empty() const { return !(lo.x() <= hi.x()); }
};

json readGrasp(const json& g, const std::string& path, int nrings, const Gripper& gripper, const Quantum& q,
               Extent& box, bool& drawn) {
  if (!g.is_object()) bad(path, "expected an object");
  const int ring = integer(member(g, path, "ring"), path + ".ring");
  if (ring < 0 || ring >= nrings)
    bad(path + ".ring", "ring index " + std::to_string(ring) + " out of range (" + std::to_string(nrings) + " rings)");
  const int sample = g.contains("sample") ? integer(g["sample"], path + ".sample") : 0;
  const bool accepted = boolean(member(g, path, "accepted"), path + ".accepted");
  json o{{"ring", ring},
         {"sample", sample},
         {"accepted", accepted},
         {"score", g.contains("score") ? rounded(number(g["score"], path + ".score")) : json(0.0)}};
  if (g.contains("reason")) o["reason"] = text(g["reason"], path + ".reason");
  if (g.contains("clearance")) o["clearance"] = rounded(numberOrNull(g["clearance"], path + ".clearance"));
  drawn = sample >= 0;
  if (!drawn) return o;
  const Vec3 p = vec3(member(g, path, "position"), path + ".position");
  const auto axes = handAxes(g, path);
  const json& tips = member(g, path, "fingertips");
  if (!tips.is_array() || tips.size() != 2) bad(path + ".fingertips", "expected two [x, y, z]");
  const Vec3 f0 = vec3(tips[0], path + ".fingertips[0]"), f1 = vec3(tips[1], path + ".fingertips[1]");
  const Vec3 pr = g.contains("ring_point") ? vec3(g["ring_point"], path + ".ring_point") : p;
  o["position"] = q.vec(p);
  o["axes"] = {rounded(axes[0].x()), rounded(axes[0].y()), rounded(axes[0].z()), rounded(axes[1].x()),
               rounded(axes[1].y()), rounded(axes[1].z()), rounded(axes[2].x()), rounded(axes[2].y()),
               rounded(axes[2].z())};
  o["fingertips"] = {q.vec(f0), q.vec(f1)};
  o["ring_point"] = q.vec(pr);
  for (const auto& v : {p, f0, f1, pr}) box.add(v);
  if (g.contains("hand_loop")) {
    json loop = json::array();
    for (const auto& v : vec3List(g["hand_loop"], path + ".hand_loop")) {
      loop.push_back(q.vec(v));
      box.add(v);
    }
    o["hand_loop"] = loop;
  }
  return o;
}

struct Counts {
  int rings = 0, grasps = 0, drawn = 0, accepted = 0;
};

json readComponents(const json& result, const Gripper& gripper, const Quantum& q, double eps, double tolerance,
                    Extent& box, Counts& n, std::vector<double>& grounds) {
  const json& comps = member(result, "(top level)", "components");
  if (!comps.is_array()) bad("components", "expected an array");
  json out = json::array();
  for (size_t ci = 0; ci < comps.size(); ++ci) {
    const std::string cp = "components[" + std::to_string(ci) + "]";
    const json& c = comps[ci];
    if (!c.is_object()) bad(cp, "expected an object");
    json oc{{"index", ci}, {"rings", json::array()}, {"grasps", json::array()}};
    const std::string status = c.contains("status") ? text(c["status"], cp + ".status") : "ok";
    oc["status"] = status;
    if (c.contains("error")) oc["error"] = text(c["error"], cp + ".error");
    if (c.contains("label")) oc["label"] = text(c["label"], cp + ".label");
    if (c.contains("grasp_status")) oc["grasp_status"] = text(c["grasp_status"], cp + ".grasp_status");
    if (c.contains("mesh") && c["mesh"].is_object() && c["mesh"].contains("ground_height"))
      grounds.push_back(number(c["mesh"]["ground_height"], cp + ".mesh.ground_height"));
    if (status == "error") {
      out.push_back(oc);
      continue;
    }
    const json& rings = member(c, cp, "rings");
    if (!rings.is_array()) bad(cp + ".rings", "expected an array");
    for (size_t ri = 0; ri < rings.size(); ++ri) {
      const std::string rp = cp + ".rings[" + std::to_string(ri) + "]";
      const json& r = rings[ri];
      if (!r.is_object()) bad(rp, "expected an object");
      const auto pts = vec3List(member(r, rp, "points"), rp + ".points");
      if (pts.size() < 2) bad(rp + ".points", "a ring needs at least 2 points (got " + std::to_string(pts.size()) + ")");
      for (const auto& p : pts) box.add(p);
      // Drawn as a tube: points closer than a thousandth of the scene to the
      // ring's polyline add nothing to the picture but triangles.
      auto shown = simplifyClosed(dedupe(pts, eps), tolerance);
      if (shown.size() < 2) shown = {pts.front(), pts.back()};
      json orr{{"points", b64floats(shown)},
               {"count", shown.size()},
               {"cage", cageKind(r, rp)},
               {"rank", ri + 1},
               {"length", rounded(number(member(r, rp, "length"), rp + ".length"))}};
      if (r.contains("initial_length")) orr["initial_length"] = rounded(number(r["initial_length"], rp + ".initial_length"));
      double margin = r.contains("escape_margin") ? numberOrNull(r["escape_margin"], rp + ".escape_margin") : std::nan("");
      if (margin < 0) margin = std::nan("");  // ring_t's −1 = not separating
      orr["escape_margin"] = rounded(margin);
      if (r.contains("margin_method")) orr["margin_method"] = text(r["margin_method"], rp + ".margin_method");
      if (r.contains("residual")) {
        const json& res = r["residual"];
        orr["residual"] = rounded(res.is_object() ? numberOrNull(member(res, rp + ".residual", "max"), rp + ".residual.max")
                                                 : numberOrNull(res, rp + ".residual"));
      }
      oc["rings"].push_back(orr);
      ++n.rings;
    }
    if (c.contains("grasps")) {
      const json& gs = c["grasps"];
      if (!gs.is_array()) bad(cp + ".grasps", "expected an array");
      for (size_t gi = 0; gi < gs.size(); ++gi) {
        bool drawn = false;
        oc["grasps"].push_back(readGrasp(gs[gi], cp + ".grasps[" + std::to_string(gi) + "]",
                                         static_cast<int>(rings.size()), gripper, q, box, drawn));
        ++n.grasps;
        n.drawn += drawn;
        n.accepted += oc["grasps"].back()["accepted"].get<bool>();
      }
    }
    out.push_back(oc);
  }
  return out;
}

std::string titleOf(const json& result) {
  if (result.contains("input") && result["input"].is_object()) {
    const json& in = result["input"];
    if (in.contains("path") && in["path"].is_string()) return in["path"].get<std::string>();
    if (in.contains("views") && in["views"].is_array() && !in["views"].empty()) {
      // Views from a log are named "LOG#k": name the log once.
      const size_t n = in["views"].size();
      std::string s = in["views"][0].is_string() ? in["views"][0].get<std::string>() : "views";
      const auto hash = s.rfind('#');
      if (hash != std::string::npos) return s.substr(0, hash) + " (" + std::to_string(n) + (n == 1 ? " view)" : " views)");
      if (n > 1) s += " (+" + std::to_string(n - 1) + " views)";
      return s;
    }
  }
  return "ropecage result";
}

std::string htmlEscape(const std::string& s) {
  std::string o;
  for (char c : s) switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  return o;
}

// JSON inside <script>: "<" only occurs in strings, where \u003c means the same.
std::string scriptSafe(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s)
    if (c == '<')
      o += "\\u003c";
    else
      o += c;
  return o;
}

// Fills the template's markers (each must occur exactly once), all found in
// the template itself, so inserted text is never searched.
std::string fill(const std::string& tpl, const std::vector<std::pair<std::string, std::string>>& parts) {
  std::vector<std::pair<size_t, size_t>> at;  // position in tpl, index in parts
  size_t total = tpl.size();
  for (size_t i = 0; i < parts.size(); ++i) {
    const auto pos = tpl.find(parts[i].first);
    if (pos == std::string::npos || tpl.find(parts[i].first, pos + 1) != std::string::npos)
      throw std::logic_error("viewer template: marker " + parts[i].first + " must occur once");
    at.emplace_back(pos, i);
    total += parts[i].second.size();
  }
  std::sort(at.begin(), at.end());
  std::string out;
  out.reserve(total);
  size_t from = 0;
  for (const auto& [pos, i] : at) {
    out.append(tpl, from, pos - from);
    out += parts[i].second;
    from = pos + parts[i].first.size();
  }
  out.append(tpl, from, std::string::npos);
  return out;
}

std::string script(const char* name, const char* code) {
  std::string c(code);
  if (c.find("</script") != std::string::npos) throw std::logic_error(std::string(name) + " contains </script");
  return c;
}

void validateOptions(const PageOptions& o) {
  if (o.max_display_triangles < 1000 || o.max_display_triangles > 5'000'000)
    throw InputError("page: max_display_triangles must be in [1000, 5000000] (got " +
                     std::to_string(o.max_display_triangles) + ")");
  if (o.max_display_points < 0 || o.max_display_points > 10'000'000)
    throw InputError("page: max_display_points must be in [0, 10000000] (got " + std::to_string(o.max_display_points) +
                     ")");
  if (!(o.ring_tolerance >= 0 && o.ring_tolerance <= 0.01))
    throw InputError("page: ring_tolerance must be in [0, 0.01] (got " + std::to_string(o.ring_tolerance) + ")");
}

// up, the support plane's height and whether a plane was found.
void readScene(const json& result, const std::vector<double>& grounds, json& data) {
  Vec3 up = Vec3::UnitZ();
  if (result.contains("up")) up = vec3(result["up"], "up");
  if (!(up.norm() > 0)) bad("up", "zero vector");
  up.normalize();
  data["up"] = {up.x(), up.y(), up.z()};
  data["ground"] = nullptr;
  data["plane_found"] = nullptr;
  if (result.contains("reconstruction") && result["reconstruction"].is_object()) {
    const json& rc = result["reconstruction"];
    if (rc.contains("ground_height")) data["ground"] = number(rc["ground_height"], "reconstruction.ground_height");
    if (rc.contains("plane_found")) data["plane_found"] = boolean(rc["plane_found"], "reconstruction.plane_found");
  }
  if (data["ground"].is_null() && !grounds.empty()) data["ground"] = *std::min_element(grounds.begin(), grounds.end());
}

// Each mesh gets its share of the display budget (at least min(its
// triangles, 1000), so a small one next to a large one stays visible).
std::vector<core::TriangleSoup> decimate(const std::vector<core::TriangleSoup>& meshes, const PageOptions& o,
                                         PageResult& out) {
  for (const auto& m : meshes) out.mesh_triangles += static_cast<long>(m.triangles.size());
  std::vector<core::TriangleSoup> shown;
  for (size_t i = 0; i < meshes.size(); ++i) {
    const double n = double(meshes[i].triangles.size());
    const double share = out.mesh_triangles > o.max_display_triangles
                             ? std::max(double(o.max_display_triangles) * n / out.mesh_triangles, std::min(n, 1000.0))
                             : n;
    ClusterOptions co;
    co.max_triangles = std::max(1, static_cast<int>(std::floor(share)));
    try {
      shown.push_back(clusterVertices(meshes[i], co).mesh);
    } catch (const InputError& e) {
      std::string msg = e.what();
      const std::string head = "clusterVertices: ";
      if (msg.rfind(head, 0) == 0) msg = msg.substr(head.size());
      throw InputError("page: mesh " + std::to_string(i) + ": " + msg);
    }
    out.display_triangles += static_cast<long>(shown.back().triangles.size());
  }
  return shown;
}

template <typename Index>
std::string b64indices(const core::TriangleSoup& s) {
  std::vector<Index> idx;
  idx.reserve(3 * s.triangles.size());
  for (const auto& t : s.triangles)
    for (int k = 0; k < 3; ++k) idx.push_back(static_cast<Index>(t[k]));
  return base64(idx.data(), idx.size() * sizeof(Index));
}

json encodeMeshes(const std::vector<core::TriangleSoup>& shown, const std::vector<core::TriangleSoup>& meshes,
                  size_t components) {
  json jm = json::array();
  for (size_t i = 0; i < shown.size(); ++i) {
    const bool small = shown[i].points.size() <= 65535;  // 16-bit indices when they fit: half the bytes
    jm.push_back({{"positions", b64floats(shown[i].points)},
                  {"indices", small ? b64indices<std::uint16_t>(shown[i]) : b64indices<std::uint32_t>(shown[i])},
                  {"index_bytes", small ? 2 : 4},
                  {"vertices", shown[i].points.size()},
                  {"triangles", shown[i].triangles.size()},
                  {"source_triangles", meshes[i].triangles.size()},
                  // One mesh per component: the page can show one component at a time.
                  {"component", meshes.size() > 1 && meshes.size() == components ? json(i) : json(-1)}});
  }
  return jm;
}

// Every k-th point, at most `budget` of them.
json encodePoints(const std::vector<Vec3>& pts, int budget, PageResult& out) {
  out.points = static_cast<long>(pts.size());
  if (pts.empty()) return nullptr;
  std::vector<Vec3> keep;
  if (budget > 0) {
    const size_t step = std::max<size_t>(1, (pts.size() + budget - 1) / budget);
    for (size_t i = 0; i < pts.size(); i += step) keep.push_back(pts[i]);
  }
  out.display_points = static_cast<long>(keep.size());
  return {{"positions", b64floats(keep)}, {"count", keep.size()}, {"source_count", pts.size()}};
}

std::string assemble(const std::string& title, const std::string& payload) {
  return fill(assets::kViewerHtml,
              {{"@TITLE@", htmlEscape(title)},
               {"/*@STYLE@*/", assets::kViewerCss},
               {"/*@THREE@*/", "/* three.js r111, MIT License, https://github.com/mrdoob/three.js (Debian libjs-three) */\n" +
                                   script("three.min.js", assets::kThreeJs) + "\n" +
                                   script("OrbitControls.js", assets::kOrbitControlsJs)},
               {"@DATA@", payload},
               {"/*@VIEWER@*/", script("viewer.js", assets::kViewerJs)}});
}

}  // namespace

PageResult makePage(const json& result, const std::vector<core::TriangleSoup>& meshes, const std::vector<Vec3>& points,
                    const PageOptions& options) {
  validateOptions(options);
  if (!result.is_object()) throw InputError("result: expected a JSON object, got " + std::string(result.type_name()));
  PageResult out;
  core::Stopwatch sw;

  // The scene's extent (meshes and points; the meshes are validated when
  // decimated) sets the rounding quantum and the ring tolerance.
  Extent box;
  for (const auto& m : meshes)
    for (const auto& p : m.points)
      if (p.allFinite()) box.add(p);
  std::vector<Vec3> pts;
  pts.reserve(points.size());
  for (const auto& p : points)
    if (p.allFinite()) pts.push_back(p);
  for (const auto& p : pts) box.add(p);
  Quantum q;
  const double diag = box.empty() ? 0.0 : (box.hi - box.lo).norm();
  q.q = std::pow(10.0, std::floor(std::log10(std::max(diag, 1e-9) * 1e-6)));
  const double tolerance = diag * options.ring_tolerance;  // 0 without meshes or points: rings as they are

  Gripper gripper;
  json data;
  data["gripper"] = readGripper(result, gripper);
  Counts n;
  std::vector<double> grounds;
  data["components"] = readComponents(result, gripper, q, q.q, tolerance, box, n, grounds);
  readScene(result, grounds, data);
  const std::string title = options.title.empty() ? titleOf(result) : options.title;
  data["title"] = title;
  out.components = static_cast<int>(data["components"].size());
  out.rings = n.rings;
  out.grasps = n.grasps;
  out.grasps_drawn = n.drawn;
  out.grasps_accepted = n.accepted;
  out.timings.add("read", sw.elapsedMs());

  sw.reset();
  const auto shown = decimate(meshes, options, out);
  out.timings.add("decimate", sw.elapsedMs());

  sw.reset();
  data["meshes"] = encodeMeshes(shown, meshes, data["components"].size());
  data["points"] = encodePoints(pts, options.max_display_points, out);
  if (box.empty()) box.add(Vec3::Zero());
  data["bbox"] = {{"min", q.vec(box.lo)}, {"max", q.vec(box.hi)}};
  const std::string payload = scriptSafe(data.dump());
  out.timings.add("encode", sw.elapsedMs());

  sw.reset();
  out.html = assemble(title, payload);
  out.timings.add("assemble", sw.elapsedMs());
  return out;
}

PageResult writePage(const std::string& path, const json& result, const std::vector<core::TriangleSoup>& meshes,
                     const std::vector<Vec3>& points, const PageOptions& options) {
  PageResult r = makePage(result, meshes, points, options);
  core::Stopwatch sw;
  std::ofstream out(path, std::ios::binary);
  if (!out) throw InputError(path + ": cannot open the file for writing");
  out << r.html;
  out.close();
  if (!out) throw InputError(path + ": write failed");
  r.timings.add("write", sw.elapsedMs());
  return r;
}

}  // namespace ropecage::report
