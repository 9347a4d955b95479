// Headless Chromium screenshots (browser.hpp).
#include "ropecage/report/browser.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "ropecage/core/log.hpp"

extern char** environ;

namespace ropecage::report {

namespace fs = std::filesystem;
using core::InputError;

namespace {

bool executable(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(path.c_str(), X_OK) == 0;
}

std::string onPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/local/bin:/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    const std::string candidate = dir + "/" + name;
    if (executable(candidate)) return candidate;
  }
  return "";
}

std::string fileUrl(const fs::path& p, const std::string& fragment) {
  static const char* hex = "0123456789ABCDEF";
  std::string url = "file://";
  for (unsigned char c : p.string()) {
    if (std::isalnum(c) || c == '/' || c == '-' || c == '_' || c == '.' || c == '~') {
      url += static_cast<char>(c);
    } else {
      url += '%';
      url += hex[c >> 4];
      url += hex[c & 15];
    }
  }
  if (!fragment.empty()) url += "#" + fragment;
  return url;
}

// The temporary profile and log, removed on every way out.
struct TempDir {
  fs::path path;
  TempDir() {
    std::string tpl = (fs::temp_directory_path() / "ropecage-chromium-XXXXXX").string();
    if (!::mkdtemp(tpl.data())) throw std::runtime_error(std::string("cannot make a temporary directory: ") + std::strerror(errno));
    path = tpl;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

// Lines like `[123:123:1215/210214.829:INFO:CONSOLE:2] "message", source: file:///…/page.html#still (2)`.
std::vector<std::string> consoleLines(const std::string& log) {
  std::vector<std::string> out;
  std::stringstream in(log);
  std::string line;
  while (std::getline(in, line)) {
    const auto at = line.find(":CONSOLE");
    if (at == std::string::npos) continue;
    const auto close = line.find("] ", at);
    const std::string msg = close == std::string::npos ? line : line.substr(close + 2);
    // ANGLE's own performance notes on SwiftShader (the browser reading the
    // canvas back for the screenshot), not the page's: "GL Driver Message
    // (OpenGL, Performance, …): GPU stall due to ReadPixels".
    if (msg.find("GL Driver Message (OpenGL, Performance") != std::string::npos) continue;
    // The browser's own pages (e.g. "Slow network is detected" from chrome://omnibox-popup when
    // there is no network at all) are not the page either.
    if (msg.find("source: chrome://") != std::string::npos) continue;
    out.push_back(msg);
  }
  return out;
}

std::string tail(const std::string& log, size_t lines) {
  std::vector<std::string> all;
  std::stringstream in(log);
  std::string line;
  while (std::getline(in, line))
    if (!line.empty()) all.push_back(line);
  std::string out;
  for (size_t i = all.size() > lines ? all.size() - lines : 0; i < all.size(); ++i) out += "\n  " + all[i];
  return out;
}

}  // namespace

std::string findBrowser(const std::string& given) {
  std::string chosen = given;
  if (chosen.empty())
    if (const char* env = std::getenv("ROPECAGE_CHROMIUM")) chosen = env;
  if (!chosen.empty()) {
    const std::string path = chosen.find('/') == std::string::npos ? onPath(chosen) : chosen;
    if (path.empty() || !executable(path))
      throw BrowserMissing("chromium not found: '" + chosen +
                           "' is not an executable file (install the Debian package 'chromium')");
    return path;
  }
  for (const char* name : {"chromium", "chromium-browser", "google-chrome"}) {
    const std::string path = onPath(name);
    if (!path.empty()) return path;
  }
  throw BrowserMissing(
      "chromium not found: none of chromium, chromium-browser, google-chrome is on PATH (install the Debian package "
      "'chromium', or name the browser in ROPECAGE_CHROMIUM)");
}

ScreenshotResult screenshot(const std::string& html_path, const std::string& png_path, const BrowserOptions& o) {
  if (o.width < 64 || o.width > 8192 || o.height < 64 || o.height > 8192)
    throw InputError("screenshot: window size must be within [64, 8192] pixels (got " + std::to_string(o.width) + "x" +
                     std::to_string(o.height) + ")");
  if (o.virtual_time_budget_ms < 0 || o.virtual_time_budget_ms > 600000)
    throw InputError("screenshot: virtual_time_budget_ms must be in [0, 600000] (got " +
                     std::to_string(o.virtual_time_budget_ms) + ")");
  if (!(o.timeout_s > 0 && o.timeout_s <= 3600))
    throw InputError("screenshot: timeout_s must be in (0, 3600] (got " + std::to_string(o.timeout_s) + ")");
  ScreenshotResult r;
  r.executable = findBrowser(o.executable);
  std::error_code ec;
  const fs::path page = fs::absolute(html_path, ec);
  if (ec || !fs::is_regular_file(page)) throw InputError(html_path + ": no such page");
  const fs::path png = fs::absolute(png_path, ec);
  {
    std::ofstream probe(png, std::ios::binary | std::ios::app);
    if (!probe) throw InputError(png_path + ": cannot open the file for writing");
  }
  fs::remove(png, ec);  // so a PNG after the run is this run's

  TempDir tmp;
  const std::string log_path = (tmp.path / "browser.log").string();
  std::vector<std::string> args{r.executable,
                                "--headless",
                                "--no-sandbox",
                                "--disable-gpu",
                                "--use-angle=swiftshader",
                                "--enable-unsafe-swiftshader",
                                "--disable-quic",
                                "--no-first-run",
                                "--no-default-browser-check",
                                "--disable-background-networking",
                                "--disable-component-update",
                                "--disable-sync",
                                "--disable-extensions",
                                "--hide-scrollbars",
                                "--mute-audio",
                                "--user-data-dir=" + (tmp.path / "profile").string(),
                                "--enable-logging=stderr",
                                "--v=0",
                                "--window-size=" + std::to_string(o.width) + "," + std::to_string(o.height),
                                "--virtual-time-budget=" + std::to_string(o.virtual_time_budget_ms),
                                "--screenshot=" + png.string(),
                                fileUrl(page, o.fragment)};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t fa;
  posix_spawnattr_t attr;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);  // its own group: one kill reaches every helper process
  pid_t pid = -1;
  core::Stopwatch sw;
  const int rc = posix_spawn(&pid, r.executable.c_str(), &fa, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) throw std::runtime_error("cannot start " + r.executable + ": " + std::strerror(rc));

