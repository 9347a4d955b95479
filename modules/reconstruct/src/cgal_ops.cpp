// ropecage/reconstruct/cgal_ops.cpp — the CGAL parts of the stage: 3D alpha
// wrapping (the fallback that always closes the surface) and the 2D
// constrained Delaunay triangulation that caps a cut. The only translation
// unit of the module that includes CGAL (alpha_wrap_3 is slow to compile).
#include <array>
#include <list>
#include <string>

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/alpha_wrap_3.h>

#include "backends.hpp"
#include "ropecage/reconstruct/surface.hpp"

namespace ropecage::reconstruct {

using core::InputError;

namespace {

using K = CGAL::Epick;

struct FaceInfo {
  int nesting = -1;
};
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
using Fbi = CGAL::Triangulation_face_base_with_info_2<FaceInfo, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K, Fbi>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::No_constraint_intersection_requiring_constructions_tag>;

/// Flood from `start` over unconstrained edges with nesting level `index`;
/// constrained edges to unvisited faces go to `border`.
void markFrom(CDT& cdt, CDT::Face_handle start, int index, std::list<CDT::Edge>& border) {
  if (start->info().nesting != -1) return;
  std::list<CDT::Face_handle> queue{start};
  while (!queue.empty()) {
    CDT::Face_handle fh = queue.front();
    queue.pop_front();
    if (fh->info().nesting != -1) continue;
    fh->info().nesting = index;
    for (int i = 0; i < 3; ++i) {
      const CDT::Edge e(fh, i);
      CDT::Face_handle n = fh->neighbor(i);
      if (n->info().nesting != -1) continue;
      if (cdt.is_constrained(e))
        border.push_back(e);
      else
        queue.push_back(n);
    }
  }
}

/// Nesting level of every face: 0 outside, 1 inside the outer loops, 2 in their holes...
void markDomains(CDT& cdt) {
  for (CDT::Face_handle f : cdt.all_face_handles()) f->info().nesting = -1;
  std::list<CDT::Edge> border;
  markFrom(cdt, cdt.infinite_face(), 0, border);
  while (!border.empty()) {
    const CDT::Edge e = border.front();
    border.pop_front();
    CDT::Face_handle n = e.first->neighbor(e.second);
    if (n->info().nesting == -1) markFrom(cdt, n, e.first->info().nesting + 1, border);
  }
}

TriangleSoup toSoup(const CGAL::Surface_mesh<K::Point_3>& m) {
  using SM = CGAL::Surface_mesh<K::Point_3>;
  TriangleSoup s;
  std::vector<int> index(m.number_of_vertices() + m.number_of_removed_vertices(), -1);
  for (SM::Vertex_index v : m.vertices()) {
    index[v.idx()] = static_cast<int>(s.points.size());
    const auto& p = m.point(v);
    s.points.emplace_back(p.x(), p.y(), p.z());
  }
  for (SM::Face_index f : m.faces()) {
    std::array<int, 3> t{-1, -1, -1};
    int k = 0;
    for (SM::Vertex_index v : CGAL::vertices_around_face(m.halfedge(f), m)) {
      if (k < 3) t[k] = index[v.idx()];
      ++k;
    }
    if (k != 3) throw InputError("alpha wrap: output face with " + std::to_string(k) + " corners");
    s.triangles.push_back(t);
  }
  return s;
}

}  // namespace

namespace detail {

std::vector<std::array<int, 3>> triangulateRegion(const std::vector<Eigen::Vector2d>& points,
                                                  const std::vector<std::pair<int, int>>& edges) {
  CDT cdt;
  std::vector<CDT::Vertex_handle> vh(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::size_t before = cdt.number_of_vertices();
    vh[i] = cdt.insert(K::Point_2(points[i].x(), points[i].y()));
    if (cdt.number_of_vertices() == before)
      throw InputError("cap: cut vertices " + std::to_string(vh[i]->info()) + " and " + std::to_string(i) +
                       " coincide");
    vh[i]->info() = static_cast<int>(i);
  }
  try {
    for (const auto& [a, b] : edges) cdt.insert_constraint(vh[a], vh[b]);
  } catch (const CDT::Intersection_of_constraints_exception&) {
    throw InputError("cap: the cut loops cross each other");
  }
  if (cdt.number_of_vertices() != points.size()) throw InputError("cap: the cut loops cross each other");
  markDomains(cdt);
  std::vector<std::array<int, 3>> tris;
  for (CDT::Face_handle f : cdt.finite_face_handles())
    if (f->info().nesting % 2 == 1)
      tris.push_back({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
  return tris;
}

}  // namespace detail

TriangleSoup alphaWrap(const TriangleSoup& soup, const std::vector<Vec3>& points, double alpha, double offset) {
  if (!(alpha > 0) || !(offset > 0)) throw InputError("alpha wrap: alpha and offset must be > 0");
  CGAL::Surface_mesh<K::Point_3> wrap;
  if (!soup.triangles.empty()) {
    std::vector<K::Point_3> pts;
    pts.reserve(soup.points.size());
    for (const Vec3& p : soup.points) pts.emplace_back(p.x(), p.y(), p.z());
    std::vector<std::array<std::size_t, 3>> faces;
    faces.reserve(soup.triangles.size());
    const std::size_t n = soup.points.size();
    for (const auto& t : soup.triangles) {
      if (t[0] < 0 || t[1] < 0 || t[2] < 0 || static_cast<std::size_t>(t[0]) >= n ||
          static_cast<std::size_t>(t[1]) >= n || static_cast<std::size_t>(t[2]) >= n)
        continue;
      faces.push_back({static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]), static_cast<std::size_t>(t[2])});
    }
    CGAL::alpha_wrap_3(pts, faces, alpha, offset, wrap);
  } else if (!points.empty()) {
    std::vector<K::Point_3> pts;
    pts.reserve(points.size());
    for (const Vec3& p : points) pts.emplace_back(p.x(), p.y(), p.z());
    CGAL::alpha_wrap_3(pts, alpha, offset, wrap);
  } else {
    throw InputError("alpha wrap: nothing to wrap (no faces, no points)");
  }
  return toSoup(wrap);
}

}  // namespace ropecage::reconstruct
