// rc-source — publishes a dataset's frames on the pipeline's channels.
//
//   rc-source --config configs/pipeline.yaml --mesh a.off [b.off ...]     mesh_t on the mesh channel
//   rc-source --config configs/pipeline.yaml --cloud v1.pcd [v2.pcd ...]  point_cloud_t on the cloud channel
//   rc-source --config configs/pipeline.yaml --simulate spool --views 8   depth_frame_t (simulated Kinect)
//
// Every message gets seq = 0, 1, 2, … (or from --first-seq) and the same
// frame name; --rate sets frames per second; --repeat loops. Recorded LCM
// logs are replayed with lcm-logplayer instead.
#include <algorithm>
#include <chrono>
#include <functional>
#include <memory>
#include <csignal>
#include <iostream>
#include <thread>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "ropecage/core/direction.hpp"
#include "ropecage/core/io.hpp"
#include "ropecage/core/shapes.hpp"
#include "ropecage/core/validate.hpp"
#include "ropecage/pipeline/config.hpp"
#include "ropecage/sensing/simulator.hpp"
#include "ropecage/sensing/views.hpp"
#include "ropecage/transport/convert.hpp"
#include "ropecage/transport/transport.hpp"
#include "ropecage/transport/views.hpp"

using namespace ropecage;

