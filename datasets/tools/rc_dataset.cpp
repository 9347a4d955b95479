// rc-dataset — makes recorded datasets as LCM event logs:
//   simulate      a simulated Kinect-like depth camera around a mesh on a table
//   import-cloud  PCD/PLY clouds (real captures) with their sensor pose
//   import-depth  a folder of 16-bit depth PNGs with intrinsics YAML
//   info          lists the events of a log
//
// Exit codes: 0 success, 2 bad input (files, options), 1 internal error.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "ropecage/core/io.hpp"
#include "ropecage/core/log.hpp"
#include "ropecage/core/direction.hpp"
#include "ropecage/core/shapes.hpp"
#include "ropecage/sensing/backproject.hpp"
#include "ropecage/sensing/depth_png.hpp"
#include "ropecage/sensing/frame_yaml.hpp"
#include "ropecage/sensing/pcd.hpp"
#include "ropecage/sensing/ply_cloud.hpp"
#include "ropecage/sensing/simulator.hpp"
#include "ropecage/sensing/views.hpp"
#include "ropecage/transport/log.hpp"

using namespace ropecage;
using namespace ropecage::sensing;
using namespace ropecage::transport;
using Pose = Eigen::Isometry3d;
using core::InputError;

namespace {

std::vector<double> parseList(const std::string& text, const std::string& option, size_t expect = 0) {
  std::vector<double> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      size_t used = 0;
      const double v = std::stod(item, &used);
      if (used != item.size() || !std::isfinite(v)) throw std::invalid_argument(item);
      out.push_back(v);
    } catch (const std::exception&) {
      throw InputError(option + ": '" + item + "' is not a number");
    }
  }
  if (out.empty()) throw InputError(option + ": empty list");
  if (expect && out.size() != expect)
    throw InputError(option + ": expected " + std::to_string(expect) + " comma-separated numbers, got '" + text + "'");
  return out;
}

void parseImageSize(const std::string& text, Intrinsics& k) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') || w <= 0 || h <= 0)
    throw InputError("--image: expected WIDTHxHEIGHT, e.g. 640x480 (got '" + text + "')");
  k.width = w;
  k.height = h;
}

std::uintmax_t fileSize(const std::string& path) {
  std::error_code ec;
  const auto n = std::filesystem::file_size(path, ec);
  return ec ? 0 : n;
}

void checkFormat(const std::string& format) {
  if (format != "depth" && format != "cloud") throw InputError("--format: expected depth or cloud (got '" + format + "')");
}

std::string channelFor(const std::string& channel, const std::string& format) {
  return !channel.empty() ? channel : format == "cloud" ? kCloudChannel : kDepthChannel;
}

/// Writes frames (depth frames, or clouds) to an LCM log as they come, and
/// optionally PNG + YAML / PCD files per frame.
class FrameSink {
 public:
  FrameSink(const std::string& out, std::string channel, std::string format, bool organized, std::string png_dir,
            std::string pcd_dir)
      : out_(out), log_(out), channel_(std::move(channel)), format_(std::move(format)), organized_(organized),
        png_dir_(std::move(png_dir)), pcd_dir_(std::move(pcd_dir)) {}

  void operator()(const DepthFrame& f) {
    if (format_ == "depth") {
      log_.write(channel_, f);
    } else {
      const View full = backProject(f);
      const View c = organized_ ? full : dropMissing(full);
      log_.write(channel_, c);
      if (!pcd_dir_.empty()) {
        char name[32];
        std::snprintf(name, sizeof name, "%06lld.pcd", static_cast<long long>(f.seq));
        writePcd((std::filesystem::path(pcd_dir_) / name).string(), c);
      }
    }
    if (!png_dir_.empty()) {
      writeFrameFiles(png_dir_, f);
      if (log_.events() == 1) {
        FrameMeta shared;
        shared.intrinsics = f.intrinsics;
        shared.depth_scale = f.depth_scale;
        writeTextFile((std::filesystem::path(png_dir_) / "intrinsics.yaml").string(), frameMetaYaml(shared));
      }
    }
  }

