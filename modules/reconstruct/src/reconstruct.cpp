// ropecage/reconstruct/reconstruct.cpp — the stage: cloud step, Poisson
// back-end, trimming, repair, object component, cut and cap, alpha-wrap
// fallback. No PCL, Open3D or CGAL header here.
#include "ropecage/reconstruct/reconstruct.hpp"

#include <algorithm>
#include <cmath>
#include <array>
#include <atomic>
#include <limits>
#include <thread>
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
  if (!(o.trim.max_distance_spacing >= 0) || !std::isfinite(o.trim.max_distance_spacing))
    fail("trim.max_distance_spacing must be >= 0");
  if (!std::isfinite(o.cut.offset)) fail("cut.offset must be finite");
  if (o.repair.max_hole_edges < 3 || o.repair.max_hole_edges > 1000000)
    fail("repair.max_hole_edges must be in [3, 1000000] (got " + std::to_string(o.repair.max_hole_edges) + ")");
  if (o.wrap.mode != "fallback" && o.wrap.mode != "always" && o.wrap.mode != "never")
    fail("wrap.mode must be fallback, always or never (got '" + o.wrap.mode + "')");
  if (!(o.wrap.alpha_spacing > 0) || !std::isfinite(o.wrap.alpha_spacing)) fail("wrap.alpha_spacing must be > 0");
  if (!(o.wrap.offset_spacing > 0) || !(o.wrap.offset_spacing <= 2)) fail("wrap.offset_spacing must be in (0, 2]");
  if (o.wrap.below_points < 0) fail("wrap.below_points must be >= 0");
  if (o.complete.mode != "auto" && o.complete.mode != "mirror" && o.complete.mode != "none")
    fail("complete.mode must be auto, mirror or none (got '" + o.complete.mode + "')");
  if (!(o.complete.silhouette_fraction > 0 && o.complete.silhouette_fraction <= 0.5))
    fail("complete.silhouette_fraction must be in (0, 0.5]");
  if (!(o.poisson_cell_spacing >= 0) || !std::isfinite(o.poisson_cell_spacing)) fail("component.poisson_cell_spacing must be >= 0");
  if (o.topology_retries < 0) fail("component.topology_retries must be >= 0");
  if (!(o.complete.min_half_depth >= 0) || !std::isfinite(o.complete.min_half_depth))
    fail("complete.min_half_depth must be >= 0");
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

/// The seen points and their mirror images about the plane that contains
/// `up` and is perpendicular to the horizontal view direction d (Bohg et
/// al., ICRA 2011). The plane's depth along d is the median depth of the
/// silhouette (the points in the outer `silhouette_fraction` of the lateral
/// range on either side: for a round object, its axis), but at least
/// `min_half_depth` × the lateral half-width behind the nearest point (an
/// object seen face-on keeps a thickness). Returns the input when d is
/// (nearly) along up.
OrientedPoints mirrorBack(const sensing::CloudResult& c, const CompleteOptions& o, int* added) {
  OrientedPoints out{c.points, c.normals};
  *added = 0;
  if (c.points.size() < 3) return out;
  const Vec3 up = c.up.normalized();
  Vec3 centroid = Vec3::Zero();
  for (const Vec3& p : c.points) centroid += p;
  centroid /= static_cast<double>(c.points.size());
  Vec3 sensor = Vec3::Zero();
  if (!c.sensor_origins.empty()) {
    for (int v : c.view_of_point) sensor += c.sensor_origins[v];
    sensor /= static_cast<double>(c.view_of_point.size());
  }
  Vec3 d = centroid - sensor;
  d -= d.dot(up) * up;
  if (!(d.norm() > 1e-9)) return out;
  d.normalize();
  const Vec3 e = up.cross(d).normalized();  // lateral
  std::vector<double> depth(c.points.size()), lateral(c.points.size());
  double lo = std::numeric_limits<double>::infinity(), hi = -lo, nearest = lo;
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    depth[i] = d.dot(c.points[i] - centroid);
    lateral[i] = e.dot(c.points[i] - centroid);
    lo = std::min(lo, lateral[i]);
    hi = std::max(hi, lateral[i]);
    nearest = std::min(nearest, depth[i]);
  }
  const double band = o.silhouette_fraction * (hi - lo);
  std::vector<double> sil;
  for (std::size_t i = 0; i < c.points.size(); ++i)
    if (lateral[i] <= lo + band || lateral[i] >= hi - band) sil.push_back(depth[i]);
  std::nth_element(sil.begin(), sil.begin() + sil.size() / 2, sil.end());
  const double s = std::max(sil[sil.size() / 2], nearest + o.min_half_depth * 0.5 * (hi - lo));
  // Points closer to the mirror plane than `gap` (the silhouette, and anything behind the plane) are
  // not mirrored: their images would lie on or in front of the seen surface, and two noisy sheets that
  // close together make Poisson tunnel between them.
  const double gap = 2.0 * std::max(c.mean_spacing, 1e-4);
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    if (s - depth[i] < gap) continue;
    // p' = p + 2 (s − depth) d; n' = n − 2 (n·d) d.
    out.points.push_back(c.points[i] + 2.0 * (s - depth[i]) * d);
    out.normals.push_back(c.normals[i] - 2.0 * c.normals[i].dot(d) * d);
    ++*added;
  }
  return out;
}

