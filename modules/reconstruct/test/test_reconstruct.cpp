#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <thread>
#include <tuple>

#include "ropecage/core/mesh.hpp"
#include "ropecage/core/shapes.hpp"
#include "ropecage/core/validate.hpp"
#include "ropecage/reconstruct/reconstruct.hpp"
#include "ropecage/reconstruct/surface.hpp"
#include "ropecage/sensing/simulator.hpp"
#include "ropecage/sensing/views.hpp"
#include "ropecage/testing/scenes.hpp"

using namespace ropecage;
using core::Vec3;

namespace {

/// The benchmark's sensors (test::qvgaSensors).
sensing::TabletopViews sensors() { return test::qvgaSensors(); }

int genusOf(const std::string& object) { return object == "mug" ? 1 : 0; }

/// Closed, manifold, one component, outward, standing on the ground (when cut there).
void expectGoodMesh(const reconstruct::ReconstructionResult& r, const std::string& what, bool cut = true) {
  const auto report = core::validate(r.mesh);
  ASSERT_TRUE(report.ok()) << what << ": " << report.summary();
  const core::SurfaceMesh mesh(r.mesh.points, r.mesh.triangles);
  EXPECT_EQ(mesh.countComponents(), 1) << what;
  EXPECT_GT(mesh.signedVolume(), 0) << what;
  EXPECT_EQ(r.quality.genus, mesh.genus()) << what;
  EXPECT_EQ(r.quality.vertices, mesh.numVertices()) << what;
  double lo = std::numeric_limits<double>::infinity();
  for (const Vec3& p : r.mesh.points) lo = std::min(lo, r.up.dot(p));
  if (cut) EXPECT_GE(lo, r.ground_height - 1e-6) << what << ": nothing below the ground";
}

}  // namespace

// ---------------------------------------------------------------- ground truth

class GroundTruth : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

TEST_P(GroundTruth, ThreeNoisyViewsGiveAClosedManifoldWithinOnePercent) {
  const auto& [backend, object] = GetParam();
  const auto truth = core::shapes::testObject(object);
  const auto views = sensing::simulateTabletop(truth, sensors());
  reconstruct::ReconstructOptions o;
  o.backend = backend;
  const auto r = reconstruct::reconstructFromViews(views, o);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.status, "ok");
  EXPECT_EQ(r.backend, backend);
  EXPECT_FALSE(r.quality.wrapped) << r.quality.wrap_reason;
  EXPECT_TRUE(r.plane_found);
  EXPECT_GT(r.up.dot(Vec3::UnitZ()), std::cos(0.5 * M_PI / 180));
  EXPECT_NEAR(r.ground_height, 0.0, 0.001);
  expectGoodMesh(r, backend + "/" + object);
  EXPECT_EQ(r.quality.genus, genusOf(object)) << "topology preserved at the default resolution";
  const double diag = core::boundingBox(truth.points).diagonal();
  const double cd = reconstruct::chamferDistance(r.mesh, truth, 20000);
  EXPECT_LE(cd, 0.01 * diag) << "Chamfer " << cd << " m, diagonal " << diag << " m";
  RecordProperty("chamfer_percent_of_diagonal", std::to_string(100 * cd / diag));
  // A flat bottom on the plane: the cut was capped.
  EXPECT_GE(r.quality.cap_loops, 1);
  EXPECT_GT(r.quality.cap_faces, 0);
  EXPECT_GT(r.quality.raw_faces, 0);
  EXPECT_GE(r.quality.repair_passes, 2);
  EXPECT_FALSE(r.quality.self_intersecting);
  EXPECT_GT(r.quality.point_spacing, 0.0);
  // Quality figures and timings are filled in.
  EXPECT_EQ(r.cloud.cluster_sizes.size(), 1u);
  EXPECT_EQ(r.cloud.chosen_cluster, 0);
  EXPECT_EQ(r.timings.steps.front().first, "cloud");
  EXPECT_GT(r.timings.total(), 0.0);
  if (backend == "open3d_poisson") EXPECT_GT(r.quality.trimmed_vertices, 0);
}

