#include "ropecage/plan/result_json.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <yaml-cpp/yaml.h>

namespace ropecage::plan {

using core::Vec3;
using nlohmann::json;

namespace {

json vec(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

}  // namespace

json number(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

namespace {

/// A YAML scalar, sequence or mapping as JSON (scalars as bool, int, number or string).
json yamlJson(const YAML::Node& n) {
  if (n.IsMap()) {
    json j = json::object();
    for (const auto& kv : n) j[kv.first.as<std::string>()] = yamlJson(kv.second);
    return j;
  }
  if (n.IsSequence()) {
    json j = json::array();
    for (const auto& x : n) j.push_back(yamlJson(x));
    return j;
  }
  if (!n.IsScalar()) return nullptr;
  bool b;
  long long i;
  double d;
  if (YAML::convert<bool>::decode(n, b)) return b;
  if (YAML::convert<long long>::decode(n, i)) return i;
  if (YAML::convert<double>::decode(n, d)) return number(d);
  return n.as<std::string>();
}

/// The `field:` options as used: method, the solver's options with its defaults, ground_tolerance.
json fieldOptionsJson(const topology::FieldOptions& f) {
  json j{{"method", f.method}};
  const json solver = yamlJson(topology::makeFieldSolver(f)->options());
  if (solver.is_object()) j.update(solver);
  j["ground_tolerance"] = f.ground_tolerance;
  return j;
}

}  // namespace

json ringJson(const rings::PlannedRing& ring, const std::vector<int>& vertex_ids) {
  return ringJson(ring, vertex_ids, true);
}

json ringJson(const rings::PlannedRing& ring, const std::vector<int>& vertex_ids, bool with_alternates) {
  auto gid = [&](int v) { return vertex_ids.empty() ? v : vertex_ids[v]; };
  json pts = json::array(), on = json::array(), normals = json::array();
  for (size_t i = 0; i < ring.points.size(); ++i) {
    const auto& p = ring.points[i];
    pts.push_back(vec(p.position));
    normals.push_back(vec(ring.normals[i]));
    if (p.onVertex())
      on.push_back({{"vertex", gid(p.vertex)}});
    else
      on.push_back({{"edge", {gid(p.a), gid(p.b)}}, {"t", p.t}});
  }
  const auto& c = ring.caging;
  json j{{"points", pts},
         {"on", on},
         {"normals", normals},
         {"length", ring.length},
         {"centroid", vec(ring.centroid)},
         {"initial_length", ring.initial_length},
         {"source", ring.source},
         {"isovalue", ring.isovalue},
         {"merged_isovalues", ring.merged_isovalues},
         {"cage", rings::toString(ring.cage)},
         {"rank", ring.rank},
         {"linking", ring.linking},
         {"homology", ring.homology},
         {"separating", c.simple ? json(c.separating) : json(nullptr)},
         {"simple", c.simple},
         {"converged", ring.converged},
         {"stable", ring.stable},
         {"descents", ring.descents},
         {"residual",
          {{"max", number(ring.certificate.residual())},
           {"edge", ring.certificate.edge_residual},
           {"vertex", ring.certificate.vertex_residual},
           {"min_vertex_angle", number(ring.certificate.min_vertex_angle)},
           {"vertex_points", ring.certificate.vertex_points}}},
         {"rounds", ring.rounds},
         {"pushes", ring.pushes}};
  if (ring.cage == rings::CageKind::None) j["cage_reason"] = ring.cage_reason;
  if (c.simple && c.separating) {
    j["escape_margin"] = number(c.escape_margin);
    j["margin_method"] = c.method;
    json sides = json::array();
    for (const auto& s : c.sides)
      sides.push_back({{"toward_ground", s.touches_ground}, {"faces", s.faces}, {"width", s.width}, {"margin", s.margin}});
    j["sides"] = sides;
  } else {
    j["escape_margin"] = nullptr;
  }
  if (with_alternates) {
    json alt = json::array();
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto& a : ring.alternates) {
      alt.push_back(ringJson(a, vertex_ids, false));
      lo = std::min(lo, a.length);
      hi = std::max(hi, a.length);
    }
    j["alternates"] = {{"count", ring.alternates.size()},
                       {"length_min", number(lo)},
                       {"length_max", number(hi)},
                       {"rings", alt}};
  }
  return j;
}

json graspJson(const grasp::Grasp& g) {
  json rot = json::array();
  for (int r = 0; r < 3; ++r) rot.push_back({g.rotation(r, 0), g.rotation(r, 1), g.rotation(r, 2)});
  json loop = json::array();
  for (const Vec3& p : g.hand_loop) loop.push_back(vec(p));
  json j{{"ring", g.ring},
         {"alternate", g.alternate},
         {"sample", g.sample},
         {"cage", rings::toString(g.cage)},
         {"rank", g.rank},
         {"score", g.score},
         {"accepted", g.accepted},
         {"position", vec(g.position)},
         {"rotation", rot},
         {"quaternion", {g.quaternion.w(), g.quaternion.x(), g.quaternion.y(), g.quaternion.z()}},
         {"fingertips", {vec(g.fingertips[0]), vec(g.fingertips[1])}},
         {"approach", vec(g.approach)},
         {"approach_up_deg", number(g.approach_up_deg)},
         {"ring_point", vec(g.ring_point)},
         {"ring_depth", number(g.ring_depth)},
         {"standoff", number(g.standoff)},
         {"tip_depth", number(g.tip_depth)},
         {"hand_loop", loop},
         {"loop_length", number(g.loop_length)},
         {"escape_width", number(g.escape_width)},
         {"slack", number(g.slack)},
         {"enclosed_pieces", g.enclosed_pieces},
         {"crossed_pieces", g.crossed_pieces},
         {"shrink", g.shrink},
         {"frame_from_normals", g.frame_from_normals},
         {"clearance", number(g.clearance)}};
  if (g.suppressed_by >= 0) j["suppressed_by"] = g.suppressed_by;
  if (!g.accepted) j["reason"] = g.reason;
  return j;
}

json graspRingJson(const grasp::RingSummary& s) {
  return {{"ring", s.ring},
          {"cage", rings::toString(s.cage)},
          {"length", s.length},
          {"escape_width", number(s.escape_width)},
          {"loop_length", number(s.loop_length)},
          {"candidates", s.candidates},
          {"accepted", s.accepted},
          {"alternates_tried", s.alternates_tried},
          {"best_rank", s.best_rank},
          {"summary", s.line}};
}

json resultJson(const PlanReport& r, const PlanConfig& config) {
  json j;
  j["ropecage"] = {{"version", "0.1.0"}, {"format", 1}};
  const bool from_views = !r.views_input.is_null();
  if (from_views) {
    j["input"] = r.views_input;
    j["reconstruction"] = r.reconstruction;
  } else {
    j["input"] = {{"path", r.input_path},
                {"format", r.loaded.format},
                {"file_vertices", r.loaded.input_vertices},
                {"file_polygons", r.loaded.input_polygons},
                {"polygons_triangulated", r.loaded.polygons_triangulated},
                {"welded_vertices", r.loaded.welded_vertices}};
  }
  const auto& v = r.validation;
  j["validation"] = {{"ok", v.ok()},
                     {"summary", v.summary()},
                     {"border_edges", v.border_edges},
                     {"holes", v.holes},
                     {"non_manifold_edges", v.non_manifold_edges},
                     {"non_manifold_vertices", v.non_manifold_vertices},
                     {"degenerate_faces", v.degenerate_faces},
                     {"duplicate_faces", v.duplicate_faces},
                     {"orientation_conflicts", v.orientation_conflicts},
                     {"components", v.components}};
  if (from_views) {
    j["indices"] = "reconstructed";
  } else if (r.repaired) {
    j["indices"] = "repaired";
    j["repair"] = {{"holes_filled", r.repair.holes_filled},
                   {"faces_added", r.repair.faces_added},
                   {"degenerate_faces_removed", r.repair.degenerate_faces_removed},
                   {"duplicate_faces_removed", r.repair.duplicate_faces_removed},
                   {"non_manifold_vertices_split", r.repair.non_manifold_vertices_split},
                   {"borders_stitched", r.repair.borders_stitched},
                   {"components_removed", r.repair.components_removed},
                   {"self_intersecting", r.repair.self_intersecting}};
  } else if (r.loaded.indices_changed) {
    j["indices"] = "welded";
    j["vertex_map"] = r.loaded.vertex_map;
  } else {
    j["indices"] = "input";
  }
  j["up"] = vec(r.plan.up);
  if (config.grasps) j["gripper"] = gripperJson(config.gripper, config.grasp);
  const auto& p = config.planner;
  j["options"] = {{"load", {{"weld", config.load.weld}, {"weld_tolerance", config.load.weld_tolerance}}},
                  {"repair", {{"fill_holes", config.repair.fill_holes},
                              {"fair_holes", config.repair.fair_holes},
                              {"max_hole_edges", config.repair.max_hole_edges},
                              {"keep_largest_component_only", config.repair.keep_largest_component_only}}},{"field", fieldOptionsJson(p.field)},
                  {"rings", {{"isovalues", p.isovalues},
                             {"missed_branches", p.missed_branches},
                             {"merge_tolerance", p.merge_tolerance},
                             {"early_merge", p.early_merge},
                             {"early_sweep", p.early_sweep},
                             {"threads", p.threads},
                             {"progress_faces", p.progress_faces},
                             {"coarse_above_faces", p.coarse.above_faces},
                             {"coarse_faces", p.coarse.faces}}},
                  {"homology", {{"enabled", p.homology.enabled},
                                {"classes_per_genus", p.homology.classes_per_genus},
                                {"loops_per_class", p.homology.loops_per_class},
                                {"max_linking", p.homology.max_linking},
                                {"roots", p.homology.roots},
                                {"roots_per_genus", p.homology.roots_per_genus},
                                {"root_budget", p.homology.root_budget},
                                {"root_spacing", p.homology.root_spacing},
                                {"explore_rows", p.homology.explore_rows},
                                {"push_fraction", p.homology.push_fraction}}},
                  {"stability", {{"enabled", p.stability.enabled},
                                 {"length_tolerance", p.stability.length_tolerance},
                                 {"max_descents", p.stability.max_descents}}},
                  {"stretch", {{"angle_tolerance", p.stretch.angle_tolerance},
                               {"max_rounds", p.stretch.max_rounds},
                               {"bisection_iterations", p.stretch.bisection_iterations},
                               {"collapse_length", p.stretch.collapse_length}}},
                  {"caging", {{"sweep_levels", p.caging.sweep_levels},
                              {"min_escape_margin", p.caging.min_escape_margin}}}};
  json comps = json::array();
  for (size_t i = 0; i < r.plan.components.size(); ++i) {
    const auto& cp = r.plan.components[i];
    json c{{"index", i}, {"status", cp.error.empty() ? "ok" : "error"}};
    if (!cp.error.empty()) {
      c["error"] = cp.error;
      comps.push_back(c);
      continue;
    }
    const auto& m = cp.mesh;
    const auto bb = m.bbox();
    const auto& pl = cp.plan;
    c["mesh"] = {{"vertices", m.numVertices()},
                 {"faces", m.numFaces()},
                 {"edges", m.numEdges()},
                 {"euler_characteristic", m.eulerCharacteristic()},
                 {"genus", m.genus()},
                 {"components", 1},
                 {"reoriented", cp.flipped},
                 {"bbox", {{"min", vec(bb.min)}, {"max", vec(bb.max)}, {"diagonal", bb.diagonal()}}},
                 {"up", vec(r.plan.up)},
                 {"ground_height", pl.field.ground_height}};
    c["field"] = {{"method", pl.field.method},
                  {"min", 0.0},
                  {"max", pl.field.max_value},
                  {"sources", pl.field.sources.size()},
                  {"graph_nodes", pl.field.graph_nodes}};
    json crit = json::array();
    for (const auto& cpnt : pl.flood.points)
      crit.push_back({{"vertex", cp.component.vertex_ids[cpnt.vertex]},
                      {"value", cpnt.value},
                      {"kind", topology::toString(cpnt.kind)},
                      {"t_critical", cpnt.tCritical()}});
    c["critical_points"] = crit;
    const auto& f = pl.flood;
    c["euler_check"] = {{"mesh", f.mesh_euler},     {"ground", f.ground_euler}, {"ground_faces", f.ground_faces},
                        {"minima", f.minima},       {"splits", f.splits},       {"merges", f.merges},
                        {"tails", f.tails},         {"flood", f.flood_euler},   {"final_loops", f.final_loops},
                        {"holds", f.eulerHolds()}};
    c["isovalues"] = pl.isovalues.size();
    c["coarse_faces"] = pl.coarse_faces;
    c["summary"] = {{"initial_rings", pl.initial_rings},
                    {"homology_rings", pl.homology_rings},
                    {"rings", pl.rings.size()},
                    {"collapsed", pl.collapsed},
                    {"merged", pl.merged},
                    {"stopped_early", pl.stopped_early},
                    {"unstable", pl.unstable},
                    {"descended", pl.descended},
                    {"explored", pl.explored},
                    {"low_margin", pl.low_margin},
                    {"alternates", pl.alternates},
                    {"unconverged", pl.unconverged}};
    {
      json cycles = json::array();
      for (const auto& cyc : pl.homology.solidCycles()) {
        json poly = json::array();
        for (const auto& q : cyc) poly.push_back(vec(q));
        cycles.push_back(poly);
      }
      c["homology"] = {{"genus", pl.homology.genus},
                       {"basis_size", 2 * pl.homology.genus},
                       {"root", pl.homology.root < 0 ? -1 : cp.component.vertex_ids[pl.homology.root]},
                       {"solid_cycles", cycles}};
    }
    json rs = json::array();
    for (const auto& ring : pl.rings) rs.push_back(ringJson(ring, cp.component.vertex_ids));
    c["rings"] = rs;
    json t = json::object();
    for (const auto& s : pl.timings.steps) t[s.first] = s.second;
    t["total"] = pl.wall_ms > 0 ? pl.wall_ms : pl.timings.total();  // steps overlap on 2+ threads
    if (cp.grasps_planned) {
      json gs = json::array();
      for (const auto& g : cp.grasps.grasps) gs.push_back(graspJson(g));
      c["grasps"] = gs;
      json gr = json::array();
      for (const auto& s : cp.grasps.rings) gr.push_back(graspRingJson(s));
      c["grasp_rings"] = gr;
      c["grasp_status"] = cp.grasps.status;
      c["grasps_accepted"] = cp.grasps.accepted;
      c["grasps_distinct"] = cp.grasps.distinct;
      json gt = json::object();
      for (const auto& st : cp.grasps.timings.steps) gt[st.first] = st.second;
      c["grasp_timings_ms"] = gt;
      t["grasps"] = cp.grasps.timings.total();
    }
    c["timings_ms"] = t;
    comps.push_back(c);
  }
  j["components"] = comps;
  if (from_views && !r.objects.empty()) {
    // Each object links to the component made of its vertices, with its counts.
    json objs = json::array();
    for (std::size_t k = 0; k < r.objects.size(); ++k) {
      json o = r.objects[k];
      const auto range = k < r.object_vertices.size() ? r.object_vertices[k] : std::pair<int, int>(-1, -1);
      o["component"] = nullptr;
      for (std::size_t i = 0; i < r.plan.components.size() && range.first >= 0; ++i) {
        const auto& ids = r.plan.components[i].component.vertex_ids;
        if (ids.empty() || ids.front() < range.first || ids.front() >= range.second) continue;
        const auto& cp = r.plan.components[i];
        o["component"] = i;
        j["components"][i]["object"] = o["id"];
        o["plan_status"] = cp.error.empty() ? "ok" : "error";
        if (!cp.error.empty()) o["plan_error"] = cp.error;
        o["rings"] = cp.plan.rings.size();
        o["genus"] = cp.error.empty() ? json(cp.mesh.genus()) : json(nullptr);
        if (cp.grasps_planned) {
          o["grasps"] = cp.grasps.grasps.size();
          o["grasps_accepted"] = cp.grasps.accepted;
        }
      }
      objs.push_back(o);
    }
    j["objects"] = objs;
  }
  json t = json::object();
  for (const auto& s : r.timings.steps) t[s.first] = s.second;
  j["timings_ms"] = t;
  return j;
}

json gripperJson(const grasp::GripperModel& gm, const grasp::GraspOptions& options) {
  json dims = json::object();
  for (const auto& [key, value] : gm.hand->parameters()) dims[key] = value;
  return {{"type", gm.type()},
          {"name", gm.name},
          {"dimensions", dims},
          {"reach", gm.hand->reach()},
          {"placement", {{"samples_per_ring", gm.placement.samples_per_ring},
                         {"min_standoff", gm.placement.min_standoff},
                         {"standoff_step", gm.placement.standoff_step},
                         {"max_standoff", gm.placement.max_standoff}}},
          {"approach", {{"max_approach_up_deg", gm.reach.max_approach_up_deg},
                        {"wrist_radius", gm.reach.wrist_radius},
                        {"wrist_length", gm.reach.wrist_length}}},
          {"ranking", {{"nms_distance", gm.ranking.nms_distance}, {"nms_angle_deg", gm.ranking.nms_angle_deg}}},
          {"options", {{"collision_checker", options.collision_checker}, {"sweep_levels", options.sweep_levels}}}};
}

}  // namespace ropecage::plan
