// ropecage/pipeline/stage_main.hpp — the shared main() of the LCM stage
// executables: --config/--lcm-url/--log-level, LCM set-up, the handle loop
// until SIGINT/SIGTERM, exit codes (0 ok, 2 bad input or options, 1 internal).
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "ropecage/pipeline/config.hpp"
#include "ropecage/transport/transport.hpp"

namespace ropecage::pipeline {

/// Something a stage main keeps alive while it handles messages; `handled()`
/// is reported at shutdown.
struct RunningStage {
  virtual ~RunningStage() = default;
  virtual int handled() const = 0;
  virtual std::string listeningOn() const = 0;
};

/// Builds the stage from the parsed pipeline config on the given transport;
/// throws InputError for bad settings.
using StageFactory = std::function<std::unique_ptr<RunningStage>(transport::Transport&, const PipelineConfig&)>;

int stageMain(int argc, char** argv, const std::string& name, const std::string& description,
              const StageFactory& make);

}  // namespace ropecage::pipeline
