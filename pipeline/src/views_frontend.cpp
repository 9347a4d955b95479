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
  o.cloud.up = in.up.normalized();  // used when no support plane is found
  sw.reset();
  const reconstruct::ReconstructionResult rc = reconstruct::reconstructFromViews(views, o);
  out.timings.add("reconstruct", sw.elapsedMs());
  if (!rc.ok) throw core::InputError("reconstruction failed: " + rc.error);
  spdlog::info("reconstructed {} view(s) with {}: {} ({} faces) in {:.0f} ms", views.size(), rc.backend, rc.status,
               rc.mesh.triangles.size(), out.timings.steps.back().second);
  out.mesh = rc.mesh;
  out.up = rc.up;
  out.ground_height = rc.ground_height;
  out.input = {{"views", names}, {"format", "views"}};
  out.reconstruction = reconstructionJson(rc);
  out.input_points = rc.cloud.points;
  return out;
}

}  // namespace ropecage::plan

ROPECAGE_PLUGIN(registrar) {
  registrar.add(ropecage::plan::viewsFrontEnds(), "reconstruct",
                [](const YAML::Node& o) { return std::make_unique<ropecage::plan::Reconstruction>(o); });
}