/// Removes the faces with a vertex farther than `max_distance` from every
/// point of `points` (the surface a Poisson solve extrapolates where nothing
/// was sampled: the balloon beyond a single view's outline); returns the
/// faces removed. Unused vertices stay (repair drops them).
int trimUnsupported(TriangleSoup& soup, const std::vector<Vec3>& points, double max_distance) {
  if (points.empty() || !(max_distance > 0)) return 0;
  const double cell = max_distance;
  auto key = [cell](const Vec3& p) {
    return std::array<std::int64_t, 3>{static_cast<std::int64_t>(std::floor(p.x() / cell)),
                                       static_cast<std::int64_t>(std::floor(p.y() / cell)),
                                       static_cast<std::int64_t>(std::floor(p.z() / cell))};
  };
  auto hash = [](const std::array<std::int64_t, 3>& k) {
    return static_cast<std::uint64_t>((k[0] * 73856093) ^ (k[1] * 19349663) ^ (k[2] * 83492791));
  };
  std::unordered_multimap<std::uint64_t, Vec3> grid;
  grid.reserve(points.size());
  for (const Vec3& p : points) grid.emplace(hash(key(p)), p);
  const double d2 = max_distance * max_distance;
  std::vector<char> near(soup.points.size(), 0);
  for (std::size_t v = 0; v < soup.points.size(); ++v) {
    const auto k = key(soup.points[v]);
    for (int dz = -1; dz <= 1 && !near[v]; ++dz)
      for (int dy = -1; dy <= 1 && !near[v]; ++dy)
        for (int dx = -1; dx <= 1 && !near[v]; ++dx) {
          auto range = grid.equal_range(hash({k[0] + dx, k[1] + dy, k[2] + dz}));
          for (auto it = range.first; it != range.second; ++it)
            if ((it->second - soup.points[v]).squaredNorm() <= d2) {
              near[v] = 1;
              break;
            }
        }
  }
  std::vector<core::Tri> kept;
  kept.reserve(soup.triangles.size());
  for (const auto& t : soup.triangles)
    if (near[t[0]] && near[t[1]] && near[t[2]]) kept.push_back(t);
  const int removed = static_cast<int>(soup.triangles.size() - kept.size());
  soup.triangles = std::move(kept);
  return removed;
}

bool singleView(const sensing::CloudResult& c) {
  for (int v : c.view_of_point)
    if (v != c.view_of_point.front()) return false;
  return true;
}

double meanEdge(const TriangleSoup& s) {
  double sum = 0;
  for (const auto& t : s.triangles) sum += (s.points[t[1]] - s.points[t[0]]).norm();
  return s.triangles.empty() ? 0 : sum / static_cast<double>(s.triangles.size());
}

}  // namespace

