// ropecage/reconstruct/reconstruct.cpp — the stage: cloud step, Poisson
// back-end, trimming, repair, object component, cut and cap, alpha-wrap
// fallback. No PCL, Open3D or CGAL header here.
#include "ropecage/reconstruct/reconstruct.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "ropecage/core/io.hpp"
#include "ropecage/core/validate.hpp"
#include "ropecage/reconstruct/surface.hpp"

namespace ropecage::reconstruct {

using core::InputError;
using core::Stopwatch;
using core::TriangleSoup;

void validateOptions(const ReconstructOptions& o) {
  sensing::validateOptions(o.cloud);
  makeReconstructor(o.backend, o.backend_options);  // unknown name or bad option: InputError naming it
  auto fail = [](const std::string& what) { throw InputError("reconstruct options: " + what); };
  if (!(o.trim.density_quantile >= 0 && o.trim.density_quantile < 1)) fail("trim.density_quantile must be in [0, 1)");
  if (!std::isfinite(o.cut.offset)) fail("cut.offset must be finite");
  if (o.repair.max_hole_edges < 3 || o.repair.max_hole_edges > 1000000)
    fail("repair.max_hole_edges must be in [3, 1000000] (got " + std::to_string(o.repair.max_hole_edges) + ")");
  if (o.wrap.mode != "fallback" && o.wrap.mode != "always" && o.wrap.mode != "never")
    fail("wrap.mode must be fallback, always or never (got '" + o.wrap.mode + "')");
  if (!(o.wrap.alpha_spacing > 0) || !std::isfinite(o.wrap.alpha_spacing)) fail("wrap.alpha_spacing must be > 0");
  if (!(o.wrap.offset_spacing > 0) || !std::isfinite(o.wrap.offset_spacing)) fail("wrap.offset_spacing must be > 0");
}

namespace {

/// Index of the component most of `points` are nearest to (nearest vertex,
/// searched in a hash grid of cell `cell`); 0 when no point is near any.
int objectComponent(const std::vector<core::Component>& comps, const std::vector<Vec3>& points, double cell) {
  if (comps.size() <= 1) return 0;
  struct Entry {
    Vec3 p;
    int comp;
  };
  auto key = [cell](const Vec3& p, int dx, int dy, int dz) {
    const auto ix = static_cast<std::int64_t>(std::floor(p.x() / cell)) + dx;
    const auto iy = static_cast<std::int64_t>(std::floor(p.y() / cell)) + dy;
    const auto iz = static_cast<std::int64_t>(std::floor(p.z() / cell)) + dz;
    return static_cast<std::uint64_t>((ix * 73856093) ^ (iy * 19349663) ^ (iz * 83492791));
  };
  std::unordered_multimap<std::uint64_t, Entry> grid;
  for (std::size_t c = 0; c < comps.size(); ++c)
    for (const Vec3& p : comps[c].soup.points) grid.emplace(key(p, 0, 0, 0), Entry{p, static_cast<int>(c)});
  std::vector<int> votes(comps.size(), 0);
  for (const Vec3& p : points) {
    double best = std::numeric_limits<double>::infinity();
    int who = -1;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          auto range = grid.equal_range(key(p, dx, dy, dz));
          for (auto it = range.first; it != range.second; ++it) {
            const double d = (it->second.p - p).squaredNorm();
            if (d < best) {
              best = d;
              who = it->second.comp;
            }
          }
        }
    if (who >= 0) ++votes[who];
  }
  return static_cast<int>(std::max_element(votes.begin(), votes.end()) - votes.begin());
}

void addRepair(ReconstructionQuality& q, const core::RepairReport& rep) {
  q.holes_filled += rep.holes_filled;
  q.faces_added += rep.faces_added;
  q.degenerate_faces_removed += rep.degenerate_faces_removed;
  q.duplicate_faces_removed += rep.duplicate_faces_removed;
  q.non_manifold_vertices_split += rep.non_manifold_vertices_split;
  q.self_intersecting = rep.self_intersecting;  // of the last pass
  ++q.repair_passes;
}

/// Vertices closer than this fraction of the bounding-box diagonal are merged before repair.
constexpr double kWeldTolerance = 1e-6;

/// Welds vertices closer than `tolerance` and drops the faces that collapse;
/// returns the number of vertices merged away.
int weldTiny(TriangleSoup& soup, double tolerance) {
  const std::size_t before = soup.points.size();
  std::vector<int> used(soup.points.size(), 0);
  for (const auto& t : soup.triangles)
    for (int v : t) used[v] = 1;
  int unused = 0;
  for (int u : used) unused += u ? 0 : 1;
  core::weldVertices(soup, tolerance);
  std::vector<core::Tri> kept;
  kept.reserve(soup.triangles.size());
  for (const auto& t : soup.triangles)
    if (t[0] != t[1] && t[1] != t[2] && t[0] != t[2]) kept.push_back(t);
  soup.triangles = std::move(kept);
  return static_cast<int>(before) - unused - static_cast<int>(soup.points.size());
}

double meanEdge(const TriangleSoup& s) {
  double sum = 0;
  for (const auto& t : s.triangles) sum += (s.points[t[1]] - s.points[t[0]]).norm();
  return s.triangles.empty() ? 0 : sum / static_cast<double>(s.triangles.size());
}

}  // namespace

