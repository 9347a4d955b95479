#include <spdlog/spdlog.h>

#include "ropecage/pipeline/stages.hpp"
#include "ropecage/plan/plan.hpp"
#include "ropecage/transport/convert.hpp"

namespace ropecage::pipeline {

GraspStage::GraspStage(transport::Transport& t, Channels channels, plan::PlanConfig config)
    : StageBase(t, std::move(channels), "rc-grasp"), config_(std::move(config)) {
  grasp::validateGripper(config_.gripper);
  grasp::validateOptions(config_.grasp);
  transport::subscribe<ropecage::ring_set_t>(
      t_, ch_.rings, [this](const ropecage::ring_set_t& m, const transport::RawMessage&) { onRings(m); },
      [this](const std::string& e, const transport::RawMessage&) { undecodable(e); }, /*check_values=*/false);
}

void GraspStage::onRings(const ropecage::ring_set_t& msg) {
  guarded(msg.header, [&] {
    core::Stopwatch sw;
    core::TriangleSoup soup;
    plan::MeshPlan plan = transport::meshPlanFromMessage(msg, &soup);
    transport::requireValid(msg);  // what the conversion does not look at (wire.hpp)
    plan::planGraspsOnRings(plan, soup, config_);
    ropecage::grasp_set_t out = transport::toGraspSetMessage(msg.header, plan);
    out.object_id = msg.mesh.object_id;  // results stay attributable to their object
    transport::publish(t_, ch_.grasps, out);
    spdlog::info("seq {}: {} ({} candidates) in {:.1f} ms", msg.header.seq, out.status, out.num_grasps, sw.elapsedMs());
    return out.status;
  }, msg.mesh.object_id, msg.mesh.num_objects);
}

}  // namespace ropecage::pipeline
