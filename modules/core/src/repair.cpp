// ropecage/core/repair.cpp — soup → closed, oriented 2-manifold with CGAL
// Polygon Mesh Processing. All CGAL PMP includes live in this translation
// unit (it is the slow one to compile).
#include "ropecage/core/repair.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/manifoldness.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/stitch_borders.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>

#include <algorithm>
#include <array>
#include <iterator>
#include <set>
#include <sstream>
#include <vector>

#include "ropecage/core/log.hpp"
#include "ropecage/core/validate.hpp"

namespace ropecage::core {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using Kernel = CGAL::Epick;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using halfedge_descriptor = Mesh::Halfedge_index;
using face_descriptor = Mesh::Face_index;
using vertex_descriptor = Mesh::Vertex_index;

/// True when triangle (a, b, c) of positions is a cyclic rotation of (x, y, z).
bool sameCycle(const std::array<Point, 3>& a, const std::array<Point, 3>& b) {
  for (int r = 0; r < 3; ++r)
    if (a[0] == b[r] && a[1] == b[(r + 1) % 3] && a[2] == b[(r + 2) % 3]) return true;
  return false;
}

std::array<vertex_descriptor, 3> faceVertices(const Mesh& tm, face_descriptor f) {
  std::array<vertex_descriptor, 3> v;
  halfedge_descriptor h = tm.halfedge(f);
  for (int k = 0; k < 3; ++k) {
    v[k] = tm.target(h);
    h = tm.next(h);
  }
  return v;
}

int borderCycles(const Mesh& tm, std::vector<std::pair<halfedge_descriptor, int>>* out) {
  std::vector<char> visited(tm.number_of_halfedges(), 0);
  int n = 0;
  for (halfedge_descriptor h : tm.halfedges()) {
    if (!tm.is_border(h) || visited[h.idx()]) continue;
    int len = 0;
    halfedge_descriptor g = h;
    do {
      visited[g.idx()] = 1;
      ++len;
      g = tm.next(g);
    } while (g != h && len <= static_cast<int>(tm.number_of_halfedges()));
    if (out) out->emplace_back(h, len);
    ++n;
  }
  return n;
}

}  // namespace

