// rc-launch — supervisor of an ropecage LCM pipeline.
//
// Starts every stage listed under `stages:` in the pipeline YAML (each as
// `<dir of rc-launch>/<stage> --config <pipeline.yaml>`), prints their output
// line by line with a "[stage]" prefix, restarts a stage that dies (with
// exponential backoff, and says so), and on SIGINT/SIGTERM stops them all
// cleanly: SIGTERM, a grace period, then SIGKILL for any that linger.
// Each stage journals the seq it works on in a directory private to this
// launch (ROPECAGE_JOURNAL_DIR, or --journal-dir), so a restarted stage
// publishes the error status of the input it died on (pipeline/stage.hpp).
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <yaml-cpp/yaml.h>

namespace {

volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }

using Clock = std::chrono::steady_clock;

struct Child {
  std::string name;
  std::vector<std::string> argv;
  pid_t pid = -1;
  int out_fd = -1;  // merged stdout+stderr
  std::string partial;
  int restarts = 0;
  double backoff_s = 0.5;
  Clock::time_point restart_at{};
  bool waiting = false;
};

void say(const std::string& line) {
  std::cout << "[rc-launch] " << line << std::endl;
}

bool start(Child& c) {
  int fds[2];
  if (pipe(fds) != 0) return false;
  const pid_t pid = fork();
  if (pid < 0) {
    close(fds[0]);
    close(fds[1]);
    return false;
  }
  if (pid == 0) {
    setpgid(0, 0);
    dup2(fds[1], STDOUT_FILENO);
    dup2(fds[1], STDERR_FILENO);
    close(fds[0]);
    close(fds[1]);
    std::vector<char*> args;
    for (auto& a : c.argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    std::fprintf(stderr, "cannot execute %s: %s\n", args[0], std::strerror(errno));
    _exit(127);
  }
  close(fds[1]);
  fcntl(fds[0], F_SETFL, O_NONBLOCK);
  c.pid = pid;
  c.out_fd = fds[0];
  c.waiting = false;
  say("started " + c.name + " (pid " + std::to_string(pid) + ")");
  return true;
}

void drain(Child& c, bool flush_partial) {
  if (c.out_fd < 0) return;
  char buf[4096];
  for (;;) {
    const ssize_t n = read(c.out_fd, buf, sizeof buf);
    if (n <= 0) break;
    c.partial.append(buf, static_cast<size_t>(n));
  }
  size_t pos;
  while ((pos = c.partial.find('\n')) != std::string::npos) {
    std::cout << "[" << c.name << "] " << c.partial.substr(0, pos) << '\n';
    c.partial.erase(0, pos + 1);
  }
  if (flush_partial && !c.partial.empty()) {
    std::cout << "[" << c.name << "] " << c.partial << '\n';
    c.partial.clear();
  }
  std::cout.flush();
}

std::string describe(int status) {
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return std::string("was killed by signal ") + strsignal(WTERMSIG(status));
  return "stopped";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rc-launch: start, watch and restart the ropecage LCM stages listed in a pipeline YAML"};
  std::string config;
  std::vector<std::string> only;
  double grace = 3.0, max_backoff = 10.0;
  std::string journal_dir;
  app.add_option("PIPELINE", config, "pipeline YAML (configs/pipeline.yaml)")->required()->check(CLI::ExistingFile);
  app.add_option("--only", only, "start only these stages (default: every stage in the file)");
  app.add_option("--grace", grace, "seconds between SIGTERM and SIGKILL at shutdown")->capture_default_str();
  app.add_option("--max-backoff", max_backoff, "longest wait before restarting a dead stage (s)")->capture_default_str();
  app.add_option("--journal-dir", journal_dir,
                 "directory of the stages' journals, kept at exit (default: $ROPECAGE_JOURNAL_DIR, else a private "
                 "directory under $XDG_RUNTIME_DIR or /tmp, removed at exit)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  std::vector<Child> children;
  const std::string bindir = std::filesystem::canonical("/proc/self/exe").parent_path().string();
  const std::string config_abs = std::filesystem::absolute(config).string();
  try {
    const YAML::Node root = YAML::LoadFile(config);
    const YAML::Node stages = root["stages"];
    if (!stages || !stages.IsMap() || stages.size() == 0) {
      std::cerr << "rc-launch: " << config << " lists no stages (a 'stages:' mapping)\n";
      return 2;
    }
    for (const auto& kv : stages) {
      const std::string name = kv.first.as<std::string>();
      if (!only.empty() && std::find(only.begin(), only.end(), name) == only.end()) continue;
      const std::string exe = bindir + "/" + name;
      if (access(exe.c_str(), X_OK) != 0) {
        std::cerr << "rc-launch: stage '" << name << "' has no executable " << exe << '\n';
        return 2;
      }
      Child c;
      c.name = name;
      c.argv = {exe, "--config", config_abs};
      children.push_back(std::move(c));
    }
  } catch (const YAML::Exception& e) {
    std::cerr << "rc-launch: " << config << ": " << e.what() << '\n';
    return 2;
  }
  if (children.empty()) {
    std::cerr << "rc-launch: no stage selected\n";
    return 2;
  }
  struct sigaction sa{};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  signal(SIGPIPE, SIG_IGN);
  std::string own_journal_dir;  // removed at exit
  if (journal_dir.empty() && std::getenv("ROPECAGE_JOURNAL_DIR")) journal_dir = std::getenv("ROPECAGE_JOURNAL_DIR");
  if (journal_dir.empty()) {
    const char* run = std::getenv("XDG_RUNTIME_DIR");
    std::string templ = std::string(run && *run ? run : "/tmp") + "/ropecage-launch-XXXXXX";
    if (mkdtemp(templ.data())) own_journal_dir = journal_dir = templ;
    else say("cannot create a journal directory: a stage that crashes loses its input's status");
  }
  if (!journal_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(journal_dir, ec);
    if (ec) say("cannot create the journal directory " + journal_dir + ": " + ec.message());
    setenv("ROPECAGE_JOURNAL_DIR", journal_dir.c_str(), 1);
  }
  for (auto& c : children)
    if (!start(c)) say("could not start " + c.name);

  while (!g_stop) {
    std::vector<pollfd> pfd;
    for (auto& c : children)
      if (c.out_fd >= 0) pfd.push_back({c.out_fd, POLLIN, 0});
    poll(pfd.data(), pfd.size(), 100);
    for (auto& c : children) drain(c, false);
    int status = 0;
    pid_t pid;
    while ((pid = waitpid(-1, &status, WNOHANG)) > 0) {
      for (auto& c : children) {
        if (c.pid != pid) continue;
        drain(c, true);
        close(c.out_fd);
        c.out_fd = -1;
        c.pid = -1;
        c.waiting = true;
        c.restart_at = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(c.backoff_s));
        char wait[32];
        std::snprintf(wait, sizeof wait, "%.1f", c.backoff_s);
        say(c.name + " " + describe(status) + "; restarting in " + wait + " s");
        c.backoff_s = std::min(max_backoff, c.backoff_s * 2);
      }
    }
    for (auto& c : children) {
      if (c.waiting && Clock::now() >= c.restart_at && !g_stop) {
        ++c.restarts;
        say("restarting " + c.name + " (restart " + std::to_string(c.restarts) + ")");
        start(c);
      }
      // A stage that has run for a while has its backoff reset.
      if (!c.waiting && c.pid > 0 && c.backoff_s > 0.5 && Clock::now() > c.restart_at + std::chrono::seconds(30))
        c.backoff_s = 0.5;
    }
  }

  say("shutting down");
  for (auto& c : children)
    if (c.pid > 0) kill(c.pid, SIGTERM);
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(grace));
  auto alive = [&] {
    int n = 0;
    for (auto& c : children) n += c.pid > 0;
    return n;
  };
  while (alive() > 0 && Clock::now() < deadline) {
    int status = 0;
    pid_t pid;
    while ((pid = waitpid(-1, &status, WNOHANG)) > 0)
      for (auto& c : children)
        if (c.pid == pid) {
          drain(c, true);
          say(c.name + " " + describe(status));
          c.pid = -1;
        }
    for (auto& c : children) drain(c, false);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (auto& c : children)
    if (c.pid > 0) {
      say(c.name + " did not stop within the grace period: SIGKILL");
      kill(c.pid, SIGKILL);
      waitpid(c.pid, nullptr, 0);
      drain(c, true);
    }
  if (!own_journal_dir.empty()) {
    std::error_code ec;
    std::filesystem::remove_all(own_journal_dir, ec);
  }
  say("stopped");
  return 0;
}
