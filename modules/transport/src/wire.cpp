// Checked decoding: the LCM wire format walked by hand before lcm-gen's
// decoders run, and the decoded values checked after (wire.hpp).
#include "ropecage/transport/wire.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace ropecage::transport {

namespace {

const WireLimits& L = kWireLimits;

// Minimum encoded sizes of the nested elements of variable-length arrays
// (every array empty, every string "" = 4-byte length + NUL).
constexpr std::uint64_t kStringMin = 5;
constexpr std::uint64_t kRingMin = 4 + 4 + 3 * 8 + 2 * kStringMin + 4 + 4 + 1 + 1 + 8 + 2 + 16 + 8 + kStringMin;
constexpr std::uint64_t kGraspMin = 3 * 4 + (3 + 4 + 6 + 3) * 8 + 8 + 1 + 2 * kStringMin;

/// A cursor over the encoded bytes; the first failure is kept in `error`
/// and every later call is a no-op returning false.
class Walker {
 public:
  Walker(const std::uint8_t* d, std::size_t n, const char* type) : d_(d), n_(n), type_(type) {
    if (static_cast<std::uint64_t>(n) > static_cast<std::uint64_t>(L.max_message_bytes))
      fail(type_, "message of " + std::to_string(n) + " bytes exceeds the limit of " +
                      std::to_string(L.max_message_bytes));
  }
  bool ok() const { return error.empty(); }
  std::uint64_t left() const { return n_ - pos_; }

  bool fail(const std::string& field, const std::string& why) {
    if (error.empty()) error = field + ": " + why;
    return false;
  }
  bool skip(std::uint64_t bytes, const std::string& field) {
    if (!ok()) return false;
    if (bytes > left())
      return fail(field, "needs " + std::to_string(bytes) + " bytes, " + std::to_string(left()) + " left");
    pos_ += bytes;
    return true;
  }
  bool u64(std::uint64_t* v, int bytes, const std::string& field) {
    if (!ok()) return false;
    if (static_cast<std::uint64_t>(bytes) > left())
      return fail(field, "truncated (" + std::to_string(left()) + " bytes left, " + std::to_string(bytes) + " needed)");
    std::uint64_t x = 0;
    for (int i = 0; i < bytes; ++i) x = (x << 8) | d_[pos_ + i];
    pos_ += bytes;
    *v = x;
    return true;
  }
  bool i32(std::int32_t* v, const std::string& field) {
    std::uint64_t x = 0;
    if (!u64(&x, 4, field)) return false;
    *v = static_cast<std::int32_t>(static_cast<std::uint32_t>(x));
    return true;
  }
  bool hash(std::int64_t expected) {
    std::uint64_t h = 0;
    if (!u64(&h, 8, type_ + " fingerprint")) return false;
    if (static_cast<std::int64_t>(h) != expected) return fail(type_, "fingerprint mismatch (not a " + type_ + ")");
    return true;
  }
  /// An int32 count of the array that follows: >= 0, within the limit, and
  /// count × min_element_bytes within the bytes left (64-bit arithmetic).
  bool count(std::int32_t* v, std::uint64_t min_element_bytes, const std::string& field) {
    if (!i32(v, field)) return false;
    if (*v < 0) return fail(field, std::to_string(*v) + " is negative");
    if (*v > L.max_elements)
      return fail(field, std::to_string(*v) + " exceeds the limit of " + std::to_string(L.max_elements));
    const std::uint64_t need = static_cast<std::uint64_t>(*v) * min_element_bytes;
    if (need > left())
      return fail(field, std::to_string(*v) + " needs " + std::to_string(need) + " bytes, " + std::to_string(left()) +
                             " left");
    return true;
  }
  /// A string: int32 length including the NUL (>= 1), then the bytes.
  bool str(const std::string& field) {
    std::int32_t len = 0;
    if (!i32(&len, field + " length")) return false;
    if (len < 1) return fail(field, "length " + std::to_string(len) + " (must be >= 1: it counts the NUL)");
    if (len > L.max_string_bytes)
      return fail(field, "length " + std::to_string(len) + " exceeds the limit of " + std::to_string(L.max_string_bytes));
    return skip(static_cast<std::uint64_t>(len), field);
  }
  bool end() {
    if (!ok()) return false;
    if (pos_ != n_) return fail(type_, std::to_string(n_ - pos_) + " bytes after the end of the message");
    return true;
  }
  const std::string& type() const { return type_; }
  std::string error;