ReconstructionResult reconstructFromCloud(const sensing::CloudResult& c, const ReconstructOptions& o) {
  validateOptions(o);
  ReconstructionResult r;
  r.cloud = c;
  r.backend = o.backend;
  r.up = c.up;
  r.ground_height = c.ground_height;
  r.plane_found = c.plane_found;
  if (!c.ok) {
    r.error = c.status;
    return r;
  }
  ReconstructionQuality& q = r.quality;
  q.point_spacing = c.mean_spacing;
  std::vector<std::string> notes;
  if (c.status.rfind("ok; ", 0) == 0) notes.push_back(c.status.substr(4));
  const double cut_height = c.ground_height + o.cut.offset;
  const double spacing = c.mean_spacing > 0 ? c.mean_spacing : 0.01 * core::boundingBox(c.points).diagonal();
  Stopwatch sw;
  auto lap = [&](const std::string& step) {
    r.timings.add(step, sw.elapsedMs());
    sw.reset();
  };

  // Keeps the connected component most of the object's points are nearest to.
  auto keepObject = [&](TriangleSoup& soup) {
    if (!o.keep_object_component) return;
    auto comps = core::splitComponents(soup);
    if (comps.size() > 1) {
      const int keep = objectComponent(comps, c.points, std::max(3 * spacing, 2 * meanEdge(soup)));
      q.components_removed += static_cast<int>(comps.size()) - 1;
      soup = std::move(comps[keep].soup);
    }
    lap("component");
  };
  // Object component, cut and cap, second repair (which also checks for
  // self-intersections), validation: from a soup to a closed manifold or an
  // InputError naming what is wrong. `strict`: a self-intersecting result is
  // an error too (when wrap.on_self_intersection).
  auto finish = [&](TriangleSoup soup, bool strict) {
    keepObject(soup);
    if (o.cut.enabled) {
      CutResult cut = cutBelowPlane(soup, r.up, cut_height);
      q.cut_faces_removed += cut.faces_removed;
      q.cut_faces_split += cut.faces_split;
      q.cap_faces += cut.cap_faces;
      q.cap_loops += cut.loops;
      soup = std::move(cut.mesh);
      lap("cut");
    }
    const core::ValidationReport before = core::validate(soup);
    core::RepairReport rep;
    try {
      soup = core::repairMesh(soup, o.repair, &rep);  // throws naming what it could not fix
    } catch (const InputError& e) {
      if (before.ok()) throw;
      throw InputError("after the cut (" + before.summary() + "), " + e.what());
    }
    addRepair(q, rep);
    lap("repair2");
    keepObject(soup);
    const core::ValidationReport check = core::validate(soup);
    if (!check.ok()) throw InputError(check.summary());
    if (strict && rep.self_intersecting && o.wrap.on_self_intersection)
      throw InputError("the repaired surface intersects itself");
    return soup;
  };

  TriangleSoup mesh, best_effort;
  bool closed = false;
  std::string failure;
  SurfaceResult raw;
  try {
    raw = makeReconstructor(o.backend, o.backend_options)->reconstruct(OrientedPoints{c.points, c.normals});
  } catch (const std::exception& e) {
    failure = "back-end " + o.backend + " failed: " + e.what();
  }
  lap("poisson");
  q.raw_vertices = static_cast<int>(raw.mesh.points.size());
  q.raw_faces = static_cast<int>(raw.mesh.triangles.size());
  if (failure.empty() && raw.mesh.triangles.empty()) failure = "back-end " + o.backend + " returned no faces";
  if (failure.empty()) {
    TriangleSoup soup = raw.mesh;
    try {
      if (o.trim.density_quantile > 0 && !raw.densities.empty()) {
        q.trimmed_vertices = trimByDensity(soup, raw.densities, o.trim.density_quantile, &q.trimmed_faces);
        lap("trim");
      }
      best_effort = soup;
      // Marching cubes leaves a few triangles of sub-micrometre size, which
      // validate() calls degenerate and PMP (exact predicates) does not:
      // their vertices are welded first.
      q.vertices_welded = weldTiny(soup, kWeldTolerance * core::boundingBox(soup.points).diagonal());
      core::RepairReport rep;
      soup = core::repairMesh(soup, o.repair, &rep);
      addRepair(q, rep);
      lap("repair");
      best_effort = soup;
      mesh = finish(soup, true);
      closed = true;
    } catch (const std::exception& e) {  // InputError, or a CGAL failure inside PMP
      failure = e.what();
    }
  }

  if (!closed || o.wrap.mode == "always") {
    if (o.wrap.mode == "never") {
      r.error = "reconstruction failed: " + failure;
      return r;
    }
    q.wrap_reason = closed ? "wrap.mode = always" : failure;
    // At least 1/1000 of the object's size: a degenerate spacing must not make the wrap run for ever.
    const double min_alpha = 1e-3 * core::boundingBox(c.points).diagonal();
    q.alpha = std::max(o.wrap.alpha_spacing * spacing, min_alpha);
    q.offset = std::max(o.wrap.offset_spacing * spacing, 0.1 * min_alpha);
    const TriangleSoup& input = !best_effort.triangles.empty() ? best_effort : raw.mesh;
    try {
      TriangleSoup wrapped = alphaWrap(input, c.points, q.alpha, q.offset);
      lap("wrap");
      mesh = finish(std::move(wrapped), false);
      closed = true;
      q.wrapped = true;
      notes.push_back("alpha wrapped (" + q.wrap_reason + ")");
    } catch (const std::exception& e) {
      r.error = "reconstruction failed: " + (failure.empty() ? std::string("wrap.mode = always") : failure) +
                "; alpha wrap: " + e.what();
      return r;
    }
  }

  r.mesh = std::move(mesh);
  q.vertices = static_cast<int>(r.mesh.points.size());
  q.faces = static_cast<int>(r.mesh.triangles.size());
  try {
    q.genus = core::SurfaceMesh(r.mesh.points, r.mesh.triangles).genus();
  } catch (const InputError& e) {
    r.error = std::string("reconstruction failed: ") + e.what();
    r.mesh = {};
    return r;
  }
  lap("validate");
  r.ok = true;
  r.status = "ok";
  for (const auto& n : notes) r.status += "; " + n;
  return r;
}

ReconstructionResult reconstructFromViews(const std::vector<sensing::View>& views, const ReconstructOptions& o) {
  validateOptions(o);
  const sensing::CloudResult c = sensing::processViews(views, o.cloud);
  ReconstructionResult r = reconstructFromCloud(c, o);
  r.timings.steps.insert(r.timings.steps.begin(), {"cloud", c.timings.total()});
  return r;
}

}  // namespace ropecage::reconstruct
