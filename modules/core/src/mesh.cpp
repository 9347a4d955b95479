#include "ropecage/core/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>

#include "radix_sort.hpp"

namespace ropecage::core {

BoundingBox boundingBox(const std::vector<Vec3>& points) {
  BoundingBox b;
  if (points.empty()) return b;
  b.min = b.max = points.front();
  for (const Vec3& p : points) {
    b.min = b.min.cwiseMin(p);
    b.max = b.max.cwiseMax(p);
  }
  return b;
}

SurfaceMesh::SurfaceMesh(std::vector<Vec3> positions, std::vector<Tri> faces)
    : positions_(std::move(positions)), faces_(std::move(faces)) {
  const int nv = numVertices();
  const int nf = numFaces();
  if (nf == 0) throw InputError("mesh has no faces");
  for (int f = 0; f < nf; ++f) {
    const Tri& t = faces_[f];
    for (int k = 0; k < 3; ++k) {
      if (t[k] < 0 || t[k] >= nv)
        throw InputError("face " + std::to_string(f) + " has vertex index " + std::to_string(t[k]) +
                         " out of range [0, " + std::to_string(nv) + ")");
    }
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
      throw InputError("face " + std::to_string(f) + " is degenerate (repeated vertex)");
  }
  const int nh = 3 * nf;
  // Pair halfedges: group them by undirected edge (in the order of the key
  // (min, max) of their endpoints; no sort needed).
  std::vector<int> order, start;
  detail::undirectedEdgeGroups(faces_, nv, [](int) { return true; }, order, start);
  if (static_cast<int>(order.size()) != nh) throw InputError("mesh has a face with a repeated vertex");
  twin_.assign(nh, -1);
  edge_of_.assign(nh, -1);
  edge_halfedge_.clear();
  edge_halfedge_.reserve(nh / 2);
  for (size_t g = 0; g + 1 < start.size(); ++g) {
    const int i = start[g], j = start[g + 1];
    const int h0 = order[i];
    if (j - i == 1)
      throw InputError("edge (" + std::to_string(tail(h0)) + ", " + std::to_string(head(h0)) +
                       ") is a border edge: the mesh is not closed");
    if (j - i > 2)
      throw InputError("edge (" + std::to_string(tail(h0)) + ", " + std::to_string(head(h0)) + ") is shared by " +
                       std::to_string(j - i) + " faces: the mesh is not edge-manifold");
    const int h1 = order[i + 1];
    if (tail(h0) == tail(h1))
      throw InputError("edge (" + std::to_string(tail(h0)) + ", " + std::to_string(head(h0)) +
                       ") is used twice in the same direction: faces are not consistently oriented");
    twin_[h0] = h1;
    twin_[h1] = h0;
    const int e = static_cast<int>(edge_halfedge_.size());
    edge_of_[h0] = edge_of_[h1] = e;
    edge_halfedge_.push_back(h0);
  }
  vertex_halfedge_.assign(nv, -1);
  std::vector<int>& out_degree = valence_;  // kept: the valence once every fan is checked
  out_degree.assign(nv, 0);
  for (int h = 0; h < nh; ++h) {
    vertex_halfedge_[tail(h)] = h;
    ++out_degree[tail(h)];
  }
  for (int v = 0; v < nv; ++v) {
    if (vertex_halfedge_[v] < 0)
      throw InputError("vertex " + std::to_string(v) + " is not used by any face");
    int count = 0;
    int h = vertex_halfedge_[v];
    do {
      ++count;
      h = rotateCCW(h);
    } while (h != vertex_halfedge_[v] && count <= out_degree[v]);
    if (count != out_degree[v])
      throw InputError("vertex " + std::to_string(v) + " is non-manifold (" + std::to_string(out_degree[v]) +
                       " edges but one fan holds " + std::to_string(count) + ")");
  }
  corner_angle_.resize(nh);
  apex_.resize(nh);
  angle_sum_.assign(nv, 0.0);
  for (int h = 0; h < nh; ++h) {
    const Vec3& o = position(tail(h));
    const Vec3 a = position(head(h)) - o;
    const Vec3 b = position(tail(prev(h))) - o;
    const double cross = a.cross(b).norm();
    corner_angle_[h] = std::atan2(cross, a.dot(b));
    angle_sum_[tail(h)] += corner_angle_[h];
    const double inv = 1.0 / a.squaredNorm();
    apex_[h] = Eigen::Vector2d(a.dot(b) * inv, cross * inv);
  }
}

int SurfaceMesh::countComponents() const {
  std::vector<int> comp(numFaces(), -1);
  int n = 0;
  std::vector<int> stack;
  for (int f0 = 0; f0 < numFaces(); ++f0) {
    if (comp[f0] >= 0) continue;
    comp[f0] = n;
    stack.push_back(f0);
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      for (int k = 0; k < 3; ++k) {
        const int g = faceOf(twin_[3 * f + k]);
        if (comp[g] < 0) {
          comp[g] = n;
          stack.push_back(g);
        }
      }
    }
    ++n;
  }
  return n;
}

double SurfaceMesh::edgeLength(int e) const {
  const int h = edge_halfedge_[e];
  return (position(head(h)) - position(tail(h))).norm();
}

Vec3 SurfaceMesh::faceNormal(int f) const {
  const Tri& t = faces_[f];
  const Vec3 n = (position(t[1]) - position(t[0])).cross(position(t[2]) - position(t[0]));
  const double len = n.norm();
  return len > 0 ? Vec3(n / len) : Vec3::Zero();
}

double SurfaceMesh::faceArea(int f) const {
  const Tri& t = faces_[f];
  return 0.5 * (position(t[1]) - position(t[0])).cross(position(t[2]) - position(t[0])).norm();
}

std::vector<Vec3> SurfaceMesh::vertexNormals() const {
  std::vector<Vec3> n(numVertices(), Vec3::Zero());
  for (int f = 0; f < numFaces(); ++f) {
    const Tri& t = faces_[f];
    const Vec3 w = (position(t[1]) - position(t[0])).cross(position(t[2]) - position(t[0]));  // 2·area·normal
    for (int k = 0; k < 3; ++k) n[t[k]] += w;
  }
  for (Vec3& x : n) {
    const double len = x.norm();
    if (len > 0) x /= len;
  }
  return n;
}

double SurfaceMesh::signedVolume() const {
  double v = 0;
  for (const Tri& t : faces_) v += position(t[0]).dot(position(t[1]).cross(position(t[2])));
  return v / 6.0;
}

}  // namespace ropecage::core