INSTANTIATE_TEST_SUITE_P(
    BackendsAndObjects, GroundTruth,
    ::testing::Combine(::testing::Values("pcl_poisson", "open3d_poisson"), ::testing::Values("sphere", "bottle", "mug")),
    [](const auto& info) { return std::get<0>(info.param) + "_" + std::get<1>(info.param); });

TEST(ReconstructFallback, AlphaWrapAlsoMeetsTheBarAndKeepsTheHandle) {
  const auto truth = core::shapes::testObject("mug");
  reconstruct::ReconstructOptions o;
  o.wrap.mode = "always";
  const auto r = reconstruct::reconstructFromViews(sensing::simulateTabletop(truth, sensors()), o);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.status, "ok; alpha wrapped (wrap.mode = always)");
  EXPECT_TRUE(r.quality.wrapped);
  EXPECT_NEAR(r.quality.alpha, 3.0 * r.quality.point_spacing, 1e-12);
  EXPECT_NEAR(r.quality.offset, 0.3 * r.quality.point_spacing, 1e-12);
  expectGoodMesh(r, "wrapped mug");
  EXPECT_EQ(r.quality.genus, 1);
  EXPECT_LE(reconstruct::chamferDistance(r.mesh, truth, 20000), 0.01 * core::boundingBox(truth.points).diagonal());
}

TEST(ReconstructFallback, WithoutTheWrapAnUnclosableSurfaceIsAnErrorNamingTheDefect) {
  reconstruct::ReconstructOptions o;
  o.repair.fill_holes = false;  // the Poisson surface's holes stay open
  o.cut.enabled = false;
  o.wrap.mode = "never";
  const auto r = reconstruct::reconstructFromViews(sensing::simulateTabletop(core::shapes::testObject("sphere"), sensors()), o);
  ASSERT_FALSE(r.ok);
  const std::string prefix = "reconstruction failed: repair could not fix: ";
  EXPECT_EQ(r.error.substr(0, prefix.size()), prefix) << r.error;
  EXPECT_NE(r.error.find("border edges in"), std::string::npos) << r.error;
  EXPECT_TRUE(r.mesh.triangles.empty());
  // The same with the fallback: closed.
  o.wrap.mode = "fallback";
  const auto w = reconstruct::reconstructFromViews(sensing::simulateTabletop(core::shapes::testObject("sphere"), sensors()), o);
  ASSERT_TRUE(w.ok) << w.error;
  EXPECT_TRUE(w.quality.wrapped);
  EXPECT_EQ(w.status.rfind("ok; alpha wrapped (repair could not fix: ", 0), 0u) << w.status;
  expectGoodMesh(w, "wrapped sphere", false);
}

// ---------------------------------------------------------------- real clouds

class RealCloud : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

TEST_P(RealCloud, SingleKinectViewGivesAClosedManifold) {
  const auto& [backend, file] = GetParam();
  const auto views = sensing::loadViews({std::string(ROPECAGE_DATA_DIR) + "/clouds/" + file});
  reconstruct::ReconstructOptions o;
  o.backend = backend;
  // The Washington clouds are object-only crops (no table): up comes from the options.
  o.cloud.up = file == "cup.pcd" ? Vec3(0, -1, 0) : Vec3(0, 0, 1);
  o.cloud.up_given = true;
  const auto r = reconstruct::reconstructFromViews(views, o);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_FALSE(r.plane_found);
  EXPECT_EQ(r.status.rfind("ok; no support plane found (", 0), 0u) << r.status;
  EXPECT_LT((r.up - o.cloud.up).norm(), 1e-12);
  expectGoodMesh(r, backend + "/" + file);
  EXPECT_FALSE(r.quality.self_intersecting);
  // The mesh covers the object's points.
  const auto d = reconstruct::distancesToSurface(r.cloud.points, r.mesh);
  double mean = 0;
  for (double x : d) mean += x;
  // The cup's open top shows its inside; where Poisson tunnels there (no hole is seen through in a
  // single view), the topology guard wraps the points with a larger alpha, which closes the cup's
  // mouth over the inner wall: its points are then up to about a centimetre inside the mesh.
  EXPECT_LT(mean / d.size(), file == "cup.pcd" ? 0.007 : 0.004) << r.status;
}