  /// A run that failed leaves no partial log behind.
  ~FrameSink() {
    if (finished_) return;
    log_.close();
    std::error_code ec;
    std::filesystem::remove(out_, ec);
  }

  /// Closes the log and reports.
  void finish() {
    const int events = log_.events();
    log_.close();
    finished_ = true;
    std::cout << "wrote " << out_ << ": " << events << " " << (format_ == "depth" ? "depth frame" : "cloud")
              << (events == 1 ? "" : "s") << " on " << channel_ << " (" << fileSize(out_) << " bytes)\n";
    if (!png_dir_.empty()) std::cout << "wrote " << events << " PNG + YAML frame(s) to " << png_dir_ << "\n";
    if (!pcd_dir_.empty()) std::cout << "wrote " << events << " PCD file(s) to " << pcd_dir_ << "\n";
  }

 private:
  std::string out_;
  LogWriter log_;
  std::string channel_, format_;
  bool organized_;
  std::string png_dir_, pcd_dir_;
  bool finished_ = false;
};

void prepareDir(const std::string& dir, const char* option) {
  if (dir.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (!std::filesystem::is_directory(dir)) throw InputError(std::string(option) + ": cannot create directory " + dir);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "rc-dataset: recorded datasets for ropecage as LCM event logs (one event per view, event time = message utime;\n"
      "replay with lcm-logplayer, inspect with lcm-spy). Subcommands:\n"
      "  simulate      simulated Kinect-like depth camera around a mesh standing on a table\n"
      "  import-cloud  PCD/PLY clouds with their sensor pose (PCD VIEWPOINT or --pose YAML)\n"
      "  import-depth  a folder of 16-bit depth PNGs with intrinsics YAML\n"
      "  info          list the events of a log"};
  app.require_subcommand(1);
  app.fallthrough();  // --log-level also after the subcommand
  std::string log_level = "warn";
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, off")->capture_default_str();

  // ------------------------------------------------------------ simulate
  CLI::App* sim = app.add_subcommand("simulate", "simulated depth camera around a mesh on a table");
  sim->footer(
      "Renders N views of an object standing upright on a table (z = 0, up +z, lowest point on the table, bounding-box\n"
      "centre on the z axis) with a pinhole depth camera (CGAL AABB ray casting) and the Kinect noise model:\n"
      "axial sigma(z) = a + b (z - z0)^2, lateral jitter, millimetre quantization, dropout at grazing incidence and\n"
      "depth edges. All randomness comes from --seed: the same command writes the same bytes.");
  std::string mesh_path, object, up_text = "z", out, channel, format = "depth", png_dir, pcd_dir, truth_out;
  std::string elevations_text, heights_text, target_text, image_text = "640x480", axial_text;
  double size = 0, scale = 1, yaw = 0, radius = 0.6, azimuth = 0, table_size = 0.75;
  int views = 12, crop_margin = -1;
  bool stagger = false, no_noise = false, no_table = false, organized = false;
  Intrinsics k;
  NoiseModel noise;
  SequenceOptions seq_opts;
  std::uint64_t seed = 1;
  auto* g_obj = sim->add_option_group("object");
  g_obj->add_option("--mesh", mesh_path, "mesh file (.off .obj .ply .stl), placed upright with --up");
  g_obj->add_option("--object", object, "built-in object: bottle, genus2, mug, sphere or spool (core::shapes::testObject; sizes in metres, see datasets/README.md)");
  g_obj->require_option(1);
  sim->add_option("--up", up_text, "the mesh's up direction: x, y, z, -x, -y, -z or a,b,c")->capture_default_str();
  sim->add_option("--size", size, "scale so the largest bounding-box extent is SIZE metres (overrides --scale)");
  sim->add_option("--scale", scale, "uniform scale of the mesh")->capture_default_str();
  sim->add_option("--yaw", yaw, "rotation about +z after standing the mesh up, degrees")->capture_default_str();
  sim->add_option("--views", views, "views per circle")->capture_default_str();
  sim->add_option("--radius", radius, "horizontal distance of the cameras from the target's vertical axis, m")
      ->capture_default_str();
  sim->add_option("--elevations", elevations_text,
                  "comma-separated camera elevations above the horizontal seen from the target, degrees; one circle "
                  "each (default 30)");
  sim->add_option("--heights", heights_text, "comma-separated camera heights above the table, m (instead of --elevations)");
  sim->add_option("--azimuth", azimuth, "azimuth of the first view, degrees (0 = +x)")->capture_default_str();
  sim->add_flag("--stagger", stagger, "offset every other circle by half a view step");
  sim->add_option("--target", target_text, "point the cameras look at, x,y,z (default: the object's bounding-box centre)");
  sim->add_option("--image", image_text, "image size WIDTHxHEIGHT")->capture_default_str();
  sim->add_option("--fx", k.fx, "focal length x, px")->capture_default_str();
  sim->add_option("--fy", k.fy, "focal length y, px")->capture_default_str();
  sim->add_option("--cx", k.cx, "principal point x, px")->capture_default_str();
  sim->add_option("--cy", k.cy, "principal point y, px")->capture_default_str();
  sim->add_option("--crop-margin", crop_margin,
                  "crop each frame to the object's pixels plus this margin (px), shifting cx, cy; < 0 = full frame")
      ->capture_default_str();
  sim->add_option("--seed", seed, "random seed")->capture_default_str();
  sim->add_flag("--no-noise", no_noise, "exact depth (still quantized): no axial/lateral noise, no edge/random dropout (grazing and range limits still apply)");
  sim->add_option("--axial", axial_text, "axial noise a,b,z0 of sigma(z) = a + b (z - z0)^2 (default 0.0012,0.0019,0.4)");
  sim->add_option("--lateral", noise.lateral_px, "lateral jitter sigma, px")->capture_default_str();
  sim->add_option("--max-incidence", noise.max_incidence_deg, "grazing-angle dropout beyond this incidence, degrees")
      ->capture_default_str();
  sim->add_option("--edge-threshold", noise.edge_threshold, "depth jump (m) that makes a depth edge, plus --edge-relative * z")
      ->capture_default_str();
  sim->add_option("--edge-relative", noise.edge_relative, "relative part of the depth-edge threshold")->capture_default_str();
  sim->add_option("--edge-dropout", noise.edge_dropout, "probability that a depth-edge pixel drops out")->capture_default_str();
  sim->add_option("--random-dropout", noise.random_dropout, "probability that any pixel drops out")->capture_default_str();
  sim->add_option("--min-range", noise.min_range, "nearest return, m")->capture_default_str();
  sim->add_option("--max-range", noise.max_range, "farthest return, m")->capture_default_str();
  sim->add_option("--table-size", table_size, "half size of the square table, m")->capture_default_str();
  sim->add_flag("--no-table", no_table, "no table (object in free space)");
  sim->add_option("--start-utime", seq_opts.start_utime, "utime of the first frame, microseconds")->capture_default_str();
  sim->add_option("--period-us", seq_opts.period_us, "utime step between frames")->capture_default_str();
  sim->add_option("--first-seq", seq_opts.first_seq, "sequence number of the first frame")->capture_default_str();
  sim->add_option("--format", format, "depth (depth_frame_t) or cloud (point_cloud_t: points in the camera frame, its pose in the world)")->capture_default_str();
  sim->add_flag("--organized", organized, "with --format cloud: keep width x height with NaN for missing pixels");
  sim->add_option("--out", out, "LCM log to write")->required();
  sim->add_option("--channel", channel, "LCM channel (default ROPECAGE_DEPTH, or ROPECAGE_CLOUD for --format cloud)");
  sim->add_option("--png-dir", png_dir, "also write <seq>.png (16-bit depth) + <seq>.yaml per frame and intrinsics.yaml");
  sim->add_option("--pcd-dir", pcd_dir, "with --format cloud: also write <seq>.pcd per frame");
  sim->add_option("--truth-out", truth_out, "write the placed object (world frame, metres) as .off or .ply");

  // ------------------------------------------------------------ import-cloud
  CLI::App* imc = app.add_subcommand("import-cloud", "PCD/PLY clouds to point_cloud_t events");
  imc->footer(
      "Converts PCD/PLY clouds to point_cloud_t events. Sensor pose: the PCD VIEWPOINT (identity for PLY), or a YAML\n"
      "file: {frame_name, utime, seq, sensor_pose: {position: [x,y,z], orientation: [w,x,y,z]}}.");
  std::vector<std::string> cloud_files, pose_files;
  std::string imc_out, imc_channel = kCloudChannel, imc_frame;
  std::int64_t imc_start = 1700000000000000, imc_period = 100000, imc_seq = 0;
  imc->add_option("FILES", cloud_files, "clouds (.pcd .ply), one event each, in this order")->required();
  imc->add_option("--pose", pose_files, "pose/metadata YAML: once for every file, or once per file");
  imc->add_option("--frame-name", imc_frame, "frame name of the points (default: from the YAML, else 'world' when a "
                                             "pose is known, 'camera' when the points are in the sensor frame)");
  imc->add_option("--start-utime", imc_start, "utime of the first cloud (unless its YAML says)")->capture_default_str();
  imc->add_option("--period-us", imc_period, "utime step between clouds")->capture_default_str();
  imc->add_option("--first-seq", imc_seq, "sequence number of the first cloud")->capture_default_str();
  imc->add_option("--out", imc_out, "LCM log to write")->required();
  imc->add_option("--channel", imc_channel, "LCM channel")->capture_default_str();

  // ------------------------------------------------------------ import-depth
  CLI::App* imd = app.add_subcommand("import-depth", "a folder of 16-bit depth PNGs to depth_frame_t events");
  imd->footer(
      "Converts a folder of 16-bit depth PNGs (sorted by name) to depth_frame_t (or point_cloud_t) events.\n"
      "Intrinsics from --intrinsics or DIR/intrinsics.yaml (width, height, fx, fy, cx, cy, depth_scale);\n"
      "optional per-frame sidecars <name>.yaml with utime, seq, frame_name, sensor_pose (as written by --png-dir).");
  std::string depth_dir, intrinsics_yaml, imd_out, imd_channel, imd_format = "depth", imd_frame = "camera";
  std::int64_t imd_start = 1700000000000000, imd_period = 33333;
  bool imd_organized = false;
  imd->add_option("DIR", depth_dir, "folder of .png depth images")->required();
  imd->add_option("--intrinsics", intrinsics_yaml, "intrinsics YAML (default DIR/intrinsics.yaml)");
  imd->add_option("--frame-name", imd_frame, "frame name when a frame has no sidecar")->capture_default_str();
  imd->add_option("--start-utime", imd_start, "utime of the first frame without a sidecar utime")->capture_default_str();
  imd->add_option("--period-us", imd_period, "utime step between frames")->capture_default_str();
  imd->add_option("--format", imd_format, "depth or cloud")->capture_default_str();
  imd->add_flag("--organized", imd_organized, "with --format cloud: organized clouds");
  imd->add_option("--out", imd_out, "LCM log to write")->required();
  imd->add_option("--channel", imd_channel, "LCM channel (default ROPECAGE_DEPTH / ROPECAGE_CLOUD)");

  // ------------------------------------------------------------ info
  CLI::App* info = app.add_subcommand("info", "list the events of an LCM log (channel, utime, type, seq, size)");
  std::string info_log;
  info->add_option("LOG", info_log, "LCM log")->required();

  const std::string first = argc > 1 ? argv[1] : "";
  if (!first.empty() && first[0] != '-' && first != "simulate" && first != "import-cloud" && first != "import-depth" &&
      first != "info") {
    std::cerr << "rc-dataset: unknown subcommand '" << argv[1]
              << "' (known: simulate, import-cloud, import-depth, info; see --help)\n";
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help exits 0; every command-line error is bad input (2).
    return app.exit(e) == 0 ? 0 : 2;
  }

  spdlog::set_default_logger(spdlog::stderr_color_mt("rc-dataset"));
  return core::runTool([&] {
    core::setLogLevel(log_level);
    if (sim->parsed()) {
      checkFormat(format);
      if (!elevations_text.empty() && !heights_text.empty()) throw InputError("give --elevations or --heights, not both");
      if (views < 1) throw InputError("--views must be at least 1 (got " + std::to_string(views) + ")");
      if (!pcd_dir.empty() && format != "cloud") throw InputError("--pcd-dir needs --format cloud");
      if (organized && format != "cloud") throw InputError("--organized needs --format cloud");
      if (!truth_out.empty()) {
        const std::string ext = std::filesystem::path(truth_out).extension().string();
        if (ext != ".off" && ext != ".ply") throw InputError("--truth-out: extension must be .off or .ply (got '" + ext + "')");
      }
      parseImageSize(image_text, k);
      k.validate("camera intrinsics");
      if (!axial_text.empty()) {
        const auto a = parseList(axial_text, "--axial", 3);
        noise.axial_a = a[0];
        noise.axial_b = a[1];
        noise.axial_z0 = a[2];
      }
      if (no_noise) {
        NoiseModel none = NoiseModel::none();
        none.max_incidence_deg = noise.max_incidence_deg;
        none.min_range = noise.min_range;
        none.max_range = noise.max_range;
        noise = none;
      }
      noise.validate();

      Placement placement;
      placement.up = core::parseDirection(up_text, "--up");
      placement.scale = scale;
      placement.size = size;
      placement.yaw_deg = yaw;
      core::TriangleSoup soup;
      if (!mesh_path.empty()) {
        soup = core::loadMesh(mesh_path).soup;
      } else {
        const auto names = core::shapes::testObjectNames();
        if (std::find(names.begin(), names.end(), object) == names.end()) {
          std::string known;
          for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
          throw InputError("unknown built-in object '" + object + "' (known: " + known + ")");
        }
        soup = core::shapes::testObject(object);
        if (up_text != "z") throw InputError("--up applies to --mesh only (built-in objects are upright)");
      }
      soup = placeOnTable(soup, placement);
      if (!truth_out.empty()) core::saveMesh(truth_out, soup);

      TableOptions table;
      table.enabled = !no_table;
      table.half_size = table_size;
      const DepthSimulator simulator(soup, table);
      const core::BoundingBox box = simulator.objectBox();
      Vec3 target = (box.min + box.max) / 2;
      if (!target_text.empty()) {
        const auto t = parseList(target_text, "--target", 3);
        target = Vec3(t[0], t[1], t[2]);
      }
      std::vector<double> heights;
      if (!heights_text.empty()) {
        heights = parseList(heights_text, "--heights");
      } else {
        for (double e : parseList(elevations_text.empty() ? "30" : elevations_text, "--elevations"))
          heights.push_back(heightForElevation(target, radius, e));
      }
      std::vector<Pose> cameras;
      for (size_t c = 0; c < heights.size(); ++c) {
        ViewCircle circle;
        circle.views = views;
        circle.radius = radius;
        circle.height = heights[c];
        circle.azimuth_deg = azimuth + (stagger && c % 2 == 1 ? 180.0 / views : 0.0);
        const auto poses = circleViews(target, circle);
        cameras.insert(cameras.end(), poses.begin(), poses.end());
      }
      seq_opts.seed = seed;
      seq_opts.render.intrinsics = k;
      seq_opts.render.noise = noise;
      seq_opts.render.crop_margin = crop_margin;
      if (seq_opts.period_us < 0) throw InputError("--period-us must not be negative");
      prepareDir(png_dir, "--png-dir");
      prepareDir(pcd_dir, "--pcd-dir");
      core::Stopwatch watch;
      FrameSink sink(out, channelFor(channel, format), format, organized, png_dir, pcd_dir);
      simulateSequence(simulator, cameras, seq_opts, [&](const DepthFrame& f) { sink(f); });
      spdlog::info("rendered and wrote {} views in {:.0f} ms", cameras.size(), watch.elapsedMs());
      sink.finish();
      if (!truth_out.empty()) std::cout << "wrote " << truth_out << " (placed object)\n";
      return 0;
    }
    if (imc->parsed()) {
      if (!pose_files.empty() && pose_files.size() != 1 && pose_files.size() != cloud_files.size())
        throw InputError("--pose: give one YAML for every file or one per file (" + std::to_string(cloud_files.size()) +
                         " files, " + std::to_string(pose_files.size()) + " --pose)");
      if (imc_period < 0) throw InputError("--period-us must not be negative");
      std::vector<View> clouds;
      for (size_t i = 0; i < cloud_files.size(); ++i) {
        const std::string& file = cloud_files[i];
        const std::string ext = std::filesystem::path(file).extension().string();
        if (ext != ".pcd" && ext != ".ply") throw InputError(file + ": unknown cloud format '" + ext + "' (supported: .pcd, .ply)");
        View v = ext == ".pcd" ? readPcd(file) : readPlyCloud(file);
        v.frame_name = imc_frame.empty() ? "world" : imc_frame;
        v.utime = imc_start + static_cast<std::int64_t>(i) * imc_period;
        v.seq = imc_seq + static_cast<std::int64_t>(i);
        if (!pose_files.empty()) applyFrameMeta(v, loadFrameMeta(pose_files.size() == 1 ? pose_files[0] : pose_files[i]));
        clouds.push_back(std::move(v));
      }
      {
        LogWriter log(imc_out);
        for (const auto& c : clouds) log.write(imc_channel, c);
      }
      std::cout << "wrote " << imc_out << ": " << clouds.size() << " cloud" << (clouds.size() == 1 ? "" : "s") << " on "
                << imc_channel << " (" << fileSize(imc_out) << " bytes)\n";
      return 0;
    }
    if (imd->parsed()) {
      checkFormat(imd_format);
      if (imd_organized && imd_format != "cloud") throw InputError("--organized needs --format cloud");
      DepthFolderOptions o;
      o.intrinsics_yaml = intrinsics_yaml;
      o.start_utime = imd_start;
      o.period_us = imd_period;
      o.frame_name = imd_frame;
      const auto frames = importDepthFolder(depth_dir, o);
      FrameSink sink(imd_out, channelFor(imd_channel, imd_format), imd_format, imd_organized, "", "");
      for (const auto& f : frames) sink(f);
      sink.finish();
      return 0;
    }
    if (info->parsed()) {
      const auto events = readLog(info_log);
      std::map<std::string, int> per_channel;
      for (size_t i = 0; i < events.size(); ++i) {
        const LogEvent& e = events[i];
        ++per_channel[e.channel];
        const std::string what = info_log + " event " + std::to_string(i);
        std::cout << "event " << e.eventnum << "  t=" << e.timestamp << "  " << e.channel << "  " << e.type() << "  "
                  << e.data.size() << " bytes";
        if (e.type() == "depth_frame_t") {
          const DepthFrame f = decodeDepthFrame(e, what);
          std::cout << "  seq " << f.seq << "  frame " << f.frame_name << "  " << f.intrinsics.width << "x"
                    << f.intrinsics.height << "  valid " << f.validPixels();
        } else if (e.type() == "point_cloud_t") {
          const View c = decodeView(e, what);
          std::cout << "  seq " << c.seq << "  frame " << c.frame_name << "  " << c.width << "x" << c.height
                    << "  finite " << c.finitePoints() << "  colours " << c.rgb.size();
        }
        std::cout << "\n";
      }
      std::cout << events.size() << " event(s)";
      for (const auto& [ch, n] : per_channel) std::cout << ", " << ch << ": " << n;
      std::cout << ", " << fileSize(info_log) << " bytes\n";
      return 0;
    }
    return 2;
  });
}