namespace {
volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rc-source: publish dataset frames (meshes, clouds or a simulated depth camera) on the ropecage LCM channels"};
  std::string config, up_text = "z", frame = "world", lcm_url;
  std::vector<std::string> meshes, clouds;
  std::string simulate, views_yaml;
  int sim_views = 8;
  double sim_radius = 0.5, sim_elevation = 30, sim_size = 0.15;
  std::uint64_t seed = 1;
  double rate = 1.0;
  int repeat = 1;
  std::int64_t first_seq = 0;
  bool url_given = false;
  app.add_option("--config", config, "pipeline YAML (channels, LCM URL)");
  auto* src_mesh = app.add_option("--mesh", meshes, "mesh files to publish as mesh_t");
  auto* src_cloud = app.add_option("--cloud", clouds, "views to publish as point_cloud_t (.pcd; .ply with --views)");
  auto* src_sim = app.add_option("--simulate", simulate,
                                 "simulate a depth camera circling an object: a built-in name (" +
                                     [] {
                                       std::string n;
                                       for (const auto& x : core::shapes::testObjectNames()) n += (n.empty() ? "" : ", ") + x;
                                       return n;
                                     }() +
                                     ") or a mesh file");
  src_mesh->excludes(src_cloud)->excludes(src_sim);
  src_cloud->excludes(src_sim);
  app.add_option("--views-yaml", views_yaml, "poses of .ply views (see rc-plan --views)");
  app.add_option("--views", sim_views, "simulated views on the circle")->capture_default_str();
  app.add_option("--radius", sim_radius, "simulated camera distance (m)")->capture_default_str();
  app.add_option("--elevation", sim_elevation, "simulated camera elevation (degrees)")->capture_default_str();
  app.add_option("--size", sim_size, "a simulated mesh file is scaled to this largest extent (m)")->capture_default_str();
  app.add_option("--seed", seed, "noise seed of the simulation")->capture_default_str();
  app.add_option("--up", up_text, "up direction of the meshes")->capture_default_str();
  app.add_option("--frame", frame, "frame_name of the messages")->capture_default_str();
  app.add_option("--rate", rate, "frames per second")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--repeat", repeat, "times to publish the whole list (0 = forever)")->capture_default_str();
  app.add_option("--first-seq", first_seq, "sequence number of the first frame")->capture_default_str();
  app.add_option("--lcm-url", lcm_url, "LCM URL (overrides the config)")->each([&](const std::string&) { url_given = true; });
  try {
    app.parse(argc, argv);
    if (meshes.empty() && clouds.empty() && simulate.empty()) throw CLI::RequiredError("--mesh, --cloud or --simulate");
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  spdlog::set_default_logger(spdlog::stderr_color_mt("rc-source"));
  return core::runTool([&] {
    pipeline::PipelineConfig pc;
    if (!config.empty()) pc = pipeline::loadPipelineConfig(config);
    if (url_given) pc.lcm_url = lcm_url;
    const core::Vec3 up = core::parseDirection(up_text);
    // Prepare everything first: a bad file is an error before anything is sent.
    struct Frame {
      std::string channel, what;
      std::function<void(transport::Transport&, const std::string&, std::int64_t)> send;
    };
    std::vector<Frame> frames;
    for (const auto& path : meshes) {
      const auto loaded = core::loadMesh(path);
      const auto v = core::validate(loaded.soup);
      double ground = std::numeric_limits<double>::infinity();
      for (const auto& p : loaded.soup.points) ground = std::min(ground, p.dot(up));
      auto msg = std::make_shared<ropecage::mesh_t>(
          transport::toMeshMessage(transport::makeHeader(0, frame), loaded.soup, up, ground, v.ok(), v.summary(), 0));
      frames.push_back({pc.channels.mesh, path, [msg, frame](transport::Transport& t, const std::string& ch, std::int64_t seq) {
                          msg->header = transport::makeHeader(seq, frame);
                          transport::publish(t, ch, *msg);
                        }});
    }
    for (sensing::View view : clouds.empty() ? std::vector<sensing::View>{} : sensing::loadViews(clouds, views_yaml)) {
      view.frame_name = frame;
      auto msg = std::make_shared<ropecage::point_cloud_t>(transport::toLcm(view));
      frames.push_back({pc.channels.cloud, view.name, [msg, frame](transport::Transport& t, const std::string& ch, std::int64_t seq) {
                          msg->header = transport::makeHeader(seq, frame);
                          transport::publish(t, ch, *msg);
                        }});
    }
    if (!simulate.empty()) {
      const auto names = core::shapes::testObjectNames();
      core::TriangleSoup object;
      if (std::find(names.begin(), names.end(), simulate) != names.end()) {
        object = core::shapes::testObject(simulate);
      } else {
        sensing::Placement pl;
        pl.up = up;
        pl.size = sim_size;
        object = sensing::placeOnTable(core::loadMesh(simulate).soup, pl);
      }
      const sensing::DepthSimulator sim(object);
      const core::Vec3 target = 0.5 * (sim.objectBox().min + sim.objectBox().max);
      sensing::ViewCircle circle;
      circle.views = sim_views;
      circle.radius = sim_radius;
      circle.height = sensing::heightForElevation(target, sim_radius, sim_elevation);
      sensing::SequenceOptions so;
      so.seed = seed;
      so.render.frame_name = frame;
      for (const auto& f : sensing::simulateSequence(sim, sensing::circleViews(target, circle), so)) {
        auto msg = std::make_shared<ropecage::depth_frame_t>(transport::toLcm(f));
        frames.push_back({pc.channels.depth, simulate + " view " + std::to_string(frames.size()),
                          [msg, frame](transport::Transport& t, const std::string& ch, std::int64_t seq) {
                            msg->header = transport::makeHeader(seq, frame);
                            transport::publish(t, ch, *msg);
                          }});
      }
    }
    auto t = transport::makeLcmTransport(pc.lcm_url);
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    std::int64_t seq = first_seq;
    const auto period = std::chrono::duration<double>(1.0 / rate);
    for (int r = 0; (repeat == 0 || r < repeat) && !g_stop; ++r) {
      for (size_t i = 0; i < frames.size() && !g_stop; ++i) {
        frames[i].send(*t, frames[i].channel, seq);
        std::cout << "published seq " << seq << " (" << frames[i].what << ") on " << frames[i].channel << std::endl;
        ++seq;
        std::this_thread::sleep_for(period);
      }
    }
    return 0;
  });
}
