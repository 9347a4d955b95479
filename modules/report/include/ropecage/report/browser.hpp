// ropecage/report/browser.hpp — a PNG of a result page, taken by headless
// Chromium (Debian package `chromium`) with WebGL on SwiftShader, the CPU
// Vulkan/GL implementation Chromium ships, so no GPU or display is needed.
//
// The browser runs as
//   chromium --headless --no-sandbox --disable-gpu --use-angle=swiftshader
//     --enable-unsafe-swiftshader --disable-quic --no-first-run
//     --disable-background-networking --disable-component-update --disable-sync
//     --hide-scrollbars --user-data-dir=<fresh temporary directory>
//     --enable-logging=stderr --v=0 --window-size=W,H
//     --virtual-time-budget=MS --screenshot=PNG file://PAGE#still
// (measured on Chromium 156, Debian 12: `--use-gl=swiftshader` gives no WebGL
// context at all; without `--enable-unsafe-swiftshader` Chromium falls back
// to SwiftShader but logs a deprecation error). The browser gets its own
// process group and a fresh profile, both removed afterwards; nothing is
// fetched from the network (the page is self-contained, and the flags turn
// off every background request).
#pragma once

#include <string>
#include <vector>

#include "ropecage/core/mesh.hpp"  // core::InputError

namespace ropecage::report {

/// Chromium is not installed (or the given executable does not exist). An
/// InputError, so command-line tools exit with 2 and this message.
class BrowserMissing : public core::InputError {
 public:
  using core::InputError::InputError;
};

struct BrowserOptions {
  /// The browser executable; "" = $ROPECAGE_CHROMIUM, else the first of
  /// chromium, chromium-browser, google-chrome on PATH.
  std::string executable;
  int width = 1600;   ///< window (and screenshot) width in pixels, in [64, 8192]
  int height = 800;   ///< window height in pixels, in [64, 8192]
  /// Virtual time the page gets before the screenshot (ms; the page draws
  /// synchronously on load, so this only bounds it). In [0, 600000].
  int virtual_time_budget_ms = 5000;
  /// Wall-clock limit for the browser (s); it is killed after it. In (0, 3600].
  double timeout_s = 120;
  /// URL fragment: "still" = the figure (page.hpp); "" = the interactive page.
  std::string fragment = "still";
  /// Fail (std::runtime_error) when the page logged anything to the console:
  /// the viewer logs nothing unless something is wrong. (ANGLE's own
  /// "GL Driver Message (OpenGL, Performance, …)" lines, which SwiftShader
  /// emits when the browser reads the canvas back, and lines from the
  /// browser's own chrome:// pages are not the page's and are left out of
  /// `console`.)
  bool fail_on_console = true;
};

struct ScreenshotResult {
  std::string executable;             ///< the browser that ran
  std::vector<std::string> console;   ///< what the page logged ("message (source:line)"), in order
  double elapsed_ms = 0;              ///< wall clock of the browser run
};

/// The browser executable that `options.executable` names or the search
/// finds. Throws BrowserMissing: "chromium not found: … (install the Debian
/// package 'chromium')".
std::string findBrowser(const std::string& executable = "");

/// Renders `html_path` (any path; made absolute) into `png_path`. Throws
/// core::InputError on invalid options, a missing page, or when the PNG
/// cannot be written there; BrowserMissing without a browser;
/// std::runtime_error when the browser fails, times out, writes no PNG, or
/// (with fail_on_console) the page logged something — with the browser's
/// last lines or the console lines in the message.
ScreenshotResult screenshot(const std::string& html_path, const std::string& png_path,
                            const BrowserOptions& options = {});

}  // namespace ropecage::report
