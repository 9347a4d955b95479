// The views front end of rc-plan: views (files or an LCM log) → a closed
// mesh and result.json's reconstruction block, as the in-tree plugin
// ropecage_views_frontend.so: the one place rc-plan touches PCL, Open3D,
// OpenCV and LCM, loaded only when views are given.
#include <spdlog/spdlog.h>

#include "ropecage/core/plugin.hpp"
#include "ropecage/plan/views.hpp"
#include "ropecage/reconstruct/reconstruct.hpp"
#include "ropecage/sensing/backproject.hpp"
#include "ropecage/sensing/views.hpp"
#include "ropecage/transport/log.hpp"

namespace ropecage::plan {

using nlohmann::json;

namespace {

json vec(const core::Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

json reconstructionJson(const reconstruct::ReconstructionResult& rc) {
  const auto& q = rc.quality;
  json j{{"backend", rc.backend},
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
         {"alpha", q.alpha},
         {"offset", q.offset},
         {"mirrored", q.mirrored},
         {"mirrored_points", q.mirrored_points},
         {"octree_depth", q.octree_depth},
         {"point_spacing", q.point_spacing}};
  json t = json::object();
  for (const auto& st : rc.timings.steps) t[st.first] = st.second;
  j["timings_ms"] = t;
  return j;
}

}  // namespace

class Reconstruction final : public ViewsFrontEnd {
 public:
  explicit Reconstruction(const YAML::Node& options) { core::OptionReader(options).finish(); }
  ReconstructedViews reconstruct(const ViewsInput& in) const override;
};

namespace {

/// result.json's scene block: the plane, its candidates, the workspace, rejected clusters.
json sceneJson(const sensing::CloudResult& c) {
  json cands = json::array();
  for (const auto& pc : c.plane_candidates)
    cands.push_back({{"plane", {pc.plane[0], pc.plane[1], pc.plane[2], pc.plane[3]}},
                     {"inliers", pc.inliers},
                     {"object_points", pc.object_points},
                     {"below_fraction", pc.below_fraction},
                     {"verdict", pc.verdict}});
  json rejected = json::array();
  for (const auto& rc : c.rejected)
    rejected.push_back({{"points", rc.points}, {"extent", rc.extent}, {"centroid", vec(rc.centroid)}, {"reason", rc.reason}});
  json filters = json::array();
  for (const auto& f : c.filters) filters.push_back({{"step", f.step}, {"in", f.in}, {"out", f.out}});
  json t = json::object();
  for (const auto& st : c.timings.steps) t[st.first] = st.second;
  return {{"status", c.status},
          {"plane_found", c.plane_found},
          {"plane", {c.plane[0], c.plane[1], c.plane[2], c.plane[3]}},
          {"plane_inliers", c.plane_inliers},
          {"plane_candidates", cands},
          {"workspace_points", c.workspace_points},
          {"objects", c.objects.size()},
          {"rejected_clusters", rejected},
          {"filters", filters},
          {"timings_ms", t}};
}

/// Ids selected by `which` ("all", "nearest", or an id).
std::vector<int> selectObjects(const sensing::CloudResult& c, const std::string& which) {
  const int n = static_cast<int>(c.objects.size());
  std::vector<int> ids;
  if (which == "all") {
    for (int k = 0; k < n; ++k) ids.push_back(k);
  } else if (which == "nearest") {
    int best = 0;
    for (int k = 1; k < n; ++k)
      if (c.objects[k].range < c.objects[best].range) best = k;
    ids.push_back(best);
  } else {
    std::size_t used = 0;
    int id = -1;
    try {
      id = std::stoi(which, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != which.size() || id < 0)
      throw core::InputError("--object: expected all, nearest or an object id >= 0 (got '" + which + "')");
    if (id >= n)
      throw core::InputError("--object " + which + ": the scene has " + std::to_string(n) + " object(s) (ids 0.." +
                             std::to_string(n - 1) + ")");
    ids.push_back(id);
  }
  return ids;
}

}  // namespace

ReconstructedViews Reconstruction::reconstruct(const ViewsInput& in) const {
  ReconstructedViews out;
  core::Stopwatch sw;
  std::vector<sensing::View> views;
  std::vector<std::string> names;
  if (!in.lcm_log.empty()) {
    views = transport::viewsFromLog(
        in.lcm_log, [](const sensing::DepthFrame& f, const std::string& what) { return sensing::backProject(f, what); },
        &names);
  } else {
    views = sensing::loadViews(in.files, in.views_yaml);
    names = in.files;
  }
  out.timings.add("load", sw.elapsedMs());
  reconstruct::ReconstructOptions o =
      in.reconstruct_config.empty() ? reconstruct::ReconstructOptions{} : reconstruct::loadReconstructOptions(in.reconstruct_config);
  if (in.up_given) {
    o.cloud.up = in.up.normalized();
    o.cloud.up_given = true;
  }
  sw.reset();
  // The cloud step once; then only the selected objects are reconstructed.
  sensing::CloudResult cloud = sensing::processViews(views, o.cloud);
  const double cloud_ms = sw.elapsedMs();
  if (!cloud.ok) throw core::InputError("reconstruction failed: " + cloud.status);
  const std::vector<int> ids = selectObjects(cloud, in.object);
  reconstruct::SceneReconstruction scene = reconstruct::reconstructObjects(std::move(cloud), o, ids);
  scene.timings.steps.insert(scene.timings.steps.begin(), {"cloud", cloud_ms});
  out.timings.add("reconstruct", sw.elapsedMs());
  const sensing::CloudResult& c = scene.cloud;
  std::vector<char> selected(c.objects.size(), 0);
  for (int id : ids) selected[id] = 1;
  std::string failures;
  for (std::size_t k = 0; k < c.objects.size(); ++k) {
    const sensing::ObjectCloud& oc = c.objects[k];
    const reconstruct::ReconstructionResult& rc = scene.objects[k];
    ReconstructedObject obj;
    obj.id = static_cast<int>(k);
    obj.ok = rc.ok;
    obj.selected = selected[k] != 0;
    obj.points = oc.points;
    obj.entry = {{"id", obj.id},
                 {"selected", obj.selected},
                 {"cluster_points", oc.cluster_points},
                 {"points_with_normals", oc.points.size()},
                 {"centroid", vec(oc.centroid)},
                 {"bbox", {{"min", vec(oc.bbox_min)}, {"max", vec(oc.bbox_max)}, {"diagonal", (oc.bbox_max - oc.bbox_min).norm()}}},
                 {"range", oc.range},
                 {"point_spacing", oc.mean_spacing},
                 {"filled_points", oc.filled_points},
                 {"see_through_holes", oc.see_through_holes},
                 {"status", rc.ok ? "ok" : "error"}};
    if (!obj.selected) {
      obj.entry["status"] = "not selected";
    } else if (rc.ok) {
      obj.entry["reconstruction"] = reconstructionJson(rc);
      obj.mesh = rc.mesh;
    } else {
      obj.entry["error"] = rc.error;
      if (obj.selected) failures += (failures.empty() ? "" : "; ") + ("object " + std::to_string(k) + ": " + rc.error);
    }
    spdlog::info("object {}: {} points, {:.1f} cm diagonal at {:.2f} m: {}", k, oc.cluster_points,
                 100 * (oc.bbox_max - oc.bbox_min).norm(), oc.range, rc.ok ? rc.status : rc.error);
    obj.ok = obj.ok && obj.selected;
    if (obj.selected && rc.ok) {
      obj.vertex_begin = static_cast<int>(out.mesh.points.size());
      const int off = obj.vertex_begin;
      out.mesh.points.insert(out.mesh.points.end(), rc.mesh.points.begin(), rc.mesh.points.end());
      for (auto t : rc.mesh.triangles) out.mesh.triangles.push_back({t[0] + off, t[1] + off, t[2] + off});
      obj.vertex_end = static_cast<int>(out.mesh.points.size());
      out.input_points.insert(out.input_points.end(), oc.points.begin(), oc.points.end());
    }
    out.objects.push_back(std::move(obj));
  }
  if (out.mesh.triangles.empty())
    throw core::InputError("reconstruction failed: " + (failures.empty() ? std::string("no object selected") : failures));
  spdlog::info("reconstructed {} view(s) with {}: {} object(s), {} selected, {} planned ({} faces) in {:.0f} ms",
               views.size(), o.backend, c.objects.size(), ids.size(), scene.succeeded(), out.mesh.triangles.size(),
               out.timings.steps.back().second);
  out.up = c.up;
  out.ground_height = c.ground_height;
  out.input = {{"views", names}, {"format", "views"}, {"object", in.object}};
  // The scene and, for the first planned object, the single-object block of earlier versions.
  int first = -1;
  for (const auto& obj : out.objects)
    if (obj.vertex_begin >= 0 && first < 0) first = obj.id;
  out.reconstruction = reconstructionJson(scene.objects[first]);
  out.reconstruction["scene"] = sceneJson(c);
  out.reconstruction["up"] = vec(c.up);
  out.reconstruction["ground_height"] = c.ground_height;
  json t = json::object();
  for (const auto& st : scene.timings.steps) t[st.first] = st.second;
  out.reconstruction["scene_timings_ms"] = t;
  return out;
}

}  // namespace ropecage::plan

ROPECAGE_PLUGIN(registrar) {
  registrar.add(ropecage::plan::viewsFrontEnds(), "reconstruct",
                [](const YAML::Node& o) { return std::make_unique<ropecage::plan::Reconstruction>(o); });
}
