// rc-grasp — LCM stage: ring_set_t on the rings channel in, grasp_set_t on the
// grasps channel out, a stage_status_t for every input. Runs until SIGINT/SIGTERM.
#include <csignal>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "ropecage/core/log.hpp"
#include "ropecage/pipeline/stages.hpp"

using namespace ropecage;

namespace {
volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rc-grasp: caging grasps (Algorithm 1, FCL) as an LCM stage (ring_set_t -> grasp_set_t + stage_status_t)"};
  std::string pipeline_config, lcm_url, log_level = "info";
  bool url_given = false;
  app.add_option("--config", pipeline_config, "pipeline YAML (configs/pipeline.yaml): URL, channels, gripper");
  app.add_option("--lcm-url", lcm_url, "LCM URL (overrides the config; default LCM_DEFAULT_URL)")->each([&](const std::string&) {
    url_given = true;
  });
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, off")->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  spdlog::set_default_logger(spdlog::stderr_color_mt("rc-grasp"));
  try {
    core::setLogLevel(log_level);
    pipeline::PipelineConfig pc;
    if (!pipeline_config.empty()) pc = pipeline::loadPipelineConfig(pipeline_config);
    if (url_given) pc.lcm_url = lcm_url;
    const grasp::GripperModel gripper = pc.gripper.empty() ? grasp::GripperModel{} : grasp::loadGripper(pc.gripper);
    auto t = transport::makeLcmTransport(pc.lcm_url);
    pipeline::GraspStage stage(*t, pc.channels, gripper);
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    spdlog::info("listening on {} with gripper '{}' (url '{}')", pc.channels.rings, gripper.name, pc.lcm_url);
    while (!g_stop) t->handle(100);
    spdlog::info("stopping after {} inputs", stage.handled());
    spdlog::default_logger()->flush();
    return 0;
  } catch (const core::InputError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::critical("internal error: {}", e.what());
    return 1;
  }
}
