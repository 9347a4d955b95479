#include "ropecage/pipeline/stage_main.hpp"

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <thread>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "ropecage/core/log.hpp"

namespace ropecage::pipeline {

namespace {
volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }
}  // namespace

int stageMain(int argc, char** argv, const std::string& name, const std::string& description,
              const StageFactory& make) {
  CLI::App app{name + ": " + description};
  std::string pipeline_config, lcm_url, log_level = "info";
  bool url_given = false;
  std::string journal = journalPath(name);
  app.add_option("--config", pipeline_config, "pipeline YAML (configs/pipeline.yaml): URL, channels, stage settings");
  app.add_option("--lcm-url", lcm_url, "LCM URL (overrides the config; default LCM_DEFAULT_URL)")
      ->each([&](const std::string&) { url_given = true; });
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, off")->capture_default_str();
  app.add_option("--journal", journal,
                 "file holding the seq being worked on, so a restart after a crash reports it (\"\" = off; default "
                 "$ROPECAGE_JOURNAL_DIR/ropecage-<stage>.journal, which rc-launch sets)")
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  spdlog::set_default_logger(spdlog::stderr_color_mt(name));
  return core::runTool([&] {
    core::setLogLevel(log_level);
    PipelineConfig pc;
    if (!pipeline_config.empty()) pc = loadPipelineConfig(pipeline_config);
    if (url_given) pc.lcm_url = lcm_url;
    auto t = transport::makeLcmTransport(pc.lcm_url);
    const auto stage = make(*t, pc);
    stage->base().enableJournal(journal);  // publishes the error status of a seq a crashed run left behind
#ifdef ROPECAGE_TEST_HOOKS
    // Fault injection for the crash tests (tests/two_hosts.sh), compiled only
    // with -DROPECAGE_TEST_HOOKS=ON (scripts/test.sh): the stage stalls on
    // this seq, so a kill -9 lands mid-frame for certain.
    if (const char* hold = std::getenv("ROPECAGE_FAULT_HOLD_SEQ")) {
      const std::int64_t seq = std::atoll(hold);
      spdlog::warn("test hook: ROPECAGE_FAULT_HOLD_SEQ={}: this stage stalls 60 s on that seq", seq);
      stage->base().setInputHook([seq](std::int64_t s) {
        if (s == seq) std::this_thread::sleep_for(std::chrono::seconds(60));
      });
    }
#endif
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    spdlog::info("listening on {} (url '{}')", stage->listeningOn(), pc.lcm_url);
    while (!g_stop) t->handle(100);
    spdlog::info("stopping after {} inputs", stage->handled());
    spdlog::default_logger()->flush();
    return 0;
  });
}

}  // namespace ropecage::pipeline