 private:
  const std::uint8_t* d_;
  std::uint64_t n_;
  std::uint64_t pos_ = 0;
  std::string type_;
};

using U = std::uint64_t;

bool walkHeader(Walker& w, const std::string& f) { return w.skip(16, f + ".utime/seq") && w.str(f + ".frame_name"); }
bool walkPose(Walker& w, const std::string& f) { return w.skip(7 * 8, f); }

bool walkMesh(Walker& w, const std::string& f) {
  std::int32_t nv = 0, nt = 0;
  return walkHeader(w, f + ".header") && w.count(&nv, 24, f + ".num_vertices") && w.skip(U(nv) * 24, f + ".vertices") &&
         w.count(&nt, 12, f + ".num_triangles") && w.skip(U(nt) * 12, f + ".triangles") &&
         w.skip(24 + 8 + 1, f + ".up/ground_height/valid") && w.str(f + ".validation_summary") &&
         w.skip(4 + 4 + 4, f + ".genus/object_id/num_objects");
}

bool walkRing(Walker& w, const std::string& f) {
  std::int32_t n = 0;
  // points, normals 24 each; on_vertex 4; on_edge 8; on_t 8 per point.
  return w.skip(4, f + ".component") && w.count(&n, 24 + 24 + 4 + 8 + 8, f + ".num_points") &&
         w.skip(U(n) * 68, f + ".points..on_t") && w.skip(24, f + ".length/initial_length/isovalue") &&
         w.str(f + ".cage") && w.str(f + ".cage_reason") && w.skip(4 + 4 + 1 + 1 + 8 + 2 + 16 + 8, f + ".rank..residual") &&
         w.str(f + ".details_json");
}

bool walkGrasp(Walker& w, const std::string& f) {
  return w.skip(12 + (3 + 4 + 6 + 3) * 8 + 8 + 1, f + ".component..accepted") && w.str(f + ".reason") &&
         w.str(f + ".details_json");
}

template <class F>
std::string top(const std::uint8_t* d, std::size_t n, const char* type, std::int64_t hash, F body) {
  Walker w(d, n, type);
  if (w.hash(hash) && body(w)) w.end();
  return w.error;
}

bool finite(double v) { return std::isfinite(v); }
template <class Arr>
bool allFinite(const Arr& a) {
  for (const auto& v : a)
    if (!std::isfinite(v)) return false;
  return true;
}

std::string rows(const std::string& f, const std::vector<std::vector<double>>& a, std::size_t cols, bool need_finite) {
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].size() != cols) return f + "[" + std::to_string(i) + "] has " + std::to_string(a[i].size()) + " entries";
    if (need_finite && !allFinite(a[i])) return f + "[" + std::to_string(i) + "] is not finite";
  }
  return "";
}

std::string sizeIs(const std::string& f, std::size_t actual, std::int32_t count, const char* count_name) {
  if (count < 0 || actual != static_cast<std::size_t>(count))
    return f + " has " + std::to_string(actual) + " entries but " + count_name + " = " + std::to_string(count);
  return "";
}

std::string poseCheck(const ropecage::pose_t& m, const std::string& f) {
  if (!allFinite(m.position)) return f + ".position is not finite";
  if (!allFinite(m.orientation)) return f + ".orientation is not finite";
  return "";
}

