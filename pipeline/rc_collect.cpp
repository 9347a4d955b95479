// rc-collect — collects a running pipeline's results while a dataset is
// replayed (e.g. with lcm-logplayer), and writes them to a JSON file with a
// summary line per frame:
//   frame 3: 7 rings, 12 grasps (5 accepted), latency 31.2 ms
// It stops when --expect frames have a final result or an error status, on
// --timeout, or on SIGINT. The LCM log of the same traffic is lcm-logger's job.
// Results are keyed by (seq, object_id): rc-reconstruct publishes one mesh per
// object of a frame, and every later message and status carries its
// object_id. A frame is done when each of its num_objects objects has its
// final result or an error, or when the whole frame failed (object_id -1);
// --expect counts frames.
// With --deadline S, every input seq it saw go in (on the --input channel)
// that is not done S seconds later is reported by number ("frame 7: lost:
// ...") and rc-collect exits 4.
#include <chrono>
#include <csignal>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <optional>
#include <set>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "ropecage/depth_frame_t.hpp"
#include "ropecage/grasp_set_t.hpp"
#include "ropecage/mesh_t.hpp"
#include "ropecage/point_cloud_t.hpp"
#include "ropecage/pipeline/config.hpp"
#include "ropecage/report/page.hpp"
#include "ropecage/ring_set_t.hpp"
#include "ropecage/stage_status_t.hpp"
#include "ropecage/transport/convert.hpp"
#include "ropecage/transport/transport.hpp"

using namespace ropecage;
using nlohmann::json;

namespace {
volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }

/// A ring's or grasp's result.json entry carried in its message, with its component.
json entry(const std::string& details, int component) {
  json j = json::parse(details, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) j = {{"error", "the message's details_json is not a JSON object"}};
  j["component"] = component;
  return j;
}

struct Frame {
  json rings = nullptr;
  json grasps = nullptr;
  std::vector<json> errors;
  double latency_ms = -1;
  bool done = false;
  bool buffered = false;
  std::optional<transport::MeshInput> mesh;  ///< the ring set's mesh (kept for --html)
};

// --html: the frames as a result in rc-plan's format, one component (and one
// mesh) per frame that reached the ring stage or failed, for report::writePage.
// (Until rc-collect writes rc-plan's JSON itself; then this goes.)
using Key = std::pair<std::int64_t, int>;  ///< (seq, object_id); object_id -1 = the whole frame

std::string label(const Key& k, int num_objects) {
  std::string s = "frame " + std::to_string(k.first);
  if (k.second >= 0 && num_objects > 1) s += " object " + std::to_string(k.second) + "/" + std::to_string(num_objects);
  return s;
}

