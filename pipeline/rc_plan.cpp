// rc-plan — offline planner: a mesh file (or depth-camera views) in, locally
// shortest caging rings and caging grasps out (result.json, PLYs for MeshLab).
// No LCM.
//   rc-plan MESH --up z --out result.json
//   rc-plan VIEW1.pcd [VIEW2.pcd ...] --out result.json --mesh-out mesh.ply
//   rc-plan VIEW1.ply VIEW2.ply --views poses.yaml --out result.json
//   rc-plan scene.pcd --object nearest --out result.json   (one object of a scene; default: all)
//   rc-plan MESH --up z --out result.json --html page.html --png figure.png
//
// Exit codes: 0 success, 2 bad input (file, mesh, options), 1 internal error.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <tuple>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "ropecage/core/direction.hpp"
#include "ropecage/core/log.hpp"
#include "ropecage/plan/ply.hpp"
#include "ropecage/plan/result_json.hpp"
#include "ropecage/plan/views.hpp"
#include "ropecage/report/browser.hpp"
#include "ropecage/report/page.hpp"

using namespace ropecage;

namespace {

// --png-size WxH; 0x0 = automatic.
std::pair<int, int> parsePngSize(const std::string& text) {
  int w = 0, h = 0;
  char x = 0, rest = 0;
  if (text.empty()) return {0, 0};
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &rest) != 3 || x != 'x' || w < 64 || h < 64 || w > 8192 ||
      h > 8192)
    throw core::InputError("--png-size: expected WIDTHxHEIGHT in pixels, each in [64, 8192] (got '" + text + "')");
  return {w, h};
}