INSTANTIATE_TEST_SUITE_P(BackendsAndFiles, RealCloud,
                         ::testing::Combine(::testing::Values("pcl_poisson", "open3d_poisson"),
                                            ::testing::Values("coffee_mug_1_4_186.pcd", "cup.pcd")),
                         [](const auto& info) {
                           std::string f = std::get<1>(info.param);
                           return std::get<0>(info.param) + "_" + f.substr(0, f.find('.'));
                         });

// ---------------------------------------------------------------- bad input

TEST(ReconstructBadInput, EachGivesItsDocumentedError) {
  reconstruct::ReconstructOptions o;
  EXPECT_EQ(reconstruct::reconstructFromViews({}, o).error, "no points: the views hold 0 points");
  sensing::View nans;
  nans.points.assign(500, Vec3::Constant(std::numeric_limits<double>::quiet_NaN()));
  const auto rn = reconstruct::reconstructFromViews({nans}, o);
  EXPECT_FALSE(rn.ok);
  EXPECT_EQ(rn.error, "no valid points: all 500 points are NaN or infinite");
  EXPECT_TRUE(rn.mesh.triangles.empty());
  sensing::View few;
  for (int i = 0; i < 99; ++i) few.points.emplace_back(0.001 * (i % 10), 0.001 * (i / 10), 0.5);
  EXPECT_EQ(reconstruct::reconstructFromViews({few}, o).error, "too few points after finite: 99 left, min_points = 100");
  auto setup = sensors();
  setup.noise = sensing::NoiseModel::none();
  const auto table = reconstruct::reconstructFromViews(
      sensing::simulateTabletop(test::speck(), setup), o);
  EXPECT_FALSE(table.ok);
  EXPECT_EQ(table.error.rfind("nothing above the support plane: all ", 0), 0u) << table.error;
  int on_plane = 0;
  for (const auto& f : table.cloud.filters)
    if (f.step == "plane") on_plane = f.in;
  EXPECT_EQ(table.error, "nothing above the support plane: all " + std::to_string(on_plane) + " points are on or below it");
}

TEST(ReconstructBadInput, TwoObjectsWithLargestReconstructTheBiggerOne) {
  const auto big = core::shapes::icosphere(0.05, 4, Vec3(0, 0, 0.05));
  const auto small = core::shapes::icosphere(0.025, 3, Vec3(0.13, 0, 0.025));
  reconstruct::ReconstructOptions o;
  ASSERT_EQ(o.cloud.target, "largest");
  const auto r = reconstruct::reconstructFromViews(sensing::simulateTabletop(core::shapes::concatenate({big, small}), sensors()), o);
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.cloud.cluster_sizes.size(), 2u);
  EXPECT_GT(r.cloud.cluster_sizes[0], 2 * r.cloud.cluster_sizes[1]);
  EXPECT_EQ(r.cloud.chosen_cluster, 0);
  expectGoodMesh(r, "two objects");
  const auto box = core::boundingBox(r.mesh.points);
  EXPECT_LT((0.5 * (box.min + box.max) - Vec3(0, 0, 0.05)).norm(), 0.01);
  EXPECT_LE(reconstruct::chamferDistance(r.mesh, big, 10000), 0.01 * core::boundingBox(big.points).diagonal());
}