json asPlanResult(const std::map<Key, Frame>& frames, std::vector<core::TriangleSoup>& meshes) {
  json comps = json::array();
  json up = {0, 0, 1};
  for (const auto& [key, f] : frames) {
    if (f.buffered) continue;
    json c{{"index", comps.size()}, {"label", label(key, 0) + (key.second > 0 ? " object " + std::to_string(key.second) : "")}};
    if (f.rings.is_null()) {
      if (f.errors.empty()) continue;
      c["status"] = "error";
      c["error"] = f.errors.back()["stage"].get<std::string>() + ": " + f.errors.back()["reason"].get<std::string>();
      meshes.emplace_back();
    } else {
      c["status"] = "ok";
      c["rings"] = f.rings["rings"];
      if (!f.grasps.is_null()) {
        c["grasps"] = f.grasps["grasps"];
        c["grasp_status"] = f.grasps["status"];
      }
      if (f.mesh) {
        c["mesh"] = {{"ground_height", f.mesh->ground_height}, {"up", {f.mesh->up.x(), f.mesh->up.y(), f.mesh->up.z()}}};
        up = c["mesh"]["up"];
        meshes.push_back(f.mesh->soup);
      } else {
        meshes.emplace_back();
      }
    }
    comps.push_back(c);
  }
  return {{"input", {{"path", "rc-collect: " + std::to_string(comps.size()) + " frame(s)"}}}, {"up", up}, {"components", comps}};
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rc-collect: write every ring/grasp set and error status of a running pipeline to JSON"};
  std::string config, out = "results.json", final_stage = "grasps", input = "cloud", lcm_url, html;
  int expect = 0;
  double timeout_s = 60, deadline_s = 0;
  bool url_given = false;
  app.add_option("--config", config, "pipeline YAML (channels, LCM URL)");
  app.add_option("--out", out, "JSON file to write")->capture_default_str();
  app.add_option("--html", html, "also a self-contained page of every frame's mesh, rings and grasps (three.js)");
  app.add_option("--final", final_stage, "last stage of the pipeline: rings or grasps")
      ->check(CLI::IsMember({"rings", "grasps"}))
      ->capture_default_str();
  app.add_option("--input", input, "first channel of the pipeline (latency is measured from its messages): cloud, depth or mesh")
      ->check(CLI::IsMember({"cloud", "depth", "mesh"}))
      ->capture_default_str();
  app.add_option("--expect", expect, "stop once this many frames are done (0 = until timeout/SIGINT)");
  app.add_option("--timeout", timeout_s, "seconds to wait at most")->capture_default_str();
  app.add_option("--deadline", deadline_s,
                 "seconds an input may wait for its result or error; then its seq is reported lost and the exit "
                 "status is 4 (0 = off)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--lcm-url", lcm_url, "LCM URL (overrides the config)")->each([&](const std::string&) { url_given = true; });
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    pipeline::PipelineConfig pc;
    if (!config.empty()) pc = pipeline::loadPipelineConfig(config);
    if (url_given) pc.lcm_url = lcm_url;
    auto t = transport::makeLcmTransport(pc.lcm_url);
    std::map<Key, Frame> frames;
    std::map<std::int64_t, int> num_objects;  // seq -> objects of that frame, when known
    std::set<std::int64_t> frames_done;
    std::map<std::int64_t, std::int64_t> input_seen;  // seq -> receive time of the pipeline's input
    // --deadline: when each input arrived, and the seqs reported lost.
    std::map<std::int64_t, std::chrono::steady_clock::time_point> arrived;
    std::set<std::int64_t> lost;
    auto onInput = [&](std::int64_t seq, const transport::RawMessage& raw) {
      input_seen.emplace(seq, raw.recv_utime);
      arrived.emplace(seq, std::chrono::steady_clock::now());
    };
    auto latency = [&](std::int64_t seq, const transport::RawMessage& raw) {
      const auto it = input_seen.find(seq);
      return it == input_seen.end() ? -1.0 : (raw.recv_utime - it->second) / 1000.0;
    };
    if (input == "mesh")
      transport::subscribe<ropecage::mesh_t>(
          *t, pc.channels.mesh, [&](const ropecage::mesh_t& m, const transport::RawMessage& raw) { onInput(m.header.seq, raw); },
          nullptr);
    else if (input == "cloud")
      transport::subscribe<ropecage::point_cloud_t>(
          *t, pc.channels.cloud,
          [&](const ropecage::point_cloud_t& m, const transport::RawMessage& raw) { onInput(m.header.seq, raw); }, nullptr);
    else
      transport::subscribe<ropecage::depth_frame_t>(
          *t, pc.channels.depth,
          [&](const ropecage::depth_frame_t& m, const transport::RawMessage& raw) { onInput(m.header.seq, raw); }, nullptr);
    int done = 0;  // frames
    auto learn = [&](std::int64_t seq, int n) {
      if (n > 0) num_objects[seq] = n;
    };
    // A frame is done when the whole frame ended (object -1) or every one of its objects did.
    auto checkFrame = [&](std::int64_t seq) {
      if (frames_done.count(seq)) return;
      bool whole = false;
      const auto w = frames.find({seq, -1});
      if (w != frames.end() && w->second.done) whole = true;
      const auto n = num_objects.find(seq);
      if (!whole && n != num_objects.end()) {
        whole = true;
        for (int k = 0; k < n->second && whole; ++k) {
          const auto it = frames.find({seq, k});
          whole = it != frames.end() && it->second.done;
        }
      }
      if (!whole) return;
      frames_done.insert(seq);
      ++done;
    };
    auto finish = [&](const Key& key, Frame& f) {
      if (f.done) return;
      f.done = true;
      const auto n = num_objects.find(key.first);
      std::cout << label(key, n == num_objects.end() ? 0 : n->second) << ": ";
      struct Check {
        std::function<void()> run;
        ~Check() { run(); }
      } check{[&] { checkFrame(key.first); }};
      if (f.buffered) {
        std::cout << "view buffered into a later frame's mesh" << std::endl;
        return;
      }
      // An error and no final result (e.g. rc-rings answered, then rc-grasp died on the frame).
      if (!f.errors.empty() && (final_stage == "grasps" ? f.grasps.is_null() : f.rings.is_null())) {
        std::cout << "error from " << f.errors.back()["stage"].get<std::string>() << ": "
                  << f.errors.back()["reason"].get<std::string>() << std::endl;
        return;
      }
      std::cout << (f.rings.is_null() ? 0 : f.rings["rings"].size()) << " rings";
      if (!f.grasps.is_null()) {
        int accepted = 0;
        for (const auto& g : f.grasps["grasps"]) accepted += g["accepted"].get<bool>();
        std::cout << ", " << f.grasps["grasps"].size() << " grasps (" << accepted << " accepted)";
      }
      std::cout << ", latency " << f.latency_ms << " ms" << std::endl;
    };
    transport::subscribe<ropecage::ring_set_t>(
        *t, pc.channels.rings,
        [&](const ropecage::ring_set_t& m, const transport::RawMessage& raw) {
          // Each ring's result.json entry, as rc-plan writes it (plan::ringJson), with its component.
          json rings = json::array();
          for (const auto& r : m.rings)  // an alternate is inside its ring's entry already
            if (r.alternate_of < 0) rings.push_back(entry(r.details_json, r.component));
          const Key key{m.header.seq, m.mesh.object_id};
          learn(m.header.seq, m.mesh.num_objects);
          auto& f = frames[key];
          f.rings = {{"seq", m.header.seq}, {"object_id", m.mesh.object_id}, {"rings", rings}, {"mesh_triangles", m.mesh.num_triangles}};
          if (!html.empty()) try {
              f.mesh = transport::fromMeshMessage(m.mesh);
            } catch (const core::InputError& e) {
              std::cerr << "rc-collect: frame " << m.header.seq << ": mesh not drawn: " << e.what() << '\n';
            }
          f.latency_ms = latency(m.header.seq, raw);
          if (final_stage == "rings") finish(key, f);
        },
        nullptr);
    transport::subscribe<ropecage::grasp_set_t>(
        *t, pc.channels.grasps,
        [&](const ropecage::grasp_set_t& m, const transport::RawMessage& raw) {
          json grasps = json::array();
          for (const auto& g : m.grasps) grasps.push_back(entry(g.details_json, g.component));
          const Key key{m.header.seq, m.object_id};
          auto& f = frames[key];
          f.grasps = {{"seq", m.header.seq}, {"object_id", m.object_id}, {"grasps", grasps}, {"status", m.status}};
          f.latency_ms = latency(m.header.seq, raw);
          if (final_stage == "grasps") finish(key, f);
        },
        nullptr);
    transport::subscribe<ropecage::stage_status_t>(
        *t, pc.channels.status,
        [&](const ropecage::stage_status_t& s, const transport::RawMessage&) {
          const Key key{s.input_seq, s.object_id};
          if (s.object_id >= 0) {
            learn(s.input_seq, s.num_objects);
            checkFrame(s.input_seq);  // the count may complete a frame whose objects are all done
          }
          if (s.ok && s.reason.find("buffered") != std::string::npos) {  // fused into a later frame's mesh
            auto& f = frames[key];
            f.buffered = true;
            finish(key, f);
            return;
          }
          if (s.ok) return;
          auto& f = frames[key];
          f.errors.push_back({{"stage", s.stage}, {"reason", s.reason}, {"input_seq", s.input_seq}, {"object_id", s.object_id}});
          finish(key, f);  // an error ends that object (or frame): no later stage will answer it
        },
        nullptr);
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    std::cout << "rc-collect: listening" << std::endl;  // scripts wait for this line before replaying
    // An input overdue (or, at the end, still open) with no result and no error.
    auto reportLost = [&](bool at_end) {
      const auto now = std::chrono::steady_clock::now();
      for (const auto& [seq, when] : arrived) {
        if (lost.count(seq) || frames_done.count(seq)) continue;
        if (!at_end && now - when < std::chrono::duration<double>(deadline_s)) continue;
        lost.insert(seq);
        std::cout << "frame " << seq << ": lost: no result and no error status within " << deadline_s
                  << " s of its input" << std::endl;
      }
    };
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (!g_stop && (expect == 0 || done + static_cast<int>(lost.size()) < expect) &&
           std::chrono::steady_clock::now() < deadline) {
      t->handle(100);
      if (deadline_s > 0) reportLost(false);
    }
    if (deadline_s > 0) reportLost(true);
    json j = json::array();
    for (auto& [key, f] : frames)
      j.push_back({{"seq", key.first},
                   {"object_id", key.second},
                   {"num_objects", num_objects.count(key.first) ? num_objects[key.first] : 0},
                   {"done", f.done},
                   {"buffered", f.buffered},
                   {"rings", f.rings},
                   {"grasps", f.grasps},
                   {"errors", f.errors},
                   {"latency_ms", f.latency_ms}});
    std::ofstream o(out);
    json out_json{{"frames", j}};
    if (deadline_s > 0) out_json["lost"] = lost;  // seqs seen going in with no result and no error
    o << out_json.dump(1) << '\n';
    std::cout << "collected " << done << " frame(s) into " << out << std::endl;
    if (!html.empty()) {
      std::vector<core::TriangleSoup> meshes;
      const auto page = report::writePage(html, asPlanResult(frames, meshes), meshes);
      std::cout << "page: " << html << " (" << page.components << " frame(s), " << page.rings << " rings, " << page.grasps
                << " grasps)" << std::endl;
    }
    if (!lost.empty()) {
      std::string seqs;
      for (auto s : lost) seqs += (seqs.empty() ? "" : ", ") + std::to_string(s);
      std::cout << "rc-collect: " << lost.size() << " input(s) lost (seq " << seqs << ")" << std::endl;
      return 4;
    }
    return expect > 0 && done < expect ? 3 : 0;
  } catch (const core::InputError& e) {
    std::cerr << "rc-collect: " << e.what() << '\n';
    return 2;
  }
}