TriangleSoup repairMesh(const TriangleSoup& soup, const RepairOptions& options, RepairReport* report_out) {
  RepairReport rep;
  Stopwatch total;
  auto log = [&](const std::string& line) {
    rep.log += line + "\n";
    spdlog::debug("repair: {}", line);
  };
  const int nv_in = static_cast<int>(soup.points.size());
  for (int i = 0; i < nv_in; ++i)
    if (!soup.points[i].allFinite())
      throw InputError("repair: vertex " + std::to_string(i) + " has a non-finite coordinate");

  // 1. Faces with out-of-range or repeated indices, and duplicate faces (same
  //    vertex set, any orientation) are dropped before CGAL sees the soup.
  std::vector<Point> points;
  points.reserve(soup.points.size());
  for (const Vec3& p : soup.points) points.emplace_back(p.x(), p.y(), p.z());
  std::vector<std::vector<std::size_t>> polygons;
  polygons.reserve(soup.triangles.size());
  {
    std::set<std::array<int, 3>> seen;
    for (const Tri& t : soup.triangles) {
      bool bad = false;
      for (int v : t) bad = bad || v < 0 || v >= nv_in;
      if (bad || t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
        ++rep.degenerate_faces_removed;
        continue;
      }
      std::array<int, 3> key = t;
      std::sort(key.begin(), key.end());
      if (!seen.insert(key).second) {
        ++rep.duplicate_faces_removed;
        continue;
      }
      polygons.push_back({static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]),
                          static_cast<std::size_t>(t[2])});
    }
  }
  log("input: " + std::to_string(soup.points.size()) + " vertices, " + std::to_string(soup.triangles.size()) +
      " faces; dropped " + std::to_string(rep.degenerate_faces_removed) + " faces with repeated/invalid indices and " +
      std::to_string(rep.duplicate_faces_removed) + " duplicate faces");
  if (polygons.empty()) throw InputError("repair could not fix: no usable faces");

  // 2. CGAL soup repair: merges duplicate points, removes invalid and
  //    duplicate polygons and isolated points.
  {
    const std::size_t np0 = points.size(), nf0 = polygons.size();
    PMP::repair_polygon_soup(points, polygons);
    const int removed = static_cast<int>(nf0 - polygons.size());
    rep.degenerate_faces_removed += removed;
    log("repair_polygon_soup: " + std::to_string(np0) + " -> " + std::to_string(points.size()) + " points, " +
        std::to_string(nf0) + " -> " + std::to_string(polygons.size()) + " polygons");
  }
  if (polygons.empty()) throw InputError("repair could not fix: no usable faces");

  // 3. Consistent orientation of the soup (duplicates points where the soup
  //    cannot be a combinatorial manifold).
  {
    std::vector<std::array<Point, 3>> before(polygons.size());
    for (std::size_t f = 0; f < polygons.size(); ++f)
      for (int k = 0; k < 3; ++k) before[f][k] = points[polygons[f][k]];
    const std::size_t np0 = points.size();
    const bool clean = PMP::orient_polygon_soup(points, polygons);
    int flipped = 0;
    for (std::size_t f = 0; f < polygons.size() && f < before.size(); ++f) {
      std::array<Point, 3> now;
      for (int k = 0; k < 3; ++k) now[k] = points[polygons[f][k]];
      if (!sameCycle(now, before[f])) ++flipped;
    }
    if (flipped > 0) rep.reoriented = true;
    rep.non_manifold_vertices_split += static_cast<int>(points.size() - np0);
    log("orient_polygon_soup: " + std::to_string(flipped) + " polygons flipped, " +
        std::to_string(points.size() - np0) + " points duplicated" + (clean ? "" : " (soup was not manifold)"));
  }
  if (!PMP::is_polygon_soup_a_polygon_mesh(polygons))
    throw InputError("repair could not fix: the oriented soup is still not a polygon mesh");

  Mesh tm;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, tm);
  log("mesh: " + std::to_string(tm.number_of_vertices()) + " vertices, " + std::to_string(tm.number_of_faces()) +
      " faces");

  // 4. Zero-area faces (collinear corners).
  {
    const std::size_t nf0 = tm.number_of_faces();
    const bool all = PMP::remove_degenerate_faces(tm);
    tm.collect_garbage();
    const int removed = static_cast<int>(nf0 - tm.number_of_faces());
    rep.degenerate_faces_removed += removed;
    log("remove_degenerate_faces: " + std::to_string(removed) + " removed" + (all ? "" : " (some remain)"));
  }

  // 5. Non-manifold vertices, then stitch coincident borders.
  {
    const std::size_t split = PMP::duplicate_non_manifold_vertices(tm);
    rep.non_manifold_vertices_split += static_cast<int>(split);
    const std::size_t stitched = PMP::stitch_borders(tm);
    rep.borders_stitched = static_cast<int>(stitched);
    tm.collect_garbage();
    const std::size_t split2 = PMP::duplicate_non_manifold_vertices(tm);
    rep.non_manifold_vertices_split += static_cast<int>(split2);
    log("duplicate_non_manifold_vertices: " + std::to_string(split + split2) + " created; stitch_borders: " +
        std::to_string(stitched) + " halfedge pairs stitched");
  }

  // 6. Hole filling.
  {
    std::vector<std::pair<halfedge_descriptor, int>> cycles;
    borderCycles(tm, &cycles);
    log("holes: " + std::to_string(cycles.size()) + " border cycles");
    if (options.fill_holes) {
      for (const auto& [h, len] : cycles) {
        if (!tm.is_border(h)) continue;
        if (len > options.max_hole_edges) {
          log("  hole with " + std::to_string(len) + " edges left open (max_hole_edges = " +
              std::to_string(options.max_hole_edges) + ")");
          continue;
        }
        std::vector<face_descriptor> new_faces;
        std::vector<vertex_descriptor> new_vertices;
        bool faired = false;
        if (options.fair_holes) {
          faired = std::get<0>(PMP::triangulate_refine_and_fair_hole(tm, h, std::back_inserter(new_faces),
                                                                     std::back_inserter(new_vertices)));
        } else {
          PMP::triangulate_and_refine_hole(tm, h, std::back_inserter(new_faces), std::back_inserter(new_vertices));
        }
        if (new_faces.empty()) {
          log("  hole with " + std::to_string(len) + " edges: no triangulation found");
          continue;
        }
        ++rep.holes_filled;
        rep.faces_added += static_cast<int>(new_faces.size());
        log("  hole with " + std::to_string(len) + " edges filled with " + std::to_string(new_faces.size()) +
            " faces, " + std::to_string(new_vertices.size()) + " new vertices" +
            (options.fair_holes ? (faired ? ", faired" : ", fairing failed (kept unfaired)") : ""));
      }
    }
  }

  // 7. Components.
  if (options.keep_largest_component_only) {
    rep.components_removed = static_cast<int>(PMP::keep_largest_connected_components(tm, 1));
    tm.collect_garbage();
    log("keep_largest_connected_components: " + std::to_string(rep.components_removed) + " removed");
  }

  // 8. Self-intersections (reported only) and outward orientation.
  const bool closed = CGAL::is_closed(tm) && tm.number_of_faces() > 0;
  if (closed && CGAL::is_triangle_mesh(tm)) {
    rep.self_intersecting = PMP::does_self_intersect(tm);
    log(std::string("does_self_intersect: ") + (rep.self_intersecting ? "yes (not fixed)" : "no"));
  }
  TriangleSoup result;
  {
    std::vector<int> index(tm.number_of_vertices() + tm.number_of_removed_vertices(), -1);
    for (vertex_descriptor v : tm.vertices()) {
      index[v.idx()] = static_cast<int>(result.points.size());
      const Point& p = tm.point(v);
      result.points.emplace_back(p.x(), p.y(), p.z());
    }
    std::vector<std::array<vertex_descriptor, 3>> before;
    if (closed && !rep.self_intersecting) {
      for (face_descriptor f : tm.faces()) before.push_back(faceVertices(tm, f));
      PMP::orient_to_bound_a_volume(tm);
    }
    int flipped = 0, i = 0;
    for (face_descriptor f : tm.faces()) {
      if (CGAL::degree(f, tm) != 3) throw InputError("repair could not fix: a face is not a triangle");
      const auto v = faceVertices(tm, f);
      if (!before.empty()) {
        const auto& b = before[i++];
        const bool same = (v[0] == b[0] && v[1] == b[1]) || (v[0] == b[1] && v[1] == b[2]) ||
                          (v[0] == b[2] && v[1] == b[0]);
        if (!same) ++flipped;
      }
      result.triangles.push_back({index[v[0].idx()], index[v[1].idx()], index[v[2].idx()]});
    }
    if (closed && rep.self_intersecting) {
      // orient_to_bound_a_volume needs a non-self-intersecting mesh: orient
      // each component by the sign of its volume instead.
      for (const Component& c : splitComponents(result)) {
        TriangleSoup part = c.soup;
        if (orientOutward(part)) {
          for (int f : c.face_ids) std::swap(result.triangles[f][1], result.triangles[f][2]);
          flipped += static_cast<int>(c.face_ids.size());
        }
      }
    }
    if (flipped > 0) rep.reoriented = true;
    log("orientation: " + std::to_string(flipped) + " faces flipped to bound a volume");
  }

  const ValidationReport check = validate(result);
  log("result: " + std::to_string(result.points.size()) + " vertices, " + std::to_string(result.triangles.size()) +
      " faces, " + check.summary() + " (" + std::to_string(static_cast<int>(total.elapsedMs())) + " ms)");
  if (report_out) *report_out = rep;
  if (!check.ok()) throw InputError("repair could not fix: " + check.summary());
  return result;
}

}  // namespace ropecage::core