std::string meshCheck(const ropecage::mesh_t& m, const std::string& f) {
  std::string e = sizeIs(f + ".vertices", m.vertices.size(), m.num_vertices, "num_vertices");
  if (e.empty()) e = sizeIs(f + ".triangles", m.triangles.size(), m.num_triangles, "num_triangles");
  if (e.empty()) e = rows(f + ".vertices", m.vertices, 3, true);
  if (e.empty())
    for (std::size_t i = 0; i < m.triangles.size() && e.empty(); ++i)
      if (m.triangles[i].size() != 3) e = f + ".triangles[" + std::to_string(i) + "] does not have 3 corners";
  if (e.empty() && !allFinite(m.up)) e = f + ".up is not finite";
  if (e.empty() && !finite(m.ground_height)) e = f + ".ground_height is not finite";
  if (e.empty() && (m.num_objects < 1 || m.num_objects > L.max_objects || m.object_id < 0 || m.object_id >= m.num_objects))
    e = f + ".object_id = " + std::to_string(m.object_id) + " of num_objects = " + std::to_string(m.num_objects) +
        " (need 0 <= object_id < num_objects <= " + std::to_string(L.max_objects) + ")";
  return e;
}

std::string ringCheck(const ropecage::ring_t& r, const std::string& f) {
  const std::size_t n = r.num_points < 0 ? 0 : static_cast<std::size_t>(r.num_points);
  if (r.num_points < 0 || r.points.size() != n || r.normals.size() != n || r.on_vertex.size() != n ||
      r.on_edge.size() != n || r.on_t.size() != n)
    return f + ": array sizes do not match num_points = " + std::to_string(r.num_points);
  std::string e = rows(f + ".points", r.points, 3, true);
  if (e.empty()) e = rows(f + ".normals", r.normals, 3, true);
  if (!e.empty()) return e;
  for (std::size_t i = 0; i < n; ++i)
    if (r.on_edge[i].size() != 2) return f + ".on_edge[" + std::to_string(i) + "] does not have 2 ends";
  if (!allFinite(r.on_t)) return f + ".on_t is not finite";
  if (!finite(r.length) || !finite(r.initial_length) || !finite(r.isovalue))
    return f + ".length/initial_length/isovalue is not finite";
  if (!finite(r.escape_margin) || !allFinite(r.side_width) || !finite(r.residual))
    return f + ".escape_margin/side_width/residual is not finite";
  if (r.alternate_of < -1) return f + ".alternate_of = " + std::to_string(r.alternate_of) + " (must be >= -1)";
  return "";
}

std::string graspCheck(const ropecage::grasp_t& g, const std::string& f) {
  if (std::isnan(g.score)) return f + ".score is NaN";
  if (g.accepted && (!allFinite(g.position) || !allFinite(g.quaternion) || !allFinite(g.approach) ||
                     !allFinite(g.fingertips[0]) || !allFinite(g.fingertips[1])))
    return f + ": an accepted grasp with a non-finite position, quaternion, fingertip or approach";
  return "";
}

std::string idx(const char* f, std::size_t i) { return std::string(f) + "[" + std::to_string(i) + "]"; }

}  // namespace

// ---- before the generated decoder ----

std::string checkEncoded(const std::uint8_t* d, std::size_t n, const ropecage::header_t*) {
  return top(d, n, "header_t", ropecage::header_t::getHash(), [](Walker& w) { return walkHeader(w, "header_t"); });
}

std::string checkEncoded(const std::uint8_t* d, std::size_t n, const ropecage::pose_t*) {
  return top(d, n, "pose_t", ropecage::pose_t::getHash(), [](Walker& w) { return walkPose(w, "pose_t"); });
}

std::string checkEncoded(const std::uint8_t* d, std::size_t n, const ropecage::depth_frame_t*) {
  return top(d, n, "depth_frame_t", ropecage::depth_frame_t::getHash(), [](Walker& w) {
    std::int32_t np = 0;
    return walkHeader(w, "depth_frame_t.header") && walkPose(w, "depth_frame_t.sensor_pose") &&
           w.skip(8 + 5 * 8, "depth_frame_t.width..depth_scale") && w.count(&np, 2, "depth_frame_t.num_pixels") &&
           w.skip(U(np) * 2, "depth_frame_t.depth");
  });
}

