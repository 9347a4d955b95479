// The headless-browser path: a missing browser is a clear InputError; with
// Chromium installed (CI installs it), a real screenshot of a real page.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>

#include "ropecage/core/shapes.hpp"
#include "ropecage/report/browser.hpp"
#include "ropecage/report/page.hpp"

using namespace ropecage;
namespace fs = std::filesystem;

namespace {

std::string missing(const std::function<void()>& f) {
  try {
    f();
  } catch (const report::BrowserMissing& e) {
    return e.what();
  }
  return "(no BrowserMissing)";
}

// Sets an environment variable for one scope.
struct Env {
  std::string name;
  std::optional<std::string> old;
  Env(const std::string& n, const char* value) : name(n) {
    if (const char* v = std::getenv(n.c_str())) old = v;
    if (value)
      ::setenv(n.c_str(), value, 1);
    else
      ::unsetenv(n.c_str());
  }
  ~Env() {
    if (old)
      ::setenv(name.c_str(), old->c_str(), 1);
    else
      ::unsetenv(name.c_str());
  }
};

fs::path tempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("ropecage-test-report-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

bool haveBrowser() {
  try {
    report::findBrowser();
    return true;
  } catch (const report::BrowserMissing&) {
    return false;
  }
}

// Width and height from a PNG's IHDR chunk (0, 0 if it is not a PNG).
std::pair<int, int> pngSize(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  unsigned char h[24] = {};
  in.read(reinterpret_cast<char*>(h), 24);
  const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (!in || std::memcmp(h, sig, 8) != 0 || std::memcmp(h + 12, "IHDR", 4) != 0) return {0, 0};
  auto be = [&](int o) { return (h[o] << 24) | (h[o + 1] << 16) | (h[o + 2] << 8) | h[o + 3]; };
  return {be(16), be(20)};
}

}  // namespace

TEST(Browser, MissingBrowserIsAClearInputError) {
  Env env("ROPECAGE_CHROMIUM", nullptr);
  EXPECT_EQ(missing([] { report::findBrowser("/nonexistent/chromium"); }),
            "chromium not found: '/nonexistent/chromium' is not an executable file (install the Debian package "
            "'chromium')");
  {
    Env path("PATH", "/nonexistent");
    EXPECT_EQ(missing([] { report::findBrowser(); }),
              "chromium not found: none of chromium, chromium-browser, google-chrome is on PATH (install the Debian "
              "package 'chromium', or name the browser in ROPECAGE_CHROMIUM)");
  }
  {
    Env chosen("ROPECAGE_CHROMIUM", "/nonexistent/chrome");
    EXPECT_EQ(missing([] { report::findBrowser(); }),
              "chromium not found: '/nonexistent/chrome' is not an executable file (install the Debian package "
              "'chromium')");
  }
  // BrowserMissing is an InputError: command-line tools exit 2 with it.
  EXPECT_THROW(report::findBrowser("/nonexistent/chromium"), core::InputError);
}

TEST(Browser, RejectsBadOptionsAndAMissingPage) {
  report::BrowserOptions o;
  o.width = 10;
  try {
    report::screenshot("x.html", "x.png", o);
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_STREQ(e.what(), "screenshot: window size must be within [64, 8192] pixels (got 10x800)");
  }
  if (!haveBrowser()) GTEST_SKIP() << "chromium not installed";
  try {
    report::screenshot("/nonexistent/page.html", "x.png");
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/page.html: no such page");
  }
}

TEST(Browser, ScreenshotOfARealPage) {
  if (!haveBrowser()) GTEST_SKIP() << "chromium not installed";
  const auto dir = tempDir("shot");
  const nlohmann::json result{{"up", {0, 0, 1}}, {"components", nlohmann::json::array()}};
  report::writePage((dir / "p.html").string(), result, {core::shapes::icosphere(0.1, 2)});
  report::BrowserOptions o;
  o.width = 320;
  o.height = 200;
  fs::create_directories(dir / "tmp");
  {
    Env tmp("TMPDIR", (dir / "tmp").c_str());
    const auto r = report::screenshot((dir / "p.html").string(), (dir / "p.png").string(), o);
    EXPECT_TRUE(r.console.empty());
  }
  EXPECT_EQ(pngSize(dir / "p.png"), std::make_pair(320, 200));
  EXPECT_TRUE(fs::is_empty(dir / "tmp")) << "the browser's temporary profile was left behind";
  fs::remove_all(dir);
}

TEST(Browser, APageThatLogsFailsTheScreenshot) {
  if (!haveBrowser()) GTEST_SKIP() << "chromium not installed";
  const auto dir = tempDir("console");
  {
    std::ofstream(dir / "bad.html") << "<html><body><script>console.log('something is wrong'); undefinedCall();</script>"
                                       "</body></html>";
  }
  try {
    report::screenshot((dir / "bad.html").string(), (dir / "bad.png").string());
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    FAIL() << e.what();
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("the page logged 2 console message(s)"), std::string::npos) << m;
    EXPECT_NE(m.find("something is wrong"), std::string::npos) << m;
    EXPECT_NE(m.find("undefinedCall is not defined"), std::string::npos) << m;
  }
  fs::remove_all(dir);
}

TEST(Browser, GraspsWithAHandLoopDrawCleanly) {
  if (!haveBrowser()) GTEST_SKIP() << "chromium not installed";
  // One ring around a sphere's equator and one accepted grasp with a hand
  // loop (issue 11's output); the figure, and the page with it selected.
  nlohmann::json ring{{"cage", "waist"}, {"length", 2 * M_PI * 0.1}, {"escape_margin", 0.0}, {"points", nlohmann::json::array()}};
  for (int i = 0; i < 32; ++i)
    ring["points"].push_back({0.1 * std::cos(2 * M_PI * i / 32), 0.1 * std::sin(2 * M_PI * i / 32), 0.0});
  const nlohmann::json grasp{{"ring", 0}, {"sample", 0}, {"accepted", true}, {"score", 1.0},
                             {"position", {0.15, 0, 0}}, {"rotation", {{-1, 0, 0}, {0, -1, 0}, {0, 0, 1}}},
                             {"fingertips", {{0.05, -0.05, 0}, {0.05, 0.05, 0}}},
                             {"hand_loop", {{0.15, -0.05, 0}, {0.05, -0.05, 0}, {0.05, 0.05, 0}, {0.15, 0.05, 0}}}};
  nlohmann::json result{{"up", {0, 0, 1}}, {"components", {{{"rings", {ring}}, {"grasps", {grasp}}}}}};
  const auto dir = tempDir("loop");
  report::writePage((dir / "p.html").string(), result, {core::shapes::icosphere(0.1, 3)});
  report::BrowserOptions o;
  o.width = 400;
  o.height = 200;
  for (const char* fragment : {"still", "select=grasp:0:0", "rejected&probe"}) {
    o.fragment = fragment;
    EXPECT_NO_THROW(report::screenshot((dir / "p.html").string(), (dir / "p.png").string(), o)) << fragment;
  }
  fs::remove_all(dir);
}

TEST(Browser, AHangingPageIsKilledAtTheTimeout) {
  if (!haveBrowser()) GTEST_SKIP() << "chromium not installed";
  const auto dir = tempDir("hang");
  { std::ofstream(dir / "hang.html") << "<html><body><script>for (;;) {}</script></body></html>"; }
  report::BrowserOptions o;
  o.timeout_s = 3;
  try {
    report::screenshot((dir / "hang.html").string(), (dir / "hang.png").string(), o);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("did not finish within 3"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "hang.png"));
  fs::remove_all(dir);
}
