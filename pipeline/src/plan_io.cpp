#include "ropecage/pipeline/plan_io.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include <spdlog/spdlog.h>
#include <yaml-cpp/yaml.h>

#include "ropecage/core/yaml.hpp"

namespace ropecage::pipeline {

using core::InputError;
using core::Vec3;
using nlohmann::json;

namespace {

using Section = core::YamlSection;

json vec(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

/// JSON number, or null for inf/NaN (JSON has neither).
json num(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

}  // namespace

PlanConfig loadPlanConfig(const std::string& path) {
  const YAML::Node root = core::loadYamlFile(path);
  PlanConfig c;
  if (!root || root.IsNull()) return c;
  if (!root.IsMap()) throw InputError("config: '" + path + "' must be a mapping of sections");
  const std::set<std::string> sections{"load", "repair", "field", "rings", "stretch", "caging"};
  for (const auto& kv : root) {
    const std::string k = kv.first.as<std::string>();
    if (!sections.count(k))
      throw InputError("config: unknown section '" + k + "' (known: caging, field, load, repair, rings, stretch)");
  }
  Section load(root, "load");
  load.get("weld", c.load.weld);
  load.get("weld_tolerance", c.load.weld_tolerance);
  load.finish();
  Section repair(root, "repair");
  repair.get("fill_holes", c.repair.fill_holes);
  repair.get("fair_holes", c.repair.fair_holes);
  repair.get("max_hole_edges", c.repair.max_hole_edges);
  repair.get("keep_largest_component_only", c.repair.keep_largest_component_only);
  repair.finish();
  auto& p = c.planner;
  Section field(root, "field");
  field.get("method", p.field.method);
  field.get("steiner_points", p.field.steiner_points);
  field.get("ground_tolerance", p.field.ground_tolerance);
  field.finish();
  Section rings(root, "rings");
  rings.get("isovalues", p.isovalues);
  rings.get("missed_branches", p.missed_branches);
  rings.get("merge_tolerance", p.merge_tolerance);
  rings.get("early_merge", p.early_merge);
  rings.finish();
  Section stretch(root, "stretch");
  stretch.get("angle_tolerance", p.stretch.angle_tolerance);
  stretch.get("max_rounds", p.stretch.max_rounds);
  stretch.get("bisection_iterations", p.stretch.bisection_iterations);
  stretch.get("collapse_length", p.stretch.collapse_length);
  stretch.finish();
  Section caging(root, "caging");
  caging.get("sweep_levels", p.caging.sweep_levels);
  caging.finish();
  if (!(c.load.weld_tolerance >= 0)) throw InputError("config: 'load.weld_tolerance' must be >= 0");
  if (c.repair.max_hole_edges < 3) throw InputError("config: 'repair.max_hole_edges' must be >= 3");
  rings::validateOptions(p);
  topology::fieldSolvers().create(p.field.method);  // unknown method: InputError with the known names
  return c;
}

Vec3 parseUp(const std::string& text) {
  static const std::map<std::string, Vec3> axes{{"x", Vec3::UnitX()},  {"y", Vec3::UnitY()},  {"z", Vec3::UnitZ()},
                                                {"-x", -Vec3::UnitX()}, {"-y", -Vec3::UnitY()}, {"-z", -Vec3::UnitZ()},
                                                {"+x", Vec3::UnitX()},  {"+y", Vec3::UnitY()},  {"+z", Vec3::UnitZ()}};
  const auto it = axes.find(text);
  if (it != axes.end()) return it->second;
  Vec3 v;
  char c1 = 0, c2 = 0;
  std::istringstream in(text);
  if (in >> v.x() >> c1 >> v.y() >> c2 >> v.z() && c1 == ',' && c2 == ',' && (in >> std::ws).eof() && v.allFinite() &&
      v.norm() > 0)
    return v.normalized();
  throw InputError("--up must be one of x, y, z, -x, -y, -z or a non-zero vector 'a,b,c' (got '" + text + "')");
}

PlanReport planMeshFile(const std::string& path, const Vec3& up, bool repair, const PlanConfig& config) {
  PlanReport r;
  r.input_path = path;
  r.up = up.normalized();
  core::Stopwatch sw;
  r.loaded = core::loadMesh(path, config.load);
  r.timings.add("load", sw.elapsedMs());
  spdlog::info("loaded {}: {} vertices, {} triangles ({} welded)", path, r.loaded.soup.points.size(),
               r.loaded.soup.triangles.size(), r.loaded.welded_vertices);
  sw.reset();
  r.validation = core::validate(r.loaded.soup);
  r.timings.add("validate", sw.elapsedMs());
  r.planned = r.loaded.soup;
  if (!r.validation.ok()) {
    if (!repair)
      throw InputError(path + ": not a closed, orientable 2-manifold: " + r.validation.summary() +
                       " (pass --repair to fix it with CGAL Polygon Mesh Processing)");
    spdlog::info("repairing: {}", r.validation.summary());
    sw.reset();
    r.planned = core::repairMesh(r.loaded.soup, config.repair, &r.repair);
    r.repaired = true;
    r.timings.add("repair", sw.elapsedMs());
    spdlog::info("repaired in {:.0f} ms: {} holes filled, {} faces added", r.timings.steps.back().second,
                 r.repair.holes_filled, r.repair.faces_added);
  }
  planComponents(r, config);
  return r;
}

PlanReport planViewFiles(const std::vector<std::string>& paths, const std::string& views_yaml, const Vec3& up,
                         const PlanConfig& config) {
  core::Stopwatch sw;
  const std::vector<cloud::View> views = cloud::loadViews(paths, views_yaml);
  const double load_ms = sw.elapsedMs();
  PlanReport r = planViews(views, paths, up, config);
  r.timings.steps.insert(r.timings.steps.begin(), {"load", load_ms});
  return r;
}

PlanReport planViews(const std::vector<cloud::View>& views, const std::vector<std::string>& names, const Vec3& up,
                     const PlanConfig& config) {
  PlanReport r;
  r.from_views = true;
  r.view_paths = names;
  r.input_path = names.empty() ? "" : names.front();
  core::Stopwatch sw;
  reconstruct::ReconstructOptions ro = config.reconstruct;
  ro.cloud.up = up.normalized();  // used when no support plane is found
  sw.reset();
  r.reconstruction = reconstruct::reconstructFromViews(views, ro);
  r.timings.add("reconstruct", sw.elapsedMs());
  if (!r.reconstruction.ok) throw InputError("reconstruction failed: " + r.reconstruction.error);
  spdlog::info("reconstructed {} view(s) with {}: {} ({} faces) in {:.0f} ms", views.size(), r.reconstruction.backend,
               r.reconstruction.status, r.reconstruction.mesh.triangles.size(), r.timings.steps.back().second);
  r.up = r.reconstruction.up;
  r.planned = r.reconstruction.mesh;
  r.loaded.soup = r.planned;
  r.loaded.format = "views";
  sw.reset();
  r.validation = core::validate(r.planned);
  r.timings.add("validate", sw.elapsedMs());
  if (!r.validation.ok())  // the reconstruction promises a valid mesh: anything else is a bug
    throw std::logic_error("reconstruction returned an invalid mesh: " + r.validation.summary());
  planComponents(r, config);
  return r;
}

void planComponents(PlanReport& r, const PlanConfig& config) {
  core::Stopwatch sw;
  auto comps = core::splitComponents(r.planned);
  if (comps.size() > 1) spdlog::info("{} connected components: each is planned on its own", comps.size());
  for (size_t i = 0; i < comps.size(); ++i) {
    ComponentPlan cp;
    cp.component = std::move(comps[i]);
    try {
      cp.flipped = core::orientOutward(cp.component.soup);
      cp.mesh = core::SurfaceMesh(cp.component.soup.points, cp.component.soup.triangles);
      sw.reset();
      cp.plan = rings::planRings(cp.mesh, r.up, config.planner);
      spdlog::info("component {}: {} faces, genus {}: {} rings from {} initial ({} collapsed, {} merged) in {:.1f} ms",
                   i, cp.mesh.numFaces(), cp.mesh.genus(), cp.plan.rings.size(), cp.plan.initial_rings,
                   cp.plan.collapsed, cp.plan.merged, sw.elapsedMs());
      if (config.grasps) {
        sw.reset();
        // The table: the support plane found in the clouds, else the mesh's lowest point.
        const double ground = r.from_views ? r.reconstruction.ground_height : cp.plan.field.ground_height;
        cp.grasps = grasp::planGrasps(cp.mesh, cp.plan.rings, r.up, ground, config.gripper, config.grasp);
        spdlog::info("component {}: grasps: {} ({} candidates) in {:.1f} ms", i, cp.grasps.status,
                     cp.grasps.grasps.size(), sw.elapsedMs());
      }
      if (!cp.plan.flood.eulerHolds())
        spdlog::warn("component {}: Euler's relation does not hold ({} vs {})", i, cp.plan.flood.flood_euler,
                     cp.plan.flood.mesh_euler);
    } catch (const InputError& e) {
      cp.error = e.what();
      spdlog::error("component {}: {}", i, cp.error);
    }
    r.components.push_back(std::move(cp));
  }
}

namespace {

json ringJson(const ComponentPlan& cp, const rings::PlannedRing& ring) {
  const auto& gid = cp.component.vertex_ids;  // local -> planned-mesh index
  json pts = json::array(), on = json::array(), normals = json::array();
  for (size_t i = 0; i < ring.points.size(); ++i) {
    const auto& p = ring.points[i];
    pts.push_back(vec(p.position));
    normals.push_back(vec(ring.normals[i]));
    if (p.onVertex())
      on.push_back({{"vertex", gid[p.vertex]}});
    else
      on.push_back({{"edge", {gid[p.a], gid[p.b]}}, {"t", p.t}});
  }
  const auto& c = ring.caging;
  json j{{"points", pts},
         {"on", on},
         {"normals", normals},
         {"length", ring.length},
         {"initial_length", ring.initial_length},
         {"isovalue", ring.isovalue},
         {"merged_isovalues", ring.merged_isovalues},
         {"separating", c.simple ? json(c.separating) : json(nullptr)},
         {"simple", c.simple},
         {"converged", ring.converged},
         {"residual",
          {{"max", num(ring.certificate.residual())},
           {"edge", ring.certificate.edge_residual},
           {"vertex", ring.certificate.vertex_residual},
           {"min_vertex_angle", num(ring.certificate.min_vertex_angle)},
           {"vertex_points", ring.certificate.vertex_points}}},
         {"rounds", ring.rounds},
         {"pushes", ring.pushes}};
  if (!c.simple) {
    j["escape_margin"] = nullptr;
    j["cage"] = "unknown";
  } else if (!c.separating) {
    j["escape_margin"] = nullptr;
    j["cage"] = "topological";
  } else {
    j["cage"] = "length";
    j["escape_margin"] = num(c.escape_margin);
    j["margin_method"] = c.method;
    json sides = json::array();
    for (const auto& s : c.sides)
      sides.push_back({{"toward_ground", s.touches_ground}, {"faces", s.faces}, {"width", s.width}, {"margin", s.margin}});
    j["sides"] = sides;
  }
  return j;
}

json graspJson(const grasp::Grasp& g) {
  json rot = json::array();
  for (int r = 0; r < 3; ++r) rot.push_back({g.rotation(r, 0), g.rotation(r, 1), g.rotation(r, 2)});
  json loop = json::array();
  for (const Vec3& p : g.hand_loop) loop.push_back(vec(p));
  json j{{"ring", g.ring},
         {"sample", g.sample},
         {"cage", rings::toString(g.cage)},
         {"rank", g.rank},
         {"score", g.score},
         {"accepted", g.accepted},
         {"position", vec(g.position)},
         {"rotation", rot},
         {"quaternion", {g.quaternion.x(), g.quaternion.y(), g.quaternion.z(), g.quaternion.w()}},
         {"fingertips", {vec(g.fingertips[0]), vec(g.fingertips[1])}},
         {"approach", vec(g.approach)},
         {"approach_up_deg", num(g.approach_up_deg)},
         {"ring_point", vec(g.ring_point)},
         {"ring_depth", num(g.ring_depth)},
         {"standoff", num(g.standoff)},
         {"tip_depth", num(g.tip_depth)},
         {"hand_loop", loop},
         {"loop_length", num(g.loop_length)},
         {"escape_width", num(g.escape_width)},
         {"slack", num(g.slack)},
         {"enclosed_pieces", g.enclosed_pieces},
         {"crossed_pieces", g.crossed_pieces},
         {"shrink", g.shrink},
         {"frame_from_normals", g.frame_from_normals},
         {"clearance", num(g.clearance)}};
  if (g.suppressed_by >= 0) j["suppressed_by"] = g.suppressed_by;
  if (!g.accepted) j["reason"] = g.reason;
  return j;
}

json graspRingJson(const grasp::RingSummary& s) {
  return {{"ring", s.ring},
          {"cage", rings::toString(s.cage)},
          {"length", s.length},
          {"escape_width", num(s.escape_width)},
          {"loop_length", num(s.loop_length)},
          {"candidates", s.candidates},
          {"accepted", s.accepted},
          {"best_rank", s.best_rank},
          {"summary", s.line}};
}

}  // namespace

json toJson(const PlanReport& r, const PlanConfig& config) {
  json j;
  j["ropecage"] = {{"version", "0.1.0"}, {"format", 1}};
  if (r.from_views) {
    const auto& rc = r.reconstruction;
    const auto& q = rc.quality;
    j["input"] = {{"views", r.view_paths}, {"format", "views"}};
    j["reconstruction"] = {{"backend", rc.backend},
                           {"status", rc.status},
                           {"up", vec(rc.up)},
                           {"ground_height", rc.ground_height},
                           {"plane_found", rc.plane_found},
                           {"vertices", q.vertices},
                           {"faces", q.faces},
                           {"genus", q.genus},
                           {"holes_filled", q.holes_filled},
                           {"faces_added", q.faces_added},
                           {"components_removed", q.components_removed},
                           {"wrapped", q.wrapped},
                           {"wrap_reason", q.wrap_reason},
                           {"point_spacing", q.point_spacing}};
    json t = json::object();
    for (const auto& st : rc.timings.steps) t[st.first] = st.second;
    j["reconstruction"]["timings_ms"] = t;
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
  if (r.from_views) {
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
  j["up"] = vec(r.up);
  if (config.grasps) {
    const auto& gm = config.gripper;
    json dims = json::object();
    for (const auto& [key, value] : gm.hand->parameters()) dims[key] = value;
    j["gripper"] = {{"type", gm.type()},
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
                    {"ranking", {{"nms_distance", gm.ranking.nms_distance},
                                 {"nms_angle_deg", gm.ranking.nms_angle_deg}}},
                    {"options", {{"collision_checker", config.grasp.collision_checker},
                                 {"sweep_levels", config.grasp.sweep_levels}}}};
  }
  const auto& p = config.planner;
  j["options"] = {{"load", {{"weld", config.load.weld}, {"weld_tolerance", config.load.weld_tolerance}}},
                  {"repair", {{"fill_holes", config.repair.fill_holes},
                              {"fair_holes", config.repair.fair_holes},
                              {"max_hole_edges", config.repair.max_hole_edges},
                              {"keep_largest_component_only", config.repair.keep_largest_component_only}}},{"field", {{"method", p.field.method},
                             {"steiner_points", p.field.steiner_points},
                             {"ground_tolerance", p.field.ground_tolerance}}},
                  {"rings", {{"isovalues", p.isovalues},
                             {"missed_branches", p.missed_branches},
                             {"merge_tolerance", p.merge_tolerance},
                             {"early_merge", p.early_merge}}},
                  {"stretch", {{"angle_tolerance", p.stretch.angle_tolerance},
                               {"max_rounds", p.stretch.max_rounds},
                               {"bisection_iterations", p.stretch.bisection_iterations},
                               {"collapse_length", p.stretch.collapse_length}}},
                  {"caging", {{"sweep_levels", p.caging.sweep_levels}}}};
  json comps = json::array();
  for (size_t i = 0; i < r.components.size(); ++i) {
    const auto& cp = r.components[i];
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
                 {"up", vec(r.up)},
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
    c["summary"] = {{"initial_rings", pl.initial_rings},
                    {"rings", pl.rings.size()},
                    {"collapsed", pl.collapsed},
                    {"merged", pl.merged},
                    {"unconverged", pl.unconverged}};
    json rs = json::array();
    for (const auto& ring : pl.rings) rs.push_back(ringJson(cp, ring));
    c["rings"] = rs;
    json t = json::object();
    for (const auto& s : pl.timings.steps) t[s.first] = s.second;
    t["total"] = pl.timings.total();
    if (config.grasps) {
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
  json t = json::object();
  for (const auto& s : r.timings.steps) t[s.first] = s.second;
  j["timings_ms"] = t;
  return j;
}

void writeRingsPly(const std::string& path, const PlanReport& r) {
  size_t nv = 0, ne = 0;
  for (const auto& cp : r.components)
    for (const auto& ring : cp.plan.rings) {
      nv += ring.points.size();
      ne += ring.points.size();
    }
  std::ofstream out(path);
  if (!out) throw InputError(path + ": cannot open the file for writing");
  out << "ply\nformat ascii 1.0\ncomment ropecage rings: green = non-separating (topological cage), orange = "
         "separating, grey = not simple\nelement vertex "
      << nv << "\nproperty double x\nproperty double y\nproperty double z\nproperty uchar red\nproperty uchar "
               "green\nproperty uchar blue\nproperty int ring\nelement edge "
      << ne << "\nproperty int vertex1\nproperty int vertex2\nend_header\n";
  out.precision(17);
  int ring_id = 0;
  for (const auto& cp : r.components)
    for (const auto& ring : cp.plan.rings) {
      const bool simple = ring.caging.simple;
      const bool topo = simple && !ring.caging.separating;
      for (const auto& p : ring.points)
        out << p.position.x() << ' ' << p.position.y() << ' ' << p.position.z() << ' ' << (!simple ? "128 128 128" : topo ? "40 200 60" : "255 140 0")
            << ' ' << ring_id << '\n';
      ++ring_id;
    }
  size_t base = 0;
  for (const auto& cp : r.components)
    for (const auto& ring : cp.plan.rings) {
      const size_t n = ring.points.size();
      for (size_t i = 0; i < n; ++i) out << base + i << ' ' << base + (i + 1) % n << '\n';
      base += n;
    }
  if (!out) throw InputError(path + ": write failed");
}

}  // namespace ropecage::pipeline

namespace ropecage::pipeline {

void writeGraspsPly(const std::string& path, const PlanReport& r) {
  // Per candidate: its hand loop (a closed polyline) and the approach line
  // from the hand position p_g to the ring point p_r.
  size_t nv = 0, ne = 0;
  for (const auto& cp : r.components)
    for (const auto& g : cp.grasps.grasps) {
      nv += g.hand_loop.size() + 2;
      ne += g.hand_loop.size() + 1;
    }
  std::ofstream out(path);
  if (!out) throw InputError(path + ": cannot open the file for writing");
  out << "ply\nformat ascii 1.0\ncomment ropecage grasps: per candidate its closed hand loop and the approach line "
         "p_g -> p_r; green = accepted and distinct, yellow = accepted but suppressed, red = rejected\nelement vertex "
      << nv << "\nproperty double x\nproperty double y\nproperty double z\nproperty uchar red\nproperty uchar "
               "green\nproperty uchar blue\nproperty int grasp\nelement edge "
      << ne << "\nproperty int vertex1\nproperty int vertex2\nend_header\n";
  out.precision(17);
  int id = 0;
  for (const auto& cp : r.components)
    for (const auto& g : cp.grasps.grasps) {
      const char* c = g.rank >= 0 ? " 40 200 60 " : g.accepted ? " 230 200 40 " : " 220 40 40 ";
      for (const Vec3& p : g.hand_loop) out << p.x() << ' ' << p.y() << ' ' << p.z() << c << id << '\n';
      for (const Vec3& p : {g.position, g.ring_point}) out << p.x() << ' ' << p.y() << ' ' << p.z() << c << id << '\n';
      ++id;
    }
  size_t base = 0;
  for (const auto& cp : r.components)
    for (const auto& g : cp.grasps.grasps) {
      const size_t n = g.hand_loop.size();
      for (size_t i = 0; i < n; ++i) out << base + i << ' ' << base + (i + 1) % n << '\n';
      out << base + n << ' ' << base + n + 1 << '\n';
      base += n + 2;
    }
  if (!out) throw InputError(path + ": write failed");
}

}  // namespace ropecage::pipeline