TEST(ReconstructBadInput, InvalidOptionsThrowNamingTheOption) {
  reconstruct::ReconstructOptions o;
  o.backend = "meshlab";
  try {
    reconstruct::reconstructFromViews({}, o);
    FAIL() << "no exception";
  } catch (const core::InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("reconstructor: unknown back-end 'meshlab' (known: open3d_poisson (from ", 0),
              0u)
        << e.what();
  }
  o = {};
  o.wrap.mode = "sometimes";
  EXPECT_THROW(reconstruct::validateOptions(o), core::InputError);
  o = {};
  o.trim.density_quantile = 1.0;
  EXPECT_THROW(reconstruct::validateOptions(o), core::InputError);
  o = {};
  o.backend_options = YAML::Load("{depth: 13}");
  EXPECT_THROW(reconstruct::validateOptions(o), core::InputError);
}

// ---------------------------------------------------------------- configuration

TEST(ReconstructConfig, TheShippedYamlHoldsTheDefaults) {
  const auto o = reconstruct::loadReconstructOptions(std::string(ROPECAGE_DATA_DIR) + "/../configs/reconstruct.yaml");
  const reconstruct::ReconstructOptions d;
  EXPECT_EQ(o.backend, d.backend);
  EXPECT_EQ(o.cloud.up, d.cloud.up);
  EXPECT_EQ(o.cloud.min_points, d.cloud.min_points);
  EXPECT_EQ(o.cloud.crop.enabled, d.cloud.crop.enabled);
  EXPECT_EQ(o.cloud.crop.min, d.cloud.crop.min);
  EXPECT_EQ(o.cloud.crop.max, d.cloud.crop.max);
  EXPECT_EQ(o.cloud.voxel_leaf, d.cloud.voxel_leaf);
  EXPECT_EQ(o.cloud.outlier_mean_k, d.cloud.outlier_mean_k);
  EXPECT_EQ(o.cloud.outlier_std_mul, d.cloud.outlier_std_mul);
  EXPECT_EQ(o.cloud.plane.enabled, d.cloud.plane.enabled);
  EXPECT_EQ(o.cloud.plane.distance_threshold, d.cloud.plane.distance_threshold);
  EXPECT_EQ(o.cloud.plane.max_iterations, d.cloud.plane.max_iterations);
  EXPECT_EQ(o.cloud.plane.max_angle_deg, d.cloud.plane.max_angle_deg);
  EXPECT_EQ(o.cloud.plane.min_inliers, d.cloud.plane.min_inliers);
  EXPECT_EQ(o.cloud.plane.min_inlier_fraction, d.cloud.plane.min_inlier_fraction);
  EXPECT_EQ(o.cloud.cluster.tolerance, d.cloud.cluster.tolerance);
  EXPECT_EQ(o.cloud.cluster.min_size, d.cloud.cluster.min_size);
  EXPECT_EQ(o.cloud.cluster.max_size, d.cloud.cluster.max_size);
  EXPECT_EQ(o.cloud.target, d.cloud.target);
  EXPECT_EQ(o.cloud.target_index, d.cloud.target_index);
  EXPECT_EQ(o.cloud.normals.k, d.cloud.normals.k);
  EXPECT_EQ(o.cloud.normals.threads, d.cloud.normals.threads);
  // The back-end's own keys, as the shipped file lists them (the defaults of pcl_poisson).
  const YAML::Node p = o.backend_options;
  EXPECT_EQ(p["depth"].as<int>(), 7);
  EXPECT_EQ(p["scale"].as<double>(), 1.1);
  EXPECT_EQ(p["samples_per_node"].as<double>(), 5.0);
  EXPECT_EQ(p["point_weight"].as<double>(), 4.0);
  EXPECT_EQ(p["threads"].as<int>(), 1);
  EXPECT_EQ(p.size(), 5u);
  EXPECT_EQ(o.trim.density_quantile, d.trim.density_quantile);
  EXPECT_EQ(o.keep_object_component, d.keep_object_component);
  EXPECT_EQ(o.repair.fill_holes, d.repair.fill_holes);
  EXPECT_EQ(o.repair.fair_holes, d.repair.fair_holes);
  EXPECT_EQ(o.repair.max_hole_edges, d.repair.max_hole_edges);
  EXPECT_EQ(o.cut.enabled, d.cut.enabled);
  EXPECT_EQ(o.cut.offset, d.cut.offset);
  EXPECT_EQ(o.wrap.mode, d.wrap.mode);
  EXPECT_EQ(o.wrap.alpha_spacing, d.wrap.alpha_spacing);
  EXPECT_EQ(o.wrap.offset_spacing, d.wrap.offset_spacing);
  EXPECT_EQ(o.wrap.on_self_intersection, d.wrap.on_self_intersection);
}

