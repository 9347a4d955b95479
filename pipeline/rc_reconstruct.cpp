// rc-reconstruct — LCM stage: point_cloud_t (cloud channel) or depth_frame_t
// (depth channel) views in, mesh_t on the mesh channel out, a
// stage_status_t for every input. Runs until SIGINT/SIGTERM.
#include "ropecage/pipeline/reconstruct_stage.hpp"
#include "ropecage/pipeline/stage_main.hpp"

using namespace ropecage;

namespace {
reconstruct::ReconstructOptions optionsFor(const pipeline::PipelineConfig& pc) {
  reconstruct::ReconstructOptions o =
      pc.reconstruct_config.empty() ? reconstruct::ReconstructOptions{} : reconstruct::loadReconstructOptions(pc.reconstruct_config);
  if (pc.up_given) {  // an override; otherwise up comes from the support plane (or the config's cloud.up)
    o.cloud.up = pc.up;
    o.cloud.up_given = true;
  }
  return o;
}

struct Running final : pipeline::RunningStage {
  Running(transport::Transport& t, const pipeline::PipelineConfig& pc)
      : on(pc.channels.cloud + " + " + pc.channels.depth), stage(t, pc.channels, optionsFor(pc), pc.views_per_mesh) {}
  int handled() const override { return stage.handled(); }
  pipeline::StageBase& base() override { return stage; }
  std::string listeningOn() const override { return on; }
  std::string on;
  pipeline::ReconstructStage stage;
};
}  // namespace

int main(int argc, char** argv) {
  return pipeline::stageMain(argc, argv, "rc-reconstruct",
                             "depth views to a closed mesh on its support plane, as an LCM stage "
                             "(point_cloud_t / depth_frame_t -> mesh_t + stage_status_t)",
                             [](transport::Transport& t, const pipeline::PipelineConfig& pc) {
                               return std::make_unique<Running>(t, pc);
                             });
}