std::string checkEncoded(const std::uint8_t* d, std::size_t n, const ropecage::point_cloud_t*) {
  return top(d, n, "point_cloud_t", ropecage::point_cloud_t::getHash(), [](Walker& w) {
    std::int32_t np = 0, nc = 0;
    return walkHeader(w, "point_cloud_t.header") && walkPose(w, "point_cloud_t.sensor_pose") &&
           w.skip(8, "point_cloud_t.width/height") && w.count(&np, 12, "point_cloud_t.num_points") &&
           w.skip(U(np) * 12, "point_cloud_t.x/y/z") && w.count(&nc, 4, "point_cloud_t.num_colors") &&
           w.skip(U(nc) * 4, "point_cloud_t.rgb");
  });
}

std::string checkEncoded(const std::uint8_t* d, std::size_t n, const ropecage::mesh_t*) {
  return top(d, n, "mesh_t", ropecage::mesh_t::getHash(), [](Walker& w) { return walkMesh(w, "mesh_t"); });
}

std::string checkEncoded(const std::uint8_t* d, std::size_t n, const ropecage::ring_t*) {
  return top(d, n, "ring_t", ropecage::ring_t::getHash(), [](Walker& w) { return walkRing(w, "ring_t"); });
}

std::string checkEncoded(const std::uint8_t* d, std::size_t n, const ropecage::ring_set_t*) {
  return top(d, n, "ring_set_t", ropecage::ring_set_t::getHash(), [](Walker& w) {
    std::int32_t nr = 0;
    if (!(walkHeader(w, "ring_set_t.header") && walkMesh(w, "ring_set_t.mesh") &&
          w.count(&nr, kRingMin, "ring_set_t.num_rings")))
      return false;
    for (std::int32_t i = 0; i < nr; ++i)
      if (!walkRing(w, idx("ring_set_t.rings", i))) return false;
    return true;
  });
}

std::string checkEncoded(const std::uint8_t* d, std::size_t n, const ropecage::grasp_t*) {
  return top(d, n, "grasp_t", ropecage::grasp_t::getHash(), [](Walker& w) { return walkGrasp(w, "grasp_t"); });
}

std::string checkEncoded(const std::uint8_t* d, std::size_t n, const ropecage::grasp_set_t*) {
  return top(d, n, "grasp_set_t", ropecage::grasp_set_t::getHash(), [](Walker& w) {
    std::int32_t ng = 0;
    if (!(walkHeader(w, "grasp_set_t.header") && w.count(&ng, kGraspMin, "grasp_set_t.num_grasps"))) return false;
    for (std::int32_t i = 0; i < ng; ++i)
      if (!walkGrasp(w, idx("grasp_set_t.grasps", i))) return false;
    return w.skip(4, "grasp_set_t.object_id") && w.str("grasp_set_t.status");
  });
}

std::string checkEncoded(const std::uint8_t* d, std::size_t n, const ropecage::stage_status_t*) {
  return top(d, n, "stage_status_t", ropecage::stage_status_t::getHash(), [](Walker& w) {
    return walkHeader(w, "stage_status_t.header") && w.str("stage_status_t.stage") &&
           w.skip(8 + 1, "stage_status_t.input_seq/ok") && w.str("stage_status_t.reason") &&
           w.skip(8 + 4 + 4, "stage_status_t.latency_ms/object_id/num_objects");
  });
}

// ---- after the generated decoder ----

std::string checkDecoded(const ropecage::header_t&) { return ""; }

std::string checkDecoded(const ropecage::pose_t& m) { return poseCheck(m, "pose_t"); }

