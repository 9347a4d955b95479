// ropecage/report/page.hpp — one self-contained HTML page that shows a
// planning result: the mesh, the rings (coloured by cage kind, like Fig. 6 of
// Kwok et al., "Rope Caging and Grasping", ICRA 2016) and the grasps (like
// their Fig. 8), the support plane and, for real captures, the input points.
//
// In: a result in the format rc-plan writes (docs/output-format.md;
// `components[].rings[]`, `components[].grasps[]`, `up`, `gripper`,
// `reconstruction`), the planned mesh(es) and optionally the input points.
// Out: one HTML file with three.js (Debian's libjs-three, r111) and its
// OrbitControls inlined at build time, the data as JSON in a <script> element
// (mesh, rings and points as base64 float32 / uint16 or uint32 arrays; rings
// through fewer points, PageOptions::ring_tolerance), no network access and no
// other file: it opens from file:// in any WebGL browser.
//
// What the page draws, and the contract the browser tests check:
//   * the meshes (Phong-shaded; decimated for display above
//     max_display_triangles), the support plane (a grid at the
//     reconstruction's ground height, else the lowest component ground, along
//     `up`), the input points (toggle);
//   * every ring of every component as a tube, coloured by `cage`: "linked"
//     green, "waist" orange, "none" grey (the older spellings "topological",
//     "length", "unknown" are accepted; a ring without `cage` gets its kind
//     from `simple` / `separating`); length, rank (1-based position in its
//     component, the paper's order) and escape margin on hover;
//   * grasps with a ring sample (`sample` ≥ 0) as palm box, two fingers
//     (base → knuckle → fingertip, the closed-finger model of
//     grasp/planner.hpp) and approach arrow, plus the `hand_loop` when the
//     result has one, else the lines from the hand to the fingertips and the
//     ring point. Accepted ones (best first): the 3 best on distinct rings at
//     first, or the best of each ring, or all; rejected ones behind a toggle.
//     Each is built when first shown. A candidate with sample −1 (a ring
//     rejected as a whole) is listed with its reason but not drawn;
//   * beside it a table of rings and one of grasps (with the reason of each
//     rejection); clicking a row highlights that ring or grasp and frames it;
//     a component selector when there are several (one mesh per component,
//     e.g. rc-collect's frames, which overlap: one component at a time).
// It writes what it drew into `<div id="rc-status">`: data-rings,
// data-rings-{linked,waist,none}, data-grasps (listed), data-grasps-drawable,
// data-grasps-drawn (built so far), data-grasps-undrawn, data-grasps-accepted,
// data-triangles, data-points, data-webgl, data-errors, data-ready="1" when
// done; every uncaught exception and console error or warning goes into
// `<pre id="rc-errors">` and data-errors. The page logs nothing else.
// URL fragment flags, joined by '&': `still` gives the figure for a
// screenshot (no panel; rings, and beside them — when some grasp is accepted
// — the 3 best accepted grasps on distinct rings; a legend; drawn once, then
// handed to the browser as a plain 2D canvas); `rejected` shows every grasp
// of every component; `grasps=top|best|all|none`; `bare` hides the legend
// and the figure's labels.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ropecage/core/log.hpp"
#include "ropecage/core/mesh.hpp"

namespace ropecage::report {

struct PageOptions {
  /// Shown as the page's title and over the figure; "" = the result's
  /// `input.path`, or its views' names, or "ropecage result".
  std::string title;
  /// Meshes with more triangles are decimated for display by vertex
  /// clustering (decimate.hpp) to about this many, all meshes together
  /// (each gets its share by its triangle count, but at least min(its
  /// triangles, 1000)). In [1000, 5'000'000].
  int max_display_triangles = 50000;
  /// More input points than this are thinned to every k-th. In [0, 10'000'000].
  int max_display_points = 100000;
  /// Rings are drawn through fewer points: Douglas–Peucker on the closed
  /// polyline, every dropped point within this fraction of the scene's
  /// bounding-box diagonal (meshes and points) of the drawn polyline (a
  /// tenth of the tube's radius). 0 = every point. In [0, 0.01].
  double ring_tolerance = 1e-3;
};

struct PageResult {
  std::string html;           ///< the page
  int components = 0;         ///< components of the result
  int rings = 0;              ///< rings drawn (all of the result's)
  int grasps = 0;             ///< grasp candidates listed (all of the result's)
  int grasps_drawn = 0;       ///< of them drawn (those with a ring sample)
  int grasps_accepted = 0;
  long mesh_triangles = 0;    ///< triangles of the meshes given
  long display_triangles = 0; ///< triangles in the page
  long points = 0;            ///< input points given (finite ones)
  long display_points = 0;    ///< input points in the page
  core::Timings timings;      ///< read (the result), decimate, encode, assemble (ms)
};

/// Builds the page. `meshes`: the planned mesh (rc-plan: one soup, whose
/// vertex indices the result uses) or one mesh per component; they are
/// drawn as given. `points`: input points in the world frame (e.g. the
/// reconstruction's object cluster), may be empty; non-finite ones are
/// skipped. Throws core::InputError naming the key and the defect when the
/// result is not in rc-plan's format (e.g. "result: components[0].rings[2]
/// .points[5]: expected [x, y, z] of finite numbers"), when a mesh has an
/// index out of range or a non-finite vertex, and on invalid options.
PageResult makePage(const nlohmann::json& result, const std::vector<core::TriangleSoup>& meshes,
                    const std::vector<core::Vec3>& points = {}, const PageOptions& options = {});

/// makePage, then writes the page to `path` (InputError naming the path when
/// it cannot be written).
PageResult writePage(const std::string& path, const nlohmann::json& result,
                     const std::vector<core::TriangleSoup>& meshes, const std::vector<core::Vec3>& points = {},
                     const PageOptions& options = {});

/// Standard base64 (RFC 4648, with padding) of `size` bytes.
std::string base64(const void* data, size_t size);

}  // namespace ropecage::report
