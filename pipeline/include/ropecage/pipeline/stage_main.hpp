// ropecage/pipeline/stage_main.hpp — the shared main() of the LCM stage
// executables: --config/--lcm-url/--log-level, LCM set-up, the handle loop
// until SIGINT/SIGTERM, exit codes (0 ok, 2 bad input or options, 1 internal).
// The stage journals the seq it works on (--journal, default journalPath()):
// after a crash, the restarted stage reports that seq as an error.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "ropecage/pipeline/config.hpp"
#include "ropecage/pipeline/stage.hpp"
#include "ropecage/transport/transport.hpp"

namespace ropecage::pipeline {

/// Something a stage main keeps alive while it handles messages; `handled()`
/// is reported at shutdown.
struct RunningStage {
  virtual ~RunningStage() = default;
  virtual int handled() const = 0;
  virtual std::string listeningOn() const = 0;
  /// The stage itself (stageMain enables its journal, stage.hpp).
  virtual StageBase& base() = 0;
};

/// Builds the stage from the parsed pipeline config on the given transport;
/// throws InputError for bad settings.
using StageFactory = std::function<std::unique_ptr<RunningStage>(transport::Transport&, const PipelineConfig&)>;

int stageMain(int argc, char** argv, const std::string& name, const std::string& description,
              const StageFactory& make);

}  // namespace ropecage::pipeline
