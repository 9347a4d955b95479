// rc-source — publishes a dataset's frames on the pipeline's channels.
//
//   rc-source --config configs/pipeline.yaml --mesh a.off [b.off ...]   mesh_t on the mesh channel
//
// Every message gets seq = 0, 1, 2, … (or from --first-seq) and the same
// frame name; --rate sets frames per second; --repeat loops. Recorded LCM
// logs are replayed with lcm-logplayer instead.
#include <chrono>
#include <csignal>
#include <iostream>
#include <thread>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "ropecage/core/io.hpp"
#include "ropecage/core/validate.hpp"
#include "ropecage/pipeline/plan_io.hpp"
#include "ropecage/pipeline/stages.hpp"
#include "ropecage/transport/convert.hpp"

using namespace ropecage;

namespace {
volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rc-source: publish dataset frames (meshes) on the ropecage LCM channels"};
  std::string config, up_text = "z", frame = "world", lcm_url;
  std::vector<std::string> meshes;
  double rate = 1.0;
  int repeat = 1;
  std::int64_t first_seq = 0;
  bool url_given = false;
  app.add_option("--config", config, "pipeline YAML (channels, LCM URL)");
  app.add_option("--mesh", meshes, "mesh files to publish as mesh_t")->required();
  app.add_option("--up", up_text, "up direction of the meshes")->capture_default_str();
  app.add_option("--frame", frame, "frame_name of the messages")->capture_default_str();
  app.add_option("--rate", rate, "frames per second")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--repeat", repeat, "times to publish the whole list (0 = forever)")->capture_default_str();
  app.add_option("--first-seq", first_seq, "sequence number of the first frame")->capture_default_str();
  app.add_option("--lcm-url", lcm_url, "LCM URL (overrides the config)")->each([&](const std::string&) { url_given = true; });
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  spdlog::set_default_logger(spdlog::stderr_color_mt("rc-source"));
  try {
    pipeline::PipelineConfig pc;
    if (!config.empty()) pc = pipeline::loadPipelineConfig(config);
    if (url_given) pc.lcm_url = lcm_url;
    const core::Vec3 up = pipeline::parseUp(up_text);
    // Load everything first: a bad file is an error before anything is sent.
    std::vector<ropecage::mesh_t> frames;
    for (const auto& path : meshes) {
      const auto loaded = core::loadMesh(path);
      const auto v = core::validate(loaded.soup);
      double ground = std::numeric_limits<double>::infinity();
      for (const auto& p : loaded.soup.points) ground = std::min(ground, p.dot(up));
      frames.push_back(transport::toMeshMessage(transport::makeHeader(0, frame), loaded.soup, up, ground, v.ok(),
                                                v.summary(), 0));
    }
    auto t = transport::makeLcmTransport(pc.lcm_url);
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    std::int64_t seq = first_seq;
    const auto period = std::chrono::duration<double>(1.0 / rate);
    for (int r = 0; (repeat == 0 || r < repeat) && !g_stop; ++r) {
      for (size_t i = 0; i < frames.size() && !g_stop; ++i) {
        auto& m = frames[i];
        m.header = transport::makeHeader(seq, frame);
        transport::publish(*t, pc.channels.mesh, m);
        std::cout << "published seq " << seq << " (" << meshes[i] << ", " << m.num_triangles << " triangles) on "
                  << pc.channels.mesh << std::endl;
        ++seq;
        std::this_thread::sleep_for(period);
      }
    }
    return 0;
  } catch (const core::InputError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::critical("internal error: {}", e.what());
    return 1;
  }
}
