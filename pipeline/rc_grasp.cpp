// rc-grasp — LCM stage: ring_set_t on the rings channel in, grasp_set_t on the
// grasps channel out, a stage_status_t for every input. Runs until SIGINT/SIGTERM.
#include "ropecage/pipeline/stage_main.hpp"
#include "ropecage/pipeline/stages.hpp"

using namespace ropecage;

namespace {
plan::PlanConfig configFor(const pipeline::PipelineConfig& pc) {
  plan::PlanConfig c = pc.rings_config.empty() ? plan::PlanConfig{} : plan::loadPlanConfig(pc.rings_config);
  if (!pc.gripper.empty()) c.gripper = grasp::loadGripper(pc.gripper);
  return c;
}

struct Running final : pipeline::RunningStage {
  Running(transport::Transport& t, const pipeline::PipelineConfig& pc)
      : rings(pc.channels.rings), stage(t, pc.channels, configFor(pc)) {}
  int handled() const override { return stage.handled(); }
  pipeline::StageBase& base() override { return stage; }
  std::string listeningOn() const override { return rings; }
  std::string rings;
  pipeline::GraspStage stage;
};
}  // namespace

int main(int argc, char** argv) {
  return pipeline::stageMain(argc, argv, "rc-grasp",
                             "caging grasps (Algorithm 1, FCL) as an LCM stage (ring_set_t -> grasp_set_t + stage_status_t)",
                             [](transport::Transport& t, const pipeline::PipelineConfig& pc) {
                               return std::make_unique<Running>(t, pc);
                             });
}
