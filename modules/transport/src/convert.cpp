#include "ropecage/transport/convert.hpp"

#include <cmath>
#include <limits>

#include "ropecage/plan/result_json.hpp"
#include "ropecage/transport/transport.hpp"

namespace ropecage::transport {

using core::InputError;

ropecage::header_t makeHeader(std::int64_t seq, const std::string& frame_name, std::int64_t utime) {
  ropecage::header_t h;
  h.utime = utime ? utime : nowUtime();
  h.seq = seq;
  h.frame_name = frame_name;
  return h;
}

ropecage::mesh_t toMeshMessage(const ropecage::header_t& header, const core::TriangleSoup& soup, const core::Vec3& up,
                               double ground_height, bool valid, const std::string& summary, int genus,
                               int object_id, int num_objects) {
  ropecage::mesh_t m;
  m.header = header;
  m.num_vertices = static_cast<int32_t>(soup.points.size());
  m.vertices.reserve(soup.points.size());
  for (const auto& p : soup.points) m.vertices.push_back({p.x(), p.y(), p.z()});
  m.num_triangles = static_cast<int32_t>(soup.triangles.size());
  m.triangles.reserve(soup.triangles.size());
  for (const auto& t : soup.triangles) m.triangles.push_back({t[0], t[1], t[2]});
  m.up[0] = up.x();
  m.up[1] = up.y();
  m.up[2] = up.z();
  m.ground_height = ground_height;
  m.valid = valid;
  m.validation_summary = summary;
  m.genus = genus;
  m.object_id = object_id;
  m.num_objects = num_objects;
  return m;
}

MeshInput fromMeshMessage(const ropecage::mesh_t& m) {
  MeshInput in;
  if (m.num_vertices < 0 || m.num_triangles < 0 || static_cast<size_t>(m.num_vertices) != m.vertices.size() ||
      static_cast<size_t>(m.num_triangles) != m.triangles.size())
    throw InputError("mesh_t: array sizes do not match num_vertices/num_triangles");
  if (m.num_triangles == 0) throw InputError("mesh_t: the mesh has no triangles");
  in.soup.points.reserve(m.vertices.size());
  for (int32_t i = 0; i < m.num_vertices; ++i) {
    const auto& v = m.vertices[i];
    if (v.size() != 3) throw InputError("mesh_t: vertex " + std::to_string(i) + " does not have 3 coordinates");
    const core::Vec3 p(v[0], v[1], v[2]);
    if (!p.allFinite()) throw InputError("mesh_t: vertex " + std::to_string(i) + " has a non-finite coordinate");
    in.soup.points.push_back(p);
  }
  in.soup.triangles.reserve(m.triangles.size());
  for (int32_t f = 0; f < m.num_triangles; ++f) {
    const auto& t = m.triangles[f];
    if (t.size() != 3) throw InputError("mesh_t: triangle " + std::to_string(f) + " does not have 3 corners");
    for (int k = 0; k < 3; ++k)
      if (t[k] < 0 || t[k] >= m.num_vertices)
        throw InputError("mesh_t: triangle " + std::to_string(f) + " refers to vertex " + std::to_string(t[k]) +
                         " but the mesh has " + std::to_string(m.num_vertices) + " vertices");
    in.soup.triangles.push_back({t[0], t[1], t[2]});
  }
  in.up = core::Vec3(m.up[0], m.up[1], m.up[2]);
  if (!in.up.allFinite() || in.up.norm() < 1e-12) throw InputError("mesh_t: up must be a finite non-zero vector");
  in.up.normalize();
  if (!std::isfinite(m.ground_height)) throw InputError("mesh_t: ground_height is not finite");
  in.ground_height = m.ground_height;
  return in;
}

ropecage::ring_set_t toRingSetMessage(const ropecage::header_t& header, const ropecage::mesh_t& mesh,
                                      const plan::MeshPlan& plan) {
  ropecage::ring_set_t s;
  s.header = header;
  s.mesh = mesh;
  for (size_t c = 0; c < plan.components.size(); ++c) {
    const plan::ComponentPlan& cp = plan.components[c];
    const auto& gid = cp.component.vertex_ids;  // component vertex -> mesh vertex
    auto encode = [&](const rings::PlannedRing& r, int32_t alternate_of) {
      ropecage::ring_t m;
      m.component = static_cast<int32_t>(c);
      m.alternate_of = alternate_of;
      m.num_points = static_cast<int32_t>(r.points.size());
      for (size_t i = 0; i < r.points.size(); ++i) {
        const auto& q = r.points[i];
        const auto& p = q.position;
        const auto& n = r.normals[i];
        m.points.push_back({p.x(), p.y(), p.z()});
        m.normals.push_back({n.x(), n.y(), n.z()});
        m.on_vertex.push_back(q.onVertex() ? gid[q.vertex] : -1);
        m.on_edge.push_back(q.onVertex() ? std::vector<int32_t>{-1, -1} : std::vector<int32_t>{gid[q.a], gid[q.b]});
        m.on_t.push_back(q.onVertex() ? 0.0 : q.t);
      }
      m.length = r.length;
      m.initial_length = r.initial_length;
      m.isovalue = r.isovalue;
      m.cage = rings::toString(r.cage);
      m.cage_reason = r.cage_reason;
      m.rank = r.rank;
      m.simple = r.caging.simple;
      m.separating = r.caging.separating || !r.caging.simple;  // never claim a non-separating non-simple ring
      const bool sides = r.caging.simple && r.caging.separating;
      m.escape_margin = sides && std::isfinite(r.caging.escape_margin) ? r.caging.escape_margin : -1.0;
      for (int k = 0; k < 2; ++k) {
        m.side_toward_ground[k] = sides && r.caging.sides[k].touches_ground;
        m.side_width[k] = sides && std::isfinite(r.caging.sides[k].width) ? r.caging.sides[k].width : -1.0;
      }
      const double res = r.certificate.residual();
      m.residual = std::isfinite(res) ? res : -1.0;
      m.details_json = plan::ringJson(r, gid, alternate_of < 0).dump();
      s.rings.push_back(std::move(m));
    };
    for (size_t k = 0; k < cp.plan.rings.size(); ++k) {
      const auto& r = cp.plan.rings[k];
      encode(r, -1);
      for (const auto& alt : r.alternates) encode(alt, static_cast<int32_t>(k));
    }
  }
  s.num_rings = static_cast<int32_t>(s.rings.size());
  return s;
}

plan::MeshPlan meshPlanFromMessage(const ropecage::ring_set_t& msg, core::TriangleSoup* soup) {
  const MeshInput in = fromMeshMessage(msg.mesh);
  plan::MeshPlan out;
  out.up = in.up;
  out.ground_height = in.ground_height;
  auto comps = core::splitComponents(in.soup);
  // mesh vertex -> (component, local index)
  std::vector<std::pair<int, int>> local(in.soup.points.size(), {-1, -1});
  for (size_t c = 0; c < comps.size(); ++c)
    for (size_t v = 0; v < comps[c].vertex_ids.size(); ++v)
      local[comps[c].vertex_ids[v]] = {static_cast<int>(c), static_cast<int>(v)};
  for (auto& c : comps) {
    plan::ComponentPlan cp;
    cp.component = std::move(c);
    out.components.push_back(std::move(cp));
  }
  if (msg.num_rings < 0 || static_cast<size_t>(msg.num_rings) != msg.rings.size())
    throw InputError("ring_set_t: array size does not match num_rings");
  const int nv = static_cast<int>(in.soup.points.size());
  for (int32_t i = 0; i < msg.num_rings; ++i) {
    const ropecage::ring_t& r = msg.rings[i];
    const std::string where = "ring_set_t: ring " + std::to_string(i);
    if (r.component < 0 || r.component >= static_cast<int32_t>(out.components.size()))
      throw InputError(where + ": component " + std::to_string(r.component) + " out of range (" +
                       std::to_string(out.components.size()) + " components)");
    const size_t n = static_cast<size_t>(std::max(0, r.num_points));
    if (r.num_points < 0 || r.points.size() != n || r.normals.size() != n || r.on_vertex.size() != n ||
        r.on_edge.size() != n || r.on_t.size() != n)
      throw InputError(where + ": array sizes do not match num_points");
    rings::PlannedRing pr;
    auto localIndex = [&](int32_t v, size_t k) {
      if (v < 0 || v >= nv || local[v].first != r.component)
        throw InputError(where + ": point " + std::to_string(k) + " refers to vertex " + std::to_string(v) +
                         ", not a vertex of component " + std::to_string(r.component));
      return local[v].second;
    };
    for (size_t k = 0; k < n; ++k) {
      if (r.points[k].size() != 3 || r.normals[k].size() != 3 || r.on_edge[k].size() != 2)
        throw InputError(where + ": point " + std::to_string(k) + " does not have 3 coordinates");
      rings::SurfacePoint p;
      p.position = core::Vec3(r.points[k][0], r.points[k][1], r.points[k][2]);
      const core::Vec3 nrm(r.normals[k][0], r.normals[k][1], r.normals[k][2]);
      if (!p.position.allFinite() || !nrm.allFinite() || !std::isfinite(r.on_t[k]))
        throw InputError(where + ": point " + std::to_string(k) + " is not finite");
      if (nrm.norm() < 1e-12) throw InputError(where + ": normal " + std::to_string(k) + " is zero");
      if (r.on_vertex[k] >= 0) {
        p.vertex = localIndex(r.on_vertex[k], k);
      } else {
        p.a = localIndex(r.on_edge[k][0], k);
        p.b = localIndex(r.on_edge[k][1], k);
        p.t = r.on_t[k];
      }
      pr.points.push_back(p);
      pr.normals.push_back(nrm.normalized());
    }
    if (!std::isfinite(r.length) || !std::isfinite(r.initial_length))
      throw InputError(where + ": length is not finite");
    pr.length = r.length;
    pr.initial_length = r.initial_length;
    pr.isovalue = r.isovalue;
    pr.rank = r.rank;
    pr.cage_reason = r.cage_reason;
    if (r.cage == "linked")
      pr.cage = rings::CageKind::Linked;
    else if (r.cage == "waist")
      pr.cage = rings::CageKind::Waist;
    else if (r.cage == "none")
      pr.cage = rings::CageKind::None;
    else
      throw InputError(where + ": unknown cage kind '" + r.cage + "' (known: linked, waist, none)");
    pr.converged = r.residual >= 0;
    pr.caging.simple = r.simple;
    pr.caging.separating = r.separating || !r.simple;
    pr.caging.escape_margin = !pr.caging.separating ? std::numeric_limits<double>::infinity()
                              : (r.simple && r.escape_margin >= 0) ? r.escape_margin
                                                                   : std::numeric_limits<double>::quiet_NaN();
    for (int k = 0; k < 2; ++k) {
      pr.caging.sides[k].touches_ground = r.side_toward_ground[k];
      pr.caging.sides[k].width = r.side_width[k] >= 0 ? r.side_width[k] : std::numeric_limits<double>::quiet_NaN();
      pr.caging.sides[k].margin = pr.caging.sides[k].width - pr.length;
    }
    auto& own = out.components[r.component].plan.rings;
    if (r.alternate_of < -1 || r.alternate_of >= static_cast<int32_t>(own.size()))
      throw InputError(where + ": alternate_of " + std::to_string(r.alternate_of) + " is not a ring before it (component " +
                       std::to_string(r.component) + " has " + std::to_string(own.size()) + " so far)");
    if (r.alternate_of >= 0)
      own[static_cast<size_t>(r.alternate_of)].alternates.push_back(std::move(pr));
    else
      own.push_back(std::move(pr));
  }
  if (soup) *soup = in.soup;
  return out;
}

ropecage::grasp_set_t toGraspSetMessage(const ropecage::header_t& header, const plan::MeshPlan& plan) {
  ropecage::grasp_set_t s;
  s.header = header;
  s.object_id = 0;  // the caller sets the ring set's object
  std::string status;
  for (size_t c = 0; c < plan.components.size(); ++c) {
    const plan::ComponentPlan& cp = plan.components[c];
    if (!cp.grasps_planned) continue;
    if (plan.components.size() > 1)
      status += (status.empty() ? "" : "; ") + std::string("component ") + std::to_string(c) + ": ";
    status += cp.grasps.status;
    for (const auto& g : cp.grasps.grasps) {
      ropecage::grasp_t m;
      m.component = static_cast<int32_t>(c);
      m.ring = g.ring;
      m.sample = g.sample;
      for (int k = 0; k < 3; ++k) {
        m.position[k] = g.position[k];
        m.approach[k] = g.approach[k];
        m.fingertips[0][k] = g.fingertips[0][k];
        m.fingertips[1][k] = g.fingertips[1][k];
      }
      m.quaternion[0] = g.quaternion.w();
      m.quaternion[1] = g.quaternion.x();
      m.quaternion[2] = g.quaternion.y();
      m.quaternion[3] = g.quaternion.z();
      m.score = g.score;
      m.accepted = g.accepted;
      m.reason = g.reason;
      m.details_json = plan::graspJson(g).dump();
      s.grasps.push_back(std::move(m));
    }
  }
  s.num_grasps = static_cast<int32_t>(s.grasps.size());
  s.status = status.empty() ? "no rings: nothing to grasp" : status;
  return s;
}

ropecage::stage_status_t makeStatus(const std::string& stage, const ropecage::header_t& input, bool ok,
                                    const std::string& reason, double latency_ms, int object_id, int num_objects) {
  ropecage::stage_status_t s;
  s.header = makeHeader(input.seq, input.frame_name);
  s.stage = stage;
  s.input_seq = input.seq;
  s.ok = ok;
  s.reason = reason;
  s.latency_ms = latency_ms;
  s.object_id = object_id;
  s.num_objects = num_objects;
  return s;
}

}  // namespace ropecage::transport