TEST(ReconstructConfig, RejectsUnknownKeysWrongTypesAndBadValues) {
  const auto dir = std::filesystem::temp_directory_path() / "ropecage_reconstruct_config";
  std::filesystem::create_directories(dir);
  auto load = [&](const std::string& text) {
    const auto path = (dir / "c.yaml").string();
    std::ofstream(path) << text;
    try {
      reconstruct::loadReconstructOptions(path);
    } catch (const core::InputError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(load("poisson:\n  dept: 8\n"),
            "poisson: reconstructor 'pcl_poisson': unknown key 'dept' (known: depth, point_weight, samples_per_node, "
            "scale, threads)");
  EXPECT_EQ(load("poisson:\n  depth: deep\n"), "poisson: reconstructor 'pcl_poisson': 'depth' has the wrong type");
  EXPECT_EQ(load("poisson:\n  backend: [pcl_poisson]\n"), "config: 'poisson.backend' has the wrong type");
  EXPECT_EQ(load("plugins: nothing\n"), "config: 'plugins' must be a list of plugin files");
  EXPECT_EQ(load("cloud:\n  up: [0, 1]\n"), "config: 'cloud.up' must have 3 numbers");
  EXPECT_EQ(load("meshing:\n  depth: 8\n"),
            "config: unknown section 'meshing' (known: cloud, cluster, complete, component, crop, cut, normals, outliers, "
            "plane, plugins, poisson, repair, target, trim, voxel, workspace, wrap)");
  // A section key that is not a scalar (the YAML readers' fuzz findings): an InputError naming the file.
  EXPECT_EQ(load("? [cloud]\n: 1\n").rfind("config: '" + (dir / "c.yaml").string() + "' has a value of the wrong kind: ", 0), 0u)
      << load("? [cloud]\n: 1\n");
  EXPECT_EQ(load("poisson:\n  backend: meshlab\n").rfind("reconstructor: unknown back-end 'meshlab' (known: ", 0), 0u);
  EXPECT_EQ(load("wrap:\n  alpha_spacing: 0\n"), "reconstruct options: wrap.alpha_spacing must be > 0");
  EXPECT_EQ(load("target:\n  choice: nearest\n"),
            "cloud options: target.choice must be largest, nearest_to_view_centre or index (got 'nearest')");
  EXPECT_EQ(load("poisson:\n  backend: open3d_poisson\n  depth: 8\n"), "(accepted)");
  EXPECT_EQ(load(""), "(accepted)");
  std::filesystem::remove_all(dir);
}

TEST(ReconstructDeterminism, TheSameViewsGiveTheSameMesh) {
  const auto views = sensing::simulateTabletop(core::shapes::testObject("bottle"), sensors());
  for (const std::string backend : {"pcl_poisson", "open3d_poisson"}) {
    reconstruct::ReconstructOptions o;
    o.backend = backend;
    const auto a = reconstruct::reconstructFromViews(views, o);
    const auto b = reconstruct::reconstructFromViews(views, o);
    ASSERT_TRUE(a.ok && b.ok) << backend;
    EXPECT_EQ(a.mesh.points, b.mesh.points) << backend;
    EXPECT_EQ(a.mesh.triangles, b.mesh.triangles) << backend;
  }
}

namespace {

/// A 5 cm sphere's cloud (outward normals) that claims to be sparse:
/// 1.1 × 0.17 m / (2 × 1 cm) asks for octree depth 4, at least 5.
sensing::CloudResult sparseSphereCloud() {
  sensing::CloudResult c;
  const int n = 3000;
  const double golden = M_PI * (3 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1 - 2 * (i + 0.5) / n, rho = std::sqrt(1 - z * z);
    const Vec3 u(rho * std::cos(golden * i), rho * std::sin(golden * i), z);
    c.points.push_back(0.05 * u + Vec3(0, 0, 0.05));
    c.normals.push_back(u);
  }
  c.mean_spacing = 0.01;
  c.see_through_holes = 0;
  c.ok = true;
  c.status = "ok";
  return c;
}

}  // namespace

// A small, sparse object gets a shallower octree than configured; the options
// it was given must not change. (Assigning a YAML::Node to a copy writes into
// the node the copy shares: the object's depth became the configured depth of
// the scene's next objects, and two threads doing it raced.)
TEST(ReconstructFromCloud, AShallowerOctreeLeavesTheCallersOptionsAlone) {
  const sensing::CloudResult c = sparseSphereCloud();
  reconstruct::ReconstructOptions o;
  o.complete.mode = "none";
  o.backend_options = YAML::Load("{depth: 8}");
  const auto r = reconstruct::reconstructFromCloud(c, o);
  ASSERT_TRUE(r.ok) << r.error << " / " << r.status;
  EXPECT_EQ(r.quality.octree_depth, 5) << r.status;
  EXPECT_EQ(o.backend_options["depth"].as<int>(), 8);
}

// Two threads, one options struct: each call reads a private deep copy of
// the back-end's options. Before, both read the caller's node, and yaml-cpp
// writes even on a const lookup into a null node (the default options): the
// heap-use-after-free ASan once saw in the scene test. Two threads rarely
// meet in that window (3000 paired calls did not), so the check at the end
// tests the cause itself.
TEST(ReconstructFromCloud, TwoThreadsMayShareOneOptionsStruct) {
  const sensing::CloudResult c = sparseSphereCloud();
  for (const char* yaml : {"", "{depth: 8}"}) {
    SCOPED_TRACE(yaml);
    reconstruct::ReconstructOptions o;
    o.complete.mode = "none";
    if (*yaml) o.backend_options = YAML::Load(yaml);
    const auto alone = reconstruct::reconstructFromCloud(c, o);
    ASSERT_TRUE(alone.ok) << alone.error;
    std::vector<reconstruct::ReconstructionResult> r(2);
    {
      std::vector<std::thread> t;
      for (int k = 0; k < 2; ++k) t.emplace_back([&, k] { r[k] = reconstruct::reconstructFromCloud(c, o); });
      for (auto& th : t) th.join();
    }
    for (const auto& x : r) {
      ASSERT_TRUE(x.ok) << x.error;
      EXPECT_EQ(x.quality.faces, alone.quality.faces);
      EXPECT_EQ(x.quality.octree_depth, alone.quality.octree_depth);
    }
    if (*yaml) EXPECT_EQ(o.backend_options["depth"].as<int>(), 8);
  }
  // What made it a race, checked directly: the call writes nothing into the
  // caller's node. yaml-cpp's const lookup into a default (null) node makes
  // the node first (Node::EnsureNodeExists), after which the node "is"
  // itself; two threads doing that at once freed each other's node.
  reconstruct::ReconstructOptions untouched;
  untouched.complete.mode = "none";
  ASSERT_FALSE(untouched.backend_options.is(untouched.backend_options));  // no node made yet
  sensing::CloudResult failed;
  failed.status = "no cloud";
  EXPECT_FALSE(reconstruct::reconstructFromCloud(failed, untouched).ok);
  EXPECT_TRUE(reconstruct::reconstructFromCloud(c, untouched).ok);
  EXPECT_FALSE(untouched.backend_options.is(untouched.backend_options)) << "the caller's options were written to";
}
