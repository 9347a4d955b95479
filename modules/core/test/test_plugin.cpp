// The plugin loader on plugins built for this test (modules/core/test/plugins/,
// built into ROPECAGE_TEST_PLUGIN_DIR/{good,bad}/). Loaded plugins stay loaded
// for the life of the process, so every test holds whatever order the tests run in.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include "ropecage/core/plugin.hpp"
#include "shapes.hpp"
#include "ropecage/testing/errors.hpp"

namespace fs = std::filesystem;
using namespace ropecage;
using ropecage_test::shapes;

namespace {

const auto message = ropecage::test::inputErrorMessage;

const std::string kDir = ROPECAGE_TEST_PLUGIN_DIR;
const std::string kGood = fs::canonical(kDir + "/good/test_shapes_plugin.so").string();
const std::string kBad = kDir + "/bad";


bool startsWith(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

}  // namespace

TEST(Plugin, LoadsAPluginThatFillsARegistryAndRecordsWhereEachEntryCameFrom) {
  const core::PluginInfo info = core::loadPlugin(kGood);
  EXPECT_EQ(info.path, kGood);
  EXPECT_EQ(info.api_version, ROPECAGE_PLUGIN_API_VERSION);
  EXPECT_EQ(info.registered,
            (std::vector<std::pair<std::string, std::string>>{{"shape", "triangle"}, {"shape", "square"}}));
  const auto square = shapes().create("square", YAML::Load("{size: 2.5}"));
  EXPECT_EQ(square->corners(), 4);
  EXPECT_EQ(square->size(), 2.5);
  EXPECT_EQ(shapes().create("triangle")->size(), 1.0);  // default options
  bool found = false;
  for (const auto& e : shapes().entries())
    if (e.name == "square") {
      found = true;
      EXPECT_EQ(e.origin, kGood);
    }
  EXPECT_TRUE(found);
}

TEST(Plugin, LoadingTheSameFileTwiceLoadsItOnce) {
  core::loadPlugin(kGood);
  const int registrations = ropecage_test::shapesPluginRegistrations();
  EXPECT_EQ(registrations, 1);
  // Again, by another spelling of the same path, and from several threads at once.
  const std::string other = kDir + "/good/../good/./test_shapes_plugin.so";
  EXPECT_EQ(core::loadPlugin(other).path, kGood);
  std::vector<std::thread> threads;
  for (int i = 0; i < 4; ++i)
    threads.emplace_back([] {
      core::loadPlugin(kGood);
      EXPECT_EQ(shapes().create("square")->corners(), 4);
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(ropecage_test::shapesPluginRegistrations(), 1);
  int copies = 0;
  for (const auto& p : core::loadedPlugins()) copies += p.path == kGood;
  EXPECT_EQ(copies, 1);
}

TEST(Plugin, AVersionMismatchNamesBothVersionsAndTheFile) {
  const std::string file = fs::canonical(kBad + "/test_future_plugin.so").string();
  EXPECT_EQ(message([&] { core::loadPlugin(file); }),
            "plugin '" + file + "': built for plugin API version " + std::to_string(ROPECAGE_PLUGIN_API_VERSION + 1) +
                ", but this ropecage has plugin API version " + std::to_string(ROPECAGE_PLUGIN_API_VERSION) +
                " (rebuild the plugin against this ropecage)");
}

TEST(Plugin, AFileWithoutTheEntryPointsIsRejectedWithDlerror) {
  const std::string none = fs::canonical(kBad + "/test_no_symbols_plugin.so").string();
  const std::string e1 = message([&] { core::loadPlugin(none); });
  EXPECT_TRUE(startsWith(e1, "plugin '" + none + "': not a ropecage plugin (no ropecage_plugin_api_version: "))
      << e1;
  EXPECT_NE(e1.find("undefined symbol: ropecage_plugin_api_version"), std::string::npos) << e1;  // dlerror()
  const std::string half = fs::canonical(kBad + "/test_no_register_plugin.so").string();
  const std::string e2 = message([&] { core::loadPlugin(half); });
  EXPECT_TRUE(startsWith(e2, "plugin '" + half + "': not a ropecage plugin (no ropecage_register_plugin: ")) << e2;
  EXPECT_NE(e2.find("undefined symbol: ropecage_register_plugin"), std::string::npos) << e2;
}

TEST(Plugin, AFileThatCannotBeOpenedIsRejectedWithDlerror) {
  const fs::path dir = fs::temp_directory_path() / "ropecage_test_plugin_unloadable";
  fs::create_directories(dir);
  const std::string garbage = fs::canonical(dir).string() + "/garbage.so";
  {
    std::ofstream out(garbage);
    for (int i = 0; i < 20; ++i) out << "this is not an ELF file\n";  // long enough to have a header to reject
  }
  const std::string e1 = message([&] { core::loadPlugin(garbage); });
  EXPECT_TRUE(startsWith(e1, "plugin '" + garbage + "': cannot be opened: " + garbage + ": ")) << e1;
  EXPECT_NE(e1.find("invalid ELF header"), std::string::npos) << e1;  // dlerror()
  const std::string missing = fs::canonical(dir).string() + "/missing.so";
  const std::string e2 = message([&] { core::loadPlugin(missing); });
  EXPECT_TRUE(startsWith(e2, "plugin '" + missing + "': cannot be opened: ")) << e2;
  EXPECT_NE(e2.find("No such file or directory"), std::string::npos) << e2;
  fs::remove_all(dir);
}

TEST(Plugin, APluginThatClashesAddsNothing) {
  core::loadPlugin(kGood);
  const std::string clash = fs::canonical(kBad + "/test_clash_plugin.so").string();
  EXPECT_EQ(message([&] { core::loadPlugin(clash); }),
            "plugin '" + clash + "': shape 'square' is already registered by " + kGood);
  const auto names = shapes().names();
  EXPECT_EQ(std::count(names.begin(), names.end(), "pentagon"), 0);  // committed all at once, or nothing
}

TEST(Plugin, AnUnknownBackEndListsTheKnownOnesAndWhereTheyCameFrom) {
  core::loadPlugin(kGood);
  EXPECT_EQ(message([] { shapes().create("circle"); }),
            "shape: unknown back-end 'circle' (known: square (from " + kGood + "), triangle (from " + kGood + "))");
}

TEST(Plugin, OptionsWithAnUnknownKeyAreRejectedByName) {
  core::loadPlugin(kGood);
  EXPECT_EQ(message([] { shapes().create("square", YAML::Load("{size: 1, colour: red}"), "config: shapes"); }),
            "config: shapes: shape 'square': unknown key 'colour' (known: size)");
  EXPECT_EQ(message([] { shapes().create("square", YAML::Load("{size: -1}")); }),
            "shape 'square': 'size' must be > 0 (got -1)");
}

TEST(Plugin, ExtraPluginsComeFromROPECAGE_PLUGIN_PATHWhenANameIsUnknown) {
  // A directory stands for the *.so files in it; loaded only when a name is missing.
  ASSERT_EQ(setenv("ROPECAGE_PLUGIN_PATH", (kDir + "/good").c_str(), 1), 0);
  EXPECT_EQ(core::extraPluginFiles(), std::vector<std::string>{kGood});
  EXPECT_TRUE(shapes().contains("triangle"));
  EXPECT_EQ(shapes().create("triangle")->corners(), 3);
  ASSERT_EQ(setenv("ROPECAGE_PLUGIN_PATH", "/nonexistent/ropecage/plugins", 1), 0);
  EXPECT_EQ(message([] { core::extraPluginFiles(); }),
            "ROPECAGE_PLUGIN_PATH: '/nonexistent/ropecage/plugins' does not exist");
  unsetenv("ROPECAGE_PLUGIN_PATH");
}

TEST(Plugin, AConfigListsPluginsRelativeToItself) {
  const std::string config = kDir + "/good/../pipeline.yaml";  // need not exist: only its directory counts
  const auto added = core::addConfigPlugins(YAML::Load("[good/test_shapes_plugin.so]"), config);
  EXPECT_EQ(added, std::vector<std::string>{kGood});
  const auto extra = core::extraPluginFiles();
  EXPECT_NE(std::find(extra.begin(), extra.end(), kGood), extra.end());
  EXPECT_EQ(message([&] { core::addConfigPlugins(YAML::Load("[good/missing.so]"), config); }),
            "config: 'plugins[0]': '" + fs::path(kDir + "/good/missing.so").lexically_normal().string() +
                "' does not exist");
  EXPECT_EQ(message([&] { core::addConfigPlugins(YAML::Load("{a: b}"), config); }),
            "config: 'plugins' must be a list of plugin files");
  EXPECT_TRUE(core::addConfigPlugins(YAML::Node{}, config).empty());
}

TEST(Plugin, TheInTreePluginDirectoryIsNextToLibropecageCore) {
  const fs::path dir = core::inTreePluginDir();
  EXPECT_TRUE(dir.is_absolute());
  EXPECT_EQ(dir.filename(), "plugins");
  EXPECT_EQ(dir.parent_path().filename(), "ropecage");
  bool core_there = false;
  for (const auto& e : fs::directory_iterator(dir.parent_path().parent_path()))
    core_there = core_there || startsWith(e.path().filename().string(), "libropecage_core.so");
  EXPECT_TRUE(core_there) << dir;
}

TEST(Plugin, AnInTreeBackEndWhosePluginIsMissingNamesTheFile) {
  core::Registry<ropecage_test::Shape> r("ghost_family", {{"ghost", "ropecage_ghost.so"}});
  const std::string file = core::inTreePluginDir() + "/ropecage_ghost.so";
  const std::string e1 = message([&] { r.create("ghost"); });
  EXPECT_TRUE(startsWith(e1, "plugin '" + file + "': cannot be opened: ")) << e1;
  // An unknown name still lists what is known, and says which in-tree plugin could not be loaded.
  const std::string e2 = message([&] { r.create("wraith"); });
  EXPECT_TRUE(startsWith(e2, "ghost_family: unknown back-end 'wraith' (known: none); plugin '" + file +
                                 "': cannot be opened: "))
      << e2;
}