namespace {

ReconstructionResult reconstructOnce(const sensing::CloudResult& c, const ReconstructOptions& o) {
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
  OrientedPoints input_points{c.points, c.normals};
  if (o.complete.mode == "mirror" || (o.complete.mode == "auto" && singleView(c))) {
    input_points = mirrorBack(c, o.complete, &q.mirrored_points);
    q.mirrored = q.mirrored_points > 0;
    if (q.mirrored) notes.push_back("back mirrored (single view)");
    lap("complete");
  }
  // No surface back-end when only the points are wrapped, or when the object has too few points
  // for Poisson to be any better than the wrap (small, far objects).
  const bool small = o.wrap.mode != "never" && static_cast<int>(c.points.size()) < o.wrap.below_points;
  const bool wrap_points_only = (o.wrap.mode == "always" && o.wrap.points_only) || small;
  try {
    if (!wrap_points_only) raw = makeReconstructor(o.backend, o.backend_options)->reconstruct(input_points);
  } catch (const std::exception& e) {
    failure = "back-end " + o.backend + " failed: " + e.what();
  }
  lap("poisson");
  q.raw_vertices = static_cast<int>(raw.mesh.points.size());
  q.raw_faces = static_cast<int>(raw.mesh.triangles.size());
  if (failure.empty() && raw.mesh.triangles.empty() && !wrap_points_only)
    failure = "back-end " + o.backend + " returned no faces";
  if (wrap_points_only)
    failure = small ? std::to_string(c.points.size()) + " points, fewer than wrap.below_points = " +
                          std::to_string(o.wrap.below_points)
                    : "topology guard: the completed points wrapped with a larger alpha";
  if (failure.empty() && !wrap_points_only) {
    TriangleSoup soup = raw.mesh;
    try {
      if (o.trim.density_quantile > 0 && !raw.densities.empty()) {
        q.trimmed_vertices = trimByDensity(soup, raw.densities, o.trim.density_quantile, &q.trimmed_faces);
        lap("trim");
      }
      if (o.trim.max_distance_spacing > 0 && q.mirrored) {
        q.unsupported_faces = trimUnsupported(soup, input_points.points, o.trim.max_distance_spacing * spacing);
        lap("trim_unsupported");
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
    static const TriangleSoup kNoSurface;
    // Single views (mirrored): around the completed points, which bound the object's extent.
    const TriangleSoup& input = o.wrap.points_only || q.mirrored     ? kNoSurface
                                : !best_effort.triangles.empty() ? best_effort
                                                                 : raw.mesh;
    try {
      TriangleSoup wrapped = alphaWrap(input, input_points.points, q.alpha, q.offset);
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

}  // namespace

ReconstructionResult reconstructFromCloud(const sensing::CloudResult& c, const ReconstructOptions& options) {
  // Everything below reads a private deep copy of the back-end's options:
  // yaml-cpp writes even on a const lookup into a null node, so two threads
  // reading one caller's options raced (a heap-use-after-free under ASan).
  // YAML::Clone only reads its source.
  ReconstructOptions own = options;
  own.backend_options.reset(YAML::Clone(options.backend_options));
  const ReconstructOptions& o = own;
  validateOptions(o);
  const bool has_depth = o.backend == "pcl_poisson" || o.backend == "open3d_poisson";
  int depth = 7;
  if (o.backend_options && o.backend_options["depth"]) depth = o.backend_options["depth"].as<int>();
  // Octree cells no finer than `poisson_cell_spacing` × the point spacing: finer cells only fit noise
  // (and cost 8× per level); small, sparse objects get shallower octrees.
  ReconstructOptions first = o;
  if (has_depth && o.poisson_cell_spacing > 0 && c.mean_spacing > 0 && !c.points.empty() && c.see_through_holes >= 0) {
    const double diag = core::boundingBox(c.points).diagonal();
    const int fit = static_cast<int>(std::ceil(std::log2(std::max(2.0, 1.1 * diag / (o.poisson_cell_spacing * c.mean_spacing)))));
    const int d = std::max(std::min(depth, 5), std::min(depth, fit));
    if (d < depth) {
      // reset, not `=`: assigning to a copy of a YAML::Node writes through to
      // the node it shares, so `=` here changed the caller's depth (for the
      // next objects of a scene) and raced when two threads did it.
      first.backend_options.reset(o.backend_options ? YAML::Clone(o.backend_options) : YAML::Node(YAML::NodeType::Map));
      first.backend_options["depth"] = d;
      depth = d;
    }
  }
  ReconstructionResult r = reconstructOnce(c, first);
  r.quality.octree_depth = has_depth && r.quality.raw_faces > 0 ? depth : 0;  // 0: wrapped without Poisson
  // Topology guard: a single view says how many holes the sensor saw through; more handles than that
  // are invented (from missing depth or noise): coarser Poisson octrees until the genus is honest.
  if (!r.ok || c.see_through_holes < 0 || r.quality.genus <= c.see_through_holes || !has_depth ||
      o.topology_retries <= 0)
    return r;
  const int first_genus = r.quality.genus;
  // First: alpha-wrap the mesh with a growing alpha (tunnels narrower than alpha are not
  // carved), the offset still tied to the spacing, then the cut and validation again.
  for (int k = 0; k < o.topology_retries && r.quality.genus > c.see_through_holes; ++k) {
    ReconstructOptions wrapped = first;
    wrapped.wrap.mode = "always";
    wrapped.wrap.points_only = true;  // around the points: the surface's tunnels are what is wrong
    wrapped.wrap.alpha_spacing = o.wrap.alpha_spacing * (2 << k);
    wrapped.topology_retries = 0;
    ReconstructionResult t = reconstructOnce(c, wrapped);
    if (t.ok && t.quality.genus < r.quality.genus) {
      const std::string note = "; alpha " + std::to_string(static_cast<int>(std::lround(t.quality.alpha * 1000))) +
                               " mm closes the tunnels no hole was seen through (genus " + std::to_string(first_genus) +
                               " before)";
      r = std::move(t);
      r.quality.octree_depth = 0;  // no Poisson: the points wrapped
      r.status += note;
    }
  }
  // Still too many: coarser octrees.
  for (int k = 0; k < o.topology_retries && depth > 4 && r.quality.genus > c.see_through_holes; ++k) {
    ReconstructOptions coarser = first;
    coarser.backend_options.reset(first.backend_options ? YAML::Clone(first.backend_options)
                                                        : YAML::Node(YAML::NodeType::Map));  // reset: see above
    coarser.backend_options["depth"] = --depth;
    ReconstructionResult t = reconstructOnce(c, coarser);
    if (t.ok && t.quality.genus < r.quality.genus) {
      r = std::move(t);
      r.quality.octree_depth = depth;
      r.status += "; octree depth " + std::to_string(depth) + " (genus " + std::to_string(first_genus) +
                  " at the configured depth, " + std::to_string(c.see_through_holes) + " hole(s) seen through)";
    }
  }
  if (r.quality.genus > c.see_through_holes)
    r.status += "; genus " + std::to_string(r.quality.genus) + " exceeds the " + std::to_string(c.see_through_holes) +
                " hole(s) seen through";
  return r;
}

sensing::CloudResult objectCloudResult(const sensing::CloudResult& scene, int k) {
  sensing::CloudResult c;
  c.ok = true;
  c.status = scene.status;
  c.up = scene.up;
  c.ground_height = scene.ground_height;
  c.plane_found = scene.plane_found;
  c.plane = scene.plane;
  c.plane_inliers = scene.plane_inliers;
  c.sensor_origins = scene.sensor_origins;
  const sensing::ObjectCloud& obj = scene.objects.at(k);
  c.points = obj.points;
  c.normals = obj.normals;
  c.view_of_point = obj.view_of_point;
  c.mean_spacing = obj.mean_spacing;
  c.see_through_holes = obj.see_through_holes;
  c.cluster_sizes = {obj.cluster_points};
  c.chosen_cluster = 0;
  if (static_cast<int>(c.points.size()) < 3) {
    c.ok = false;
    c.status = "too few points with a normal in object " + std::to_string(k) + ": " + std::to_string(c.points.size());
  }
  return c;
}

SceneReconstruction reconstructObjects(sensing::CloudResult cloud, const ReconstructOptions& o, const std::vector<int>& ids,
                                       int threads) {
  validateOptions(o);
  SceneReconstruction s;
  s.cloud = std::move(cloud);
  Stopwatch sw;
  const int n = static_cast<int>(s.cloud.objects.size());
  s.objects.resize(n);
  std::vector<int> todo = ids;
  if (todo.empty())
    for (int k = 0; k < n; ++k) todo.push_back(k);
  for (int k = 0; k < n; ++k) s.objects[k].error = "not reconstructed (not selected)";
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::max(1, std::min(threads, static_cast<int>(todo.size())));
  // Each worker reads its own copy of the back-end's YAML, made here: yaml-cpp
  // writes even when a const node is read (a null node creates its node on
  // the first lookup), so one node shared by two workers was a data race
  // (a use-after-free under ASan, in the milk scene).
  std::vector<ReconstructOptions> own(threads, o);
  for (auto& w : own) w.backend_options.reset(YAML::Clone(o.backend_options));
  std::atomic<int> next{0};
  auto work = [&](int t) {
    for (int j = next++; j < static_cast<int>(todo.size()); j = next++) {
      const int k = todo[j];
      if (k < 0 || k >= n) continue;
      try {
        s.objects[k] = reconstructFromCloud(objectCloudResult(s.cloud, k), own[t]);
      } catch (const std::exception& e) {
        s.objects[k] = ReconstructionResult{};
        s.objects[k].error = std::string("internal error: ") + e.what();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& t : pool) t.join();
  s.timings.add("objects", sw.elapsedMs());
  return s;
}

SceneReconstruction reconstructScene(const std::vector<sensing::View>& views, const ReconstructOptions& o, int threads) {
  validateOptions(o);
  Stopwatch sw;
  sensing::CloudResult cloud = sensing::processViews(views, o.cloud);
  const double cloud_ms = sw.elapsedMs();
  SceneReconstruction s = reconstructObjects(std::move(cloud), o, {}, threads);
  s.timings.steps.insert(s.timings.steps.begin(), {"cloud", cloud_ms});
  return s;
}

ReconstructionResult reconstructFromViews(const std::vector<sensing::View>& views, const ReconstructOptions& o) {
  validateOptions(o);
  const sensing::CloudResult c = sensing::processViews(views, o.cloud);
  ReconstructionResult r = reconstructFromCloud(c, o);
  r.timings.steps.insert(r.timings.steps.begin(), {"cloud", c.timings.total()});
  return r;
}

}  // namespace ropecage::reconstruct
