// ropecage/core/validate.cpp — defect counting on raw triangle soups.
//
// Faces with a repeated or out-of-range vertex index, and repeated copies of
// a face, are counted as such and left out of the edge/vertex analysis, so
// that one defect is not reported again as border or non-manifold edges.
#include "ropecage/core/validate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <unordered_map>

#include "radix_sort.hpp"

namespace ropecage::core {
namespace {

class UnionFind {
 public:
  explicit UnionFind(int n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  int find(int x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<int> parent_;
};


bool inRange(const Tri& t, int nv) {
  for (int v : t)
    if (v < 0 || v >= nv) return false;
  return true;
}

bool repeated(const Tri& t) { return t[0] == t[1] || t[1] == t[2] || t[0] == t[2]; }

/// Halfedges (3·f + k, from t[k] to t[k+1]) of the listed faces grouped by
/// undirected edge: returns the groups as ranges into `order`.
struct EdgeGroups {
  std::vector<int> order;   // halfedge ids sorted by edge key
  std::vector<int> start;   // group g = order[start[g] .. start[g+1])
};

EdgeGroups groupEdges(const std::vector<Tri>& tris, const std::vector<char>& use) {
  int nv = 0;
  for (std::size_t f = 0; f < tris.size(); ++f)
    if (use[f]) nv = std::max(nv, std::max(tris[f][0], std::max(tris[f][1], tris[f][2])) + 1);
  EdgeGroups g;
  detail::undirectedEdgeGroups(tris, nv, [&](int f) { return use[f] != 0; }, g.order, g.start);
  return g;
}

std::string plural(int n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

}  // namespace

bool ValidationReport::ok() const {
  return faces > 0 && border_edges == 0 && holes == 0 && non_manifold_edges == 0 && non_manifold_vertices == 0 &&
         degenerate_faces == 0 && duplicate_faces == 0 && orientation_conflicts == 0 && invalid_faces == 0;
}

std::string ValidationReport::summary() const {
  if (ok()) return "closed orientable 2-manifold";
  std::vector<std::string> parts;
  if (faces == 0) parts.push_back("no faces");
  if (invalid_faces > 0) parts.push_back(plural(invalid_faces, "face refers", "faces refer") + " to missing vertices");
  if (border_edges > 0 || holes > 0)
    parts.push_back(plural(border_edges, "border edge", "border edges") + " in " + plural(holes, "hole", "holes"));
  if (non_manifold_edges > 0) parts.push_back(plural(non_manifold_edges, "non-manifold edge", "non-manifold edges"));
  if (non_manifold_vertices > 0)
    parts.push_back(plural(non_manifold_vertices, "non-manifold vertex", "non-manifold vertices"));
  if (degenerate_faces > 0) parts.push_back(plural(degenerate_faces, "degenerate face", "degenerate faces"));
  if (duplicate_faces > 0) parts.push_back(plural(duplicate_faces, "duplicate face", "duplicate faces"));
  if (orientation_conflicts > 0)
    parts.push_back(plural(orientation_conflicts, "edge with inconsistent orientation",
                           "edges with inconsistent orientation"));
  std::string s;
  for (const auto& p : parts) s += (s.empty() ? "" : "; ") + p;
  return s;
}

ValidationReport validate(const TriangleSoup& soup, const ValidationOptions& options) {
  ValidationReport r;
  const auto& P = soup.points;
  const auto& T = soup.triangles;
  const int nv = static_cast<int>(P.size());
  const int nf = static_cast<int>(T.size());
  r.vertices = nv;
  r.faces = nf;

  // Per-face classification.
  std::vector<char> valid(nf, 0);  // indices in range
  std::vector<char> good(nf, 0);   // used for the topology analysis
  const double diag = boundingBox(P).diagonal();
  const double min_area = options.area_tolerance * diag * diag;
  std::vector<char> referenced(nv, 0);
  std::vector<char> candidate(nf, 0);  // valid, not repeated: duplicates are looked for among these
  for (int f = 0; f < nf; ++f) {
    const Tri& t = T[f];
    if (!inRange(t, nv)) {
      ++r.invalid_faces;
      continue;
    }
    valid[f] = 1;
    for (int v : t) referenced[v] = 1;
    if (repeated(t)) {
      ++r.degenerate_faces;
      continue;
    }
    candidate[f] = 1;
  }
  // Second copies of a face (same three vertices as an earlier face): sorted
  // vertex triples, packed into 63 bits when the indices allow it.
  std::vector<char> duplicate(nf, 0);
  if (nv <= (1 << 21)) {
    std::vector<detail::KeyValue> keys;
    keys.reserve(nf);
    for (int f = 0; f < nf; ++f) {
      if (!candidate[f]) continue;
      Tri t = T[f];
      std::sort(t.begin(), t.end());
      keys.push_back({(static_cast<std::uint64_t>(t[0]) << 42) | (static_cast<std::uint64_t>(t[1]) << 21) |
                          static_cast<std::uint64_t>(t[2]),
                      f});
    }
    detail::radixSort(keys);
    for (std::size_t i = 1; i < keys.size(); ++i)
      if (keys[i].key == keys[i - 1].key) duplicate[keys[i].value] = 1;
  } else {
    std::unordered_map<std::uint64_t, int> seen;  // sorted triple hash -> bucket (verified below)
    std::vector<std::vector<int>> buckets;
    seen.reserve(2 * static_cast<std::size_t>(nf));
    for (int f = 0; f < nf; ++f) {
      if (!candidate[f]) continue;
      Tri s3 = T[f];
      std::sort(s3.begin(), s3.end());
      const std::uint64_t h = (static_cast<std::uint64_t>(s3[0]) * 0x9E3779B97F4A7C15ull) ^
                              (static_cast<std::uint64_t>(s3[1]) * 0xC2B2AE3D27D4EB4Full) ^
                              (static_cast<std::uint64_t>(s3[2]) * 0x165667B19E3779F9ull);
      auto it = seen.find(h);
      if (it == seen.end()) {
        seen.emplace(h, static_cast<int>(buckets.size()));
        buckets.push_back({f});
        continue;
      }
      for (int g : buckets[it->second]) {
        Tri u = T[g];
        std::sort(u.begin(), u.end());
        if (u == s3) duplicate[f] = 1;
      }
      if (!duplicate[f]) buckets[it->second].push_back(f);
    }
  }
  for (int f = 0; f < nf; ++f) {
    if (!candidate[f]) continue;
    if (duplicate[f]) {
      ++r.duplicate_faces;
      continue;
    }
    const Tri& t = T[f];
    const double area = 0.5 * (P[t[1]] - P[t[0]]).cross(P[t[2]] - P[t[0]]).norm();
    if (!(area > min_area) || area == 0) ++r.degenerate_faces;  // still a valid face topologically
    good[f] = 1;
  }
  for (int v = 0; v < nv; ++v)
    if (!referenced[v]) ++r.unreferenced_vertices;

  // Components: all faces with valid indices, through shared edges. (The
  // edge analysis below uses the good faces; without defects they are the
  // same faces and one grouping serves both.)
  const bool same_faces = valid == good;
  EdgeGroups eg_valid;
  {
    eg_valid = groupEdges(T, valid);
    const EdgeGroups& all = eg_valid;
    UnionFind uf(nf);
    for (std::size_t g = 0; g + 1 < all.start.size(); ++g)
      for (int i = all.start[g] + 1; i < all.start[g + 1]; ++i)
        uf.unite(all.order[all.start[g]] / 3, all.order[i] / 3);
    std::vector<char> root(nf, 0);
    for (int f = 0; f < nf; ++f)
      if (valid[f] && !root[uf.find(f)]) {
        root[uf.find(f)] = 1;
        ++r.components;
      }
  }

  // Edge analysis on the good faces.
  const EdgeGroups eg = same_faces ? std::move(eg_valid) : groupEdges(T, good);
  const int ngroups = static_cast<int>(eg.start.size()) - 1;
  const int nh = 3 * nf;
  // partner[h]: the other halfedge of a 2-face edge; -1 for border, -2 for non-manifold.
  std::vector<int> partner(nh, -3);
  std::vector<int> border;  // halfedges of border edges
  for (int g = 0; g < ngroups; ++g) {
    const int n = eg.start[g + 1] - eg.start[g];
    const int h0 = eg.order[eg.start[g]];
    if (n == 1) {
      ++r.border_edges;
      partner[h0] = -1;
      border.push_back(h0);
    } else if (n == 2) {
      const int h1 = eg.order[eg.start[g] + 1];
      partner[h0] = h1;
      partner[h1] = h0;
      if (T[h0 / 3][h0 % 3] == T[h1 / 3][h1 % 3]) ++r.orientation_conflicts;
    } else {
      ++r.non_manifold_edges;
      for (int i = eg.start[g]; i < eg.start[g + 1]; ++i) partner[eg.order[i]] = -2;
    }
  }
  auto tail = [&](int h) { return T[h / 3][h % 3]; };
  auto head = [&](int h) { return T[h / 3][(h % 3 + 1) % 3]; };

  // Non-manifold vertices: corners (face f at vertex v) joined through
  // 2-face edges; a vertex without non-manifold edges whose corners form
  // more than one group has several fans.
  {
    UnionFind corners(nh);  // corner id 3·f + k = face f at vertex T[f][k]
    std::vector<char> touches_nm(nv, 0);
    for (int h = 0; h < nh; ++h) {
      if (!good[h / 3]) continue;
      if (partner[h] == -2) {
        touches_nm[tail(h)] = touches_nm[head(h)] = 1;
        continue;
      }
      const int p = partner[h];
      if (p < 0 || p < h) continue;
      for (int v : {tail(h), head(h)}) {
        const int f = h / 3, g = p / 3;
        int cf = -1, cg = -1;
        for (int k = 0; k < 3; ++k) {
          if (T[f][k] == v) cf = 3 * f + k;
          if (T[g][k] == v) cg = 3 * g + k;
        }
        corners.unite(cf, cg);
      }
    }
    std::vector<int> first_root(nv, -1);
    std::vector<char> counted(nv, 0);
    for (int c = 0; c < nh; ++c) {
      if (!good[c / 3]) continue;
      const int v = T[c / 3][c % 3];
      if (touches_nm[v] || counted[v]) continue;
      const int root = corners.find(c);
      if (first_root[v] < 0) {
        first_root[v] = root;
      } else if (first_root[v] != root) {
        counted[v] = 1;
        ++r.non_manifold_vertices;
      }
    }
  }

  // Holes: the border edges are split into simple closed loops. A walk
  // follows unused border edges and, whenever it comes back to a vertex
  // already on its path, cuts off that loop; so loops that touch at a vertex
  // (border degree 4, e.g. two holes meeting at a pinch) count separately.
  // Chains that cannot close (ends at non-manifold edges) count as one hole
  // per walk.
  if (!border.empty()) {
    const int nb = static_cast<int>(border.size());
    std::vector<int> first(nv + 1, 0), adj(2 * nb);
    for (int b : border) {
      ++first[tail(b) + 1];
      ++first[head(b) + 1];
    }
    for (int v = 0; v < nv; ++v) first[v + 1] += first[v];
    std::vector<int> fill(first.begin(), first.end() - 1);
    for (int i = 0; i < nb; ++i) {
      adj[fill[tail(border[i])]++] = i;
      adj[fill[head(border[i])]++] = i;
    }
    std::vector<int> cursor(first.begin(), first.end() - 1);
    std::vector<char> used(nb, 0);
    std::vector<int> on_path(nv, -1);
    std::vector<int> path;
    for (int s = 0; s < nb; ++s) {
      if (used[s]) continue;
      path.assign(1, tail(border[s]));
      on_path[path[0]] = 0;
      while (true) {
        const int cur = path.back();
        int e = -1;
        while (cursor[cur] < first[cur + 1] && e < 0) {
          const int c = adj[cursor[cur]++];
          if (!used[c]) e = c;
        }
        if (e < 0) break;
        used[e] = 1;
        const int w = tail(border[e]) == cur ? head(border[e]) : tail(border[e]);
        if (on_path[w] >= 0) {
          ++r.holes;
          while (path.back() != w) {
            on_path[path.back()] = -1;
            path.pop_back();
          }
        } else {
          on_path[w] = static_cast<int>(path.size());
          path.push_back(w);
        }
      }
      if (path.size() > 1) ++r.holes;  // an open chain
      for (int v : path) on_path[v] = -1;
    }
  }
  return r;
}

std::vector<Component> splitComponents(const TriangleSoup& soup) {
  const int nv = static_cast<int>(soup.points.size());
  const int nf = static_cast<int>(soup.triangles.size());
  std::vector<char> valid(nf, 0);
  for (int f = 0; f < nf; ++f) valid[f] = inRange(soup.triangles[f], nv);
  const EdgeGroups eg = groupEdges(soup.triangles, valid);
  UnionFind uf(nf);
  for (std::size_t g = 0; g + 1 < eg.start.size(); ++g)
    for (int i = eg.start[g] + 1; i < eg.start[g + 1]; ++i) uf.unite(eg.order[eg.start[g]] / 3, eg.order[i] / 3);
  std::vector<int> comp_of_root(nf, -1);
  std::vector<Component> comps;
  for (int f = 0; f < nf; ++f) {
    if (!valid[f]) continue;
    const int r = uf.find(f);
    if (comp_of_root[r] < 0) {
      comp_of_root[r] = static_cast<int>(comps.size());
      comps.emplace_back();
    }
    comps[comp_of_root[r]].face_ids.push_back(f);
  }
  std::vector<int> local(nv, -1);
  for (Component& c : comps) {
    for (int f : c.face_ids) {
      Tri t;
      for (int k = 0; k < 3; ++k) {
        const int v = soup.triangles[f][k];
        if (local[v] < 0) {
          local[v] = static_cast<int>(c.vertex_ids.size());
          c.vertex_ids.push_back(v);
          c.soup.points.push_back(soup.points[v]);
        }
        t[k] = local[v];
      }
      c.soup.triangles.push_back(t);
    }
    for (int v : c.vertex_ids) local[v] = -1;
  }
  std::stable_sort(comps.begin(), comps.end(),
                   [](const Component& a, const Component& b) { return a.face_ids.size() > b.face_ids.size(); });
  return comps;
}

bool orientOutward(TriangleSoup& soup) {
  const int nv = static_cast<int>(soup.points.size());
  double volume = 0;
  for (const Tri& t : soup.triangles) {
    if (!inRange(t, nv)) continue;
    volume += soup.points[t[0]].dot(soup.points[t[1]].cross(soup.points[t[2]]));
  }
  if (!(volume < 0)) return false;
  for (Tri& t : soup.triangles) std::swap(t[1], t[2]);
  return true;
}

}  // namespace ropecage::core
