// rc-rings — LCM stage: mesh_t on the mesh channel in, ring_set_t on the
// rings channel out, a stage_status_t for every input. Runs until SIGINT/SIGTERM.
#include "ropecage/pipeline/stage_main.hpp"
#include "ropecage/pipeline/stages.hpp"

using namespace ropecage;

namespace {
struct Running final : pipeline::RunningStage {
  Running(transport::Transport& t, const pipeline::PipelineConfig& pc)
      : mesh(pc.channels.mesh),
        stage(t, pc.channels, pc.rings_config.empty() ? plan::PlanConfig{} : plan::loadPlanConfig(pc.rings_config)) {}
  int handled() const override { return stage.handled(); }
  pipeline::StageBase& base() override { return stage; }
  std::string listeningOn() const override { return mesh; }
  std::string mesh;
  pipeline::RingsStage stage;
};
}  // namespace

int main(int argc, char** argv) {
  return pipeline::stageMain(argc, argv, "rc-rings", "the ring planner as an LCM stage (mesh_t -> ring_set_t + stage_status_t)",
                             [](transport::Transport& t, const pipeline::PipelineConfig& pc) {
                               return std::make_unique<Running>(t, pc);
                             });
}
