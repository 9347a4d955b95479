// rc-rings — LCM stage: mesh_t on the mesh channel in, ring_set_t on the
// rings channel out, a stage_status_t for every input. Runs until SIGINT/SIGTERM.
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
  CLI::App app{"rc-rings: the ring planner as an LCM stage (mesh_t -> ring_set_t + stage_status_t)"};
  std::string pipeline_config, lcm_url, log_level = "info";
  bool url_given = false;
  app.add_option("--config", pipeline_config, "pipeline YAML (configs/pipeline.yaml): URL, channels, rings config");
  app.add_option("--lcm-url", lcm_url, "LCM URL (overrides the config; default LCM_DEFAULT_URL)")->each([&](const std::string&) {
    url_given = true;
  });
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, off")->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  spdlog::set_default_logger(spdlog::stderr_color_mt("rc-rings"));
  try {
    core::setLogLevel(log_level);
    pipeline::PipelineConfig pc;
    if (!pipeline_config.empty()) pc = pipeline::loadPipelineConfig(pipeline_config);
    if (url_given) pc.lcm_url = lcm_url;
    const pipeline::PlanConfig plan = pc.rings_config.empty() ? pipeline::PlanConfig{} : pipeline::loadPlanConfig(pc.rings_config);
    auto t = transport::makeLcmTransport(pc.lcm_url);
    pipeline::RingsStage stage(*t, pc.channels, plan);
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    spdlog::info("listening on {} (url '{}')", pc.channels.mesh, pc.lcm_url);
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