  // Wait for the browser to exit without reaping it (WNOWAIT): while it is a
  // zombie its pid, and so its process group id, cannot be reused, so the
  // group kill below reaches only its helpers. Then reap it.
  bool timed_out = false;
  for (;;) {
    siginfo_t info{};
    const int w = ::waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT);
    if (w < 0 && errno != EINTR) throw std::runtime_error(std::string("waitid: ") + std::strerror(errno));
    if (w == 0 && info.si_pid == pid) break;
    if (sw.elapsedMs() > o.timeout_s * 1000) {
      timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ::kill(-pid, SIGKILL);  // on timeout the browser too; else helpers left behind, if any (ESRCH when none)
  int wstatus = 0;
  while (::waitpid(pid, &wstatus, 0) < 0 && errno == EINTR) {
  }
  r.elapsed_ms = sw.elapsedMs();

  std::string log;
  {
    std::ifstream in(log_path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    log = ss.str();
  }
  r.console = consoleLines(log);
  if (timed_out)
    throw std::runtime_error(r.executable + " did not finish within " + std::to_string(o.timeout_s) + " s; its last lines:" +
                             tail(log, 8));
  if (!WIFEXITED(wstatus) || WEXITSTATUS(wstatus) != 0)
    throw std::runtime_error(r.executable + " failed (" +
                             (WIFEXITED(wstatus) ? "exit code " + std::to_string(WEXITSTATUS(wstatus))
                                                 : "signal " + std::to_string(WTERMSIG(wstatus))) +
                             "); its last lines:" + tail(log, 8));
  if (!fs::is_regular_file(png, ec) || fs::file_size(png, ec) == 0)
    throw std::runtime_error(r.executable + " wrote no screenshot to " + png.string() + "; its last lines:" + tail(log, 8));
  if (o.fail_on_console && !r.console.empty()) {
    std::string msg = "the page logged " + std::to_string(r.console.size()) + " console message(s) in " + r.executable + ":";
    for (size_t i = 0; i < r.console.size() && i < 10; ++i) msg += "\n  " + r.console[i];
    throw std::runtime_error(msg);
  }
  return r;
}

}  // namespace ropecage::report