// --html and --png: the page of the result (the PNG is taken from it; without
// --html the page goes to a temporary file next to the PNG).
void writeReport(const nlohmann::json& j, const plan::PlanReport& report, const std::string& html_path,
                 const std::string& png_path, std::pair<int, int> png_size) {
  const std::string page = html_path.empty() ? png_path + ".page.html" : html_path;
  const auto r = report::writePage(page, j, {report.planned}, report.input_points);
  spdlog::info("page: {} rings, {} grasps, {} of {} triangles drawn, {:.1f} MB in {:.0f} ms", r.rings, r.grasps,
               r.display_triangles, r.mesh_triangles, r.html.size() / 1e6, r.timings.total());
  if (!html_path.empty()) std::cout << "html:   " << html_path << '\n';
  if (png_path.empty()) return;
  report::BrowserOptions b;  // 1600x800: rings | grasps
  if (png_size.first > 0) std::tie(b.width, b.height) = png_size;
  if (r.grasps_accepted == 0) b.width = std::max(64, b.height * 9 / 8);  // one panel (rings only)
  try {
    const auto shot = report::screenshot(page, png_path, b);
    spdlog::info("png: {} ms in {}", static_cast<long>(shot.elapsed_ms), shot.executable);
  } catch (...) {
    if (html_path.empty()) std::remove(page.c_str());
    throw;
  }
  if (html_path.empty()) std::remove(page.c_str());
  std::cout << "png:    " << png_path << '\n';
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "rc-plan: rope caging rings for a closed mesh (Kwok et al., ICRA 2016).\n"
      "Reads OFF/OBJ/PLY/STL, welds duplicate vertices, checks the mesh is a closed orientable 2-manifold\n"
      "(or repairs it with --repair), plans every connected component and writes result.json."};
  std::vector<std::string> inputs;
  std::string up_text = "z", config_path, out_path, rings_ply, mesh_out, log_level = "info";
  std::string gripper_path, grasps_ply, views_yaml, reconstruct_config, log_path, html_path, png_path, png_size_text;
  std::string object = "all";
  bool repair = false, no_grasps = false;
  auto* input_opt = app.add_option(
      "INPUT", inputs, "a mesh file (.off .obj .ply .stl), or one or more views (.pcd with VIEWPOINT; .ply/.png with --views)");
  app.add_option("--log", log_path,
                 "views from a recorded LCM log (every depth_frame_t / point_cloud_t event, fused into one mesh)")
      ->excludes(input_opt);
  auto* up_opt = app.add_option("--up", up_text,
                 "up direction: x, y, z, -x, -y, -z or a,b,c (for views: an override that constrains the support-plane "
                 "search and allows an object-only crop without a plane; by default up is the support plane's normal)")
      ->capture_default_str();
  app.add_option("--object", object,
                 "views: which objects of the scene to plan: all, nearest (to the sensor) or an id (largest first)")
      ->capture_default_str();
  app.add_option("--views", views_yaml, "views YAML: pose (and intrinsics) of each PLY/PNG view");
  app.add_option("--reconstruct-config", reconstruct_config, "reconstruction YAML (configs/reconstruct.yaml)");
  app.add_option("--config", config_path, "YAML options (see configs/rings.yaml)");
  app.add_option("--out", out_path, "result JSON (docs/output-format.md)")->required();
  app.add_option("--rings-ply", rings_ply, "rings as PLY polylines, for MeshLab");
  app.add_option("--mesh-out", mesh_out, "write the mesh that was planned (after welding/repair), .off or .ply");
  app.add_option("--gripper", gripper_path,
                 "gripper YAML (configs/gripper/soft_two_finger.yaml, rope.yaml); default: the built-in soft gripper");
  app.add_flag("--no-grasps", no_grasps, "plan rings only");
  app.add_option("--grasps-ply", grasps_ply, "grasp candidates as PLY lines (green accepted, red rejected)");
  app.add_option("--html", html_path, "a self-contained page showing the mesh, rings and grasps (three.js, opens offline)");
  app.add_option("--png", png_path, "a still of the rings and grasps (paper Fig. 6 / 8), rendered by headless Chromium");
  app.add_option("--png-size", png_size_text,
                 "WIDTHxHEIGHT of the --png still with grasps (default 1600x800); without an accepted grasp the width "
                 "is 9/8 of the height (900)");
  app.add_flag("--repair", repair, "repair a mesh that is not a closed orientable 2-manifold instead of rejecting it");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, off")->capture_default_str();
  try {
    app.parse(argc, argv);
    if (inputs.empty() && log_path.empty()) throw CLI::RequiredError("INPUT (or --log)");
  } catch (const CLI::ParseError& e) {
    // --help / --version exit 0; every command-line error is bad input (2),
    // not CLI11's own codes (106 for a missing option, 109 for an extra one...).
    return app.exit(e) == 0 ? 0 : 2;
  }

  spdlog::set_default_logger(spdlog::stderr_color_mt("rc-plan"));
  return core::runTool([&] {
    core::setLogLevel(log_level);
    const core::Vec3 up = core::parseDirection(up_text);
    plan::PlanConfig config = config_path.empty() ? plan::PlanConfig{} : plan::loadPlanConfig(config_path);
    config.grasps = !no_grasps;
    if (!gripper_path.empty()) config.gripper = grasp::loadGripper(gripper_path);
    // Refuse an output format we cannot write before doing any work.
    if (!mesh_out.empty()) {
      const auto dot = mesh_out.rfind('.');
      const std::string ext = dot == std::string::npos ? "" : mesh_out.substr(dot);
      if (ext != ".off" && ext != ".ply")
        throw core::InputError("--mesh-out: cannot save with extension '" + ext + "' (supported for writing: .off, .ply)");
    }
    const auto png_size = parsePngSize(png_size_text);
    // --png needs a browser: say so before any work.
    if (!png_path.empty()) try {
        report::findBrowser();
      } catch (const report::BrowserMissing& e) {
        throw core::InputError(std::string("--png: ") + e.what());
      }
    auto ext = [](const std::string& p) {
      const auto d = p.rfind('.');
      std::string e = d == std::string::npos ? "" : p.substr(d);
      for (auto& c : e) c = static_cast<char>(std::tolower(c));
      return e;
    };
    bool views = !views_yaml.empty();
    for (const auto& in : inputs) views = views || ext(in) == ".pcd" || ext(in) == ".png";
    if (!views && inputs.size() > 1)
      throw core::InputError("several inputs are views: pass .pcd files, or --views for .ply/.png views");
    plan::PlanReport report;
    if (views || !log_path.empty()) {
      plan::ViewsInput in{inputs, views_yaml, log_path, reconstruct_config, up, up_opt->count() > 0, object};
      plan::ReconstructedViews scene = plan::reconstructViews(in);
      for (const auto& o : scene.objects) {
        report.objects.push_back(o.entry);
        report.object_vertices.emplace_back(o.vertex_begin, o.vertex_end);
      }
      // Each reconstructed object's own mesh next to --mesh-out: NAME.object-ID.EXT.
      if (!mesh_out.empty()) {
        const auto dot = mesh_out.rfind('.');
        for (std::size_t k = 0; k < scene.objects.size(); ++k) {
          if (!scene.objects[k].ok) {
            report.objects[k]["mesh_file"] = nullptr;
            continue;
          }
          const std::string f = mesh_out.substr(0, dot) + ".object-" + std::to_string(k) + mesh_out.substr(dot);
          core::saveMesh(f, scene.objects[k].mesh);
          report.objects[k]["mesh_file"] = f;
        }
      }
      report.input_path = log_path.empty() ? inputs.front() : log_path;
      report.planned = std::move(scene.mesh);
      report.loaded.format = "views";
      report.views_input = std::move(scene.input);
      report.reconstruction = std::move(scene.reconstruction);
      report.input_points = std::move(scene.input_points);
      report.timings = scene.timings;
      plan::planReport(report, scene.up, scene.ground_height, config);
    } else {
      if (!reconstruct_config.empty())
        throw core::InputError("--reconstruct-config applies to views (.pcd/.png files, --views or --log), not to a mesh");
      if (object != "all") throw core::InputError("--object applies to views (a scene), not to a mesh");
      report = plan::planMeshFile(inputs.front(), up, repair, config);
    }
    const auto j = plan::resultJson(report, config);
    {
      std::ofstream out(out_path);
      if (!out) throw core::InputError(out_path + ": cannot open the file for writing");
      out << j.dump(1) << '\n';
      if (!out) throw core::InputError(out_path + ": write failed");
    }
    std::cout << "result: " << out_path << '\n';
    if (!rings_ply.empty()) {
      plan::writeRingsPly(rings_ply, report.plan);
      std::cout << "rings:  " << rings_ply << '\n';
    }
    if (!grasps_ply.empty() && config.grasps) {
      plan::writeGraspsPly(grasps_ply, report.plan);
      std::cout << "grasps: " << grasps_ply << '\n';
    }
    if (!mesh_out.empty()) {
      core::saveMesh(mesh_out, report.planned);
      std::cout << "mesh:   " << mesh_out << '\n';
    }
    if (!html_path.empty() || !png_path.empty()) writeReport(j, report, html_path, png_path, png_size);
    const plan::MeshPlan& mp = report.plan;
    const int failed = mp.failed();
    if (!report.objects.empty()) {
      int planned = 0;
      for (const auto& o : report.objects) planned += o.value("selected", false) && o.value("status", "") == "ok";
      std::cout << report.objects.size() << " object(s), " << planned << " reconstructed and planned; ";
    }
    std::cout << mp.components.size() << " component(s), " << mp.rings() << " ring(s)";
    if (config.grasps) std::cout << ", " << mp.grasps() << " grasp candidate(s), " << mp.accepted() << " accepted";
    if (failed) std::cout << ", " << failed << " component(s) failed (see result)";
    std::cout << '\n';
    return failed == static_cast<int>(mp.components.size()) && failed > 0 ? 2 : 0;
  });
}
