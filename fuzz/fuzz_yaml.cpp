// fuzz/fuzz_yaml.cpp — every YAML the tools read: the first byte picks the
// reader (byte % 5: plan config, reconstruct config, pipeline config,
// gripper, frame pose/intrinsics; 'F': the views file of rc-plan --views,
// kept apart so that the regression corpus keeps its readers), the rest is
// the file.
#include "common.hpp"
#include "ropecage/grasp/gripper.hpp"
#include "ropecage/pipeline/config.hpp"
#include "ropecage/plan/config.hpp"
#include "ropecage/reconstruct/reconstruct.hpp"
#include "ropecage/sensing/frame_yaml.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ropecage;
  if (size < 1) return 0;
  const std::string path = fuzz::writeInput(data + 1, size - 1, ".yaml");
  return fuzz::expectOnlyInputErrors([&] {
    if (data[0] == 'F') {
      sensing::loadViewSpecs(path);
      return;
    }
    switch (data[0] % 5) {
      case 0: plan::loadPlanConfig(path); break;
      case 1: reconstruct::loadReconstructOptions(path); break;
      case 2: pipeline::loadPipelineConfig(path); break;
      case 3: grasp::loadGripper(path); break;
      default: sensing::loadFrameMeta(path); break;
    }
  });
}
