#include <spdlog/spdlog.h>

#include "ropecage/pipeline/stages.hpp"
#include "ropecage/plan/plan.hpp"
#include "ropecage/transport/convert.hpp"

namespace ropecage::pipeline {

RingsStage::RingsStage(transport::Transport& t, Channels channels, plan::PlanConfig config)
    : StageBase(t, std::move(channels), "rc-rings"), config_(std::move(config)) {
  rings::validateOptions(config_.planner);
  rings::startPlannerThreads(config_.planner.threads);  // now, not inside the first plan (planner.hpp)
  transport::subscribe<ropecage::mesh_t>(
      t_, ch_.mesh, [this](const ropecage::mesh_t& m, const transport::RawMessage&) { onMesh(m); },
      [this](const std::string& e, const transport::RawMessage&) { undecodable(e); }, /*check_values=*/false);
}

void RingsStage::onMesh(const ropecage::mesh_t& msg) {
  guarded(msg.header, [&] {
    core::Stopwatch sw;
    const transport::MeshInput in = transport::fromMeshMessage(msg);
    transport::requireValid(msg);  // what the conversion does not look at (wire.hpp)
    const core::ValidationReport v = core::validate(in.soup);
    if (!v.ok()) throw core::InputError("mesh is not a closed, orientable 2-manifold: " + v.summary());
    const plan::MeshPlan plan = plan::planRingsOnMesh(in.soup, in.up, in.ground_height, config_);
    transport::publish(t_, ch_.rings, transport::toRingSetMessage(msg.header, msg, plan));
    spdlog::info("seq {}: {} rings on {} component(s) ({} faces) in {:.1f} ms", msg.header.seq, plan.rings(),
                 plan.components.size(), in.soup.triangles.size(), sw.elapsedMs());
    return plan.failed() ? std::to_string(plan.failed()) + " component(s) failed" : std::string();
  }, msg.object_id, msg.num_objects);
}

}  // namespace ropecage::pipeline