std::string checkDecoded(const ropecage::depth_frame_t& m) {
  std::string e = poseCheck(m.sensor_pose, "depth_frame_t.sensor_pose");
  if (!e.empty()) return e;
  e = sizeIs("depth_frame_t.depth", m.depth.size(), m.num_pixels, "num_pixels");
  if (!e.empty()) return e;
  if (m.width < 0 || m.height < 0 ||
      static_cast<std::int64_t>(m.width) * static_cast<std::int64_t>(m.height) != m.num_pixels)
    return "depth_frame_t.width x height = " + std::to_string(m.width) + "x" + std::to_string(m.height) +
           " does not match num_pixels = " + std::to_string(m.num_pixels);
  if (!finite(m.fx) || !finite(m.fy) || !finite(m.cx) || !finite(m.cy) || !finite(m.depth_scale))
    return "depth_frame_t.fx/fy/cx/cy/depth_scale is not finite";
  return "";
}

std::string checkDecoded(const ropecage::point_cloud_t& m) {
  std::string e = poseCheck(m.sensor_pose, "point_cloud_t.sensor_pose");
  if (e.empty()) e = sizeIs("point_cloud_t.x", m.x.size(), m.num_points, "num_points");
  if (e.empty()) e = sizeIs("point_cloud_t.y", m.y.size(), m.num_points, "num_points");
  if (e.empty()) e = sizeIs("point_cloud_t.z", m.z.size(), m.num_points, "num_points");
  if (e.empty()) e = sizeIs("point_cloud_t.rgb", m.rgb.size(), m.num_colors, "num_colors");
  if (!e.empty()) return e;
  if (m.width < 0 || m.height < 0 ||
      static_cast<std::int64_t>(m.width) * static_cast<std::int64_t>(m.height) != m.num_points)
    return "point_cloud_t.width x height = " + std::to_string(m.width) + "x" + std::to_string(m.height) +
           " does not match num_points = " + std::to_string(m.num_points);
  for (std::size_t i = 0; i < m.x.size(); ++i)  // NaN marks a missing point; infinity is never valid
    if (std::isinf(m.x[i]) || std::isinf(m.y[i]) || std::isinf(m.z[i]))
      return "point_cloud_t point " + std::to_string(i) + " is infinite";
  return "";
}

std::string checkDecoded(const ropecage::mesh_t& m) { return meshCheck(m, "mesh_t"); }

std::string checkDecoded(const ropecage::ring_t& m) { return ringCheck(m, "ring_t"); }

std::string checkDecoded(const ropecage::ring_set_t& m) {
  std::string e = meshCheck(m.mesh, "ring_set_t.mesh");
  if (e.empty()) e = sizeIs("ring_set_t.rings", m.rings.size(), m.num_rings, "num_rings");
  for (std::size_t i = 0; i < m.rings.size() && e.empty(); ++i) e = ringCheck(m.rings[i], idx("ring_set_t.rings", i));
  return e;
}

std::string checkDecoded(const ropecage::grasp_t& m) { return graspCheck(m, "grasp_t"); }

std::string checkDecoded(const ropecage::grasp_set_t& m) {
  std::string e = sizeIs("grasp_set_t.grasps", m.grasps.size(), m.num_grasps, "num_grasps");
  for (std::size_t i = 0; i < m.grasps.size() && e.empty(); ++i)
    e = graspCheck(m.grasps[i], idx("grasp_set_t.grasps", i));
  if (e.empty() && (m.object_id < -1 || m.object_id >= L.max_objects))
    e = "grasp_set_t.object_id = " + std::to_string(m.object_id) + " (must be in [-1, " + std::to_string(L.max_objects) + "))";
  return e;
}

std::string checkDecoded(const ropecage::stage_status_t& m) {
  if (!finite(m.latency_ms)) return "stage_status_t.latency_ms is not finite";
  if (m.num_objects < 0 || m.num_objects > L.max_objects || m.object_id < -1 ||
      (m.object_id >= 0 && m.object_id >= std::max(m.num_objects, 1)))
    return "stage_status_t.object_id = " + std::to_string(m.object_id) + " of num_objects = " +
           std::to_string(m.num_objects) + " (need -1 <= object_id < num_objects <= " + std::to_string(L.max_objects) +
           ")";
  return "";
}

}  // namespace ropecage::transport
