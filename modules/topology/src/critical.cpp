#include "ropecage/topology/critical.hpp"

#include <algorithm>
#include <array>
#include <numeric>
#include <stdexcept>
#include <utility>

namespace ropecage::topology {

using core::InputError;
using core::SurfaceMesh;

std::string toString(CriticalKind kind) {
  switch (kind) {
    case CriticalKind::Split: return "split";
    case CriticalKind::Merge: return "merge";
    case CriticalKind::Tail: return "tail";
    case CriticalKind::Minimum: return "minimum";
  }
  return "?";
}

std::vector<double> FloodResult::criticalValues() const {
  std::vector<double> c{0.0};
  for (const auto& p : points) c.push_back(p.value);
  std::sort(c.begin(), c.end());
  c.erase(std::unique(c.begin(), c.end()), c.end());
  return c;
}

namespace {

/// The flooded region F as a surface with boundary (vertices split where F
/// touches itself only at a vertex) and incremental loop counting.
class Flood {
 public:
  explicit Flood(const SurfaceMesh& m) : m_(m), in_(m.numFaces(), 0) {}

  bool inF(int f) const { return in_[f] != 0; }
  bool isBoundary(int h) const { return inF(SurfaceMesh::faceOf(h)) && !inF(SurfaceMesh::faceOf(m_.twin(h))); }

  /// Next boundary halfedge after boundary halfedge h, turning around head(h)
  /// through the faces of F (region side), so loops are the boundary
  /// components of the vertex-split region.
  int nextBoundary(int h) const {
    int g = SurfaceMesh::next(h);
    while (inF(SurfaceMesh::faceOf(m_.twin(g)))) g = SurfaceMesh::next(m_.twin(g));
    return g;
  }

  /// Number of maximal runs of F-faces around v (1 when all are in F, 0 when none).
  int sectors(int v) const {
    const int h0 = m_.vertexHalfedge(v);
    int h = h0, in = 0, total = 0, runs = 0;
    do {
      const bool a = inF(SurfaceMesh::faceOf(h));
      const bool b = inF(SurfaceMesh::faceOf(m_.rotateCCW(h)));
      in += a;
      ++total;
      if (a && !b) ++runs;
      h = m_.rotateCCW(h);
    } while (h != h0);
    if (in == 0) return 0;
    if (in == total) return 1;
    return runs;
  }

  /// Boundary halfedges leaving or entering the corners of face f.
  void cornerBoundary(int f, std::vector<int>& out) const {
    out.clear();
    for (int k = 0; k < 3; ++k) {
      const int v = m_.face(f)[k];
      const int h0 = m_.vertexHalfedge(v);
      int h = h0;
      do {
        if (isBoundary(h)) out.push_back(h);
        if (isBoundary(m_.twin(h))) out.push_back(m_.twin(h));
        h = m_.rotateCCW(h);
      } while (h != h0);
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }

  /// Number of distinct boundary loops through `starts`. All traces advance
  /// in lock-step; a trace reaching another group's start takes over that
  /// group's walk, a trace reaching its own group's start has closed its
  /// loop; it stops when at most one trace is still walking.
  int countLoops(const std::vector<int>& starts) {
    const int k = static_cast<int>(starts.size());
    if (k == 0) return 0;
    if (k == 1) return 1;
    pos_.assign(starts.begin(), starts.end());
    parent_.resize(k);
    std::iota(parent_.begin(), parent_.end(), 0);
    walker_.resize(k);
    std::iota(walker_.begin(), walker_.end(), 0);  // active walker of each group root
    active_.assign(k, 1);
    int n_active = k, closed = 0;
    auto find = [&](int i) {
      while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
      return i;
    };
    while (n_active > 1) {
      for (int t = 0; t < k && n_active > 1; ++t) {
        if (!active_[t]) continue;
        pos_[t] = nextBoundary(pos_[t]);
        const auto it = std::lower_bound(starts.begin(), starts.end(), pos_[t]);
        if (it == starts.end() || *it != pos_[t]) continue;
        const int j = static_cast<int>(it - starts.begin());
        const int rt = find(t), rj = find(j);
        if (rt == rj) {
          ++closed;
          active_[t] = 0;
          --n_active;
        } else {
          const int a = walker_[rj];
          pos_[t] = pos_[a];
          active_[a] = 0;
          --n_active;
          parent_[rj] = rt;
          walker_[rt] = t;
        }
      }
    }
    return closed + n_active;
  }

  struct Delta {
    int euler = 0;
    int loops = 0;
  };

  /// Adds face f to F; returns the change of χ(F) and of the loop count.
  Delta insert(int f) {
    Delta d;
    int shared = 0;
    std::array<char, 3> across{};
    for (int k = 0; k < 3; ++k) {
      across[k] = inF(SurfaceMesh::faceOf(m_.twin(3 * f + k)));
      shared += across[k];
    }
    // Fast paths (most insertions): the face is glued along one edge to F
    // and its third vertex is new, or along two edges around a vertex whose
    // only gap it fills. Neither changes χ(F) nor the number of loops.
    if (shared == 1) {
      int k = 0;
      while (!across[k]) ++k;
      const int c = m_.tail(SurfaceMesh::prev(3 * f + k));  // vertex opposite the shared edge
      if (sectors(c) == 0) {
        in_[f] = 1;
        return d;
      }
    } else if (shared == 2) {
      int k = 0;
      while (across[k]) ++k;  // the edge not shared
      const int c = m_.tail(SurfaceMesh::prev(3 * f + k));
      if (sectors(c) == 1) {
        in_[f] = 1;
        return d;
      }
    }
    std::array<int, 3> sec_before{};
    for (int k = 0; k < 3; ++k) sec_before[k] = sectors(m_.face(f)[k]);
    cornerBoundary(f, starts_);
    const int before = countLoops(starts_);
    in_[f] = 1;
    cornerBoundary(f, starts_);
    const int after = countLoops(starts_);
    int dv = 0;
    for (int k = 0; k < 3; ++k) dv += sectors(m_.face(f)[k]) - sec_before[k];
    d.euler = 1 - (3 - shared) + dv;
    d.loops = after - before;
    return d;
  }

 private:
  const SurfaceMesh& m_;
  std::vector<char> in_;
  std::vector<int> starts_, pos_, parent_, walker_;
  std::vector<char> active_;
};

}  // namespace

struct Flooder::Impl {
  const SurfaceMesh& mesh;
  Flood flood;
  std::vector<int> rank;  // −1 until added
  std::vector<int> incident;  // scratch: faces whose top vertex is the one added
  FloodResult r;
  int loops = 0;
  int added = 0;
  int last = -1;  // the vertex added last
  double last_value = 0;
  bool ordered = true;

  Impl(const SurfaceMesh& m, const std::vector<int>& sources) : mesh(m), flood(m), rank(m.numVertices(), -1) {
    const int nv = m.numVertices();
    if (sources.empty()) throw InputError("flood: no ground vertices");
    std::vector<char> is_source(nv, 0);
    for (int s : sources) {
      if (s < 0 || s >= nv) throw InputError("flood: source vertex out of range");
      is_source[s] = 1;
    }
    r.mesh_euler = m.eulerCharacteristic();
    // F₀: every face touching the ground, in index order (no field needed).
    for (int f = 0; f < m.numFaces(); ++f) {
      const core::Tri& t = m.face(f);
      if (!(is_source[t[0]] || is_source[t[1]] || is_source[t[2]])) continue;
      const auto d = flood.insert(f);
      r.ground_euler += d.euler;
      loops += d.loops;
      ++r.ground_faces;
    }
    r.ground_loops = loops;
  }

  void add(int v, double value) {
    if (last >= 0 && !(value > last_value || (value == last_value && v > last))) ordered = false;
    last = v;
    last_value = value;
    rank[v] = added++;
    // The faces whose largest vertex rank is v's, by their other two ranks
    // descending-lexicographic: the global order of the face keys.
    incident.clear();
    const int h0 = mesh.vertexHalfedge(v);
    int h = h0;
    do {
      const int f = SurfaceMesh::faceOf(h);
      const int a = mesh.head(h), b = mesh.tail(SurfaceMesh::prev(h));
      if (rank[a] >= 0 && rank[b] >= 0 && !flood.inF(f)) incident.push_back(f);
      h = mesh.rotateCCW(h);
    } while (h != h0);
    auto key = [&](int f) {
      const core::Tri& t = mesh.face(f);
      int x = -1, y = -1;  // the two ranks other than v's: x the larger
      for (int k = 0; k < 3; ++k) {
        if (t[k] == v) continue;
        const int q = rank[t[k]];
        if (q > x) {
          y = x;
          x = q;
        } else {
          y = q;
        }
      }
      return std::pair<int, int>{x, y};
    };
    std::sort(incident.begin(), incident.end(), [&](int f, int g) { return key(f) < key(g); });
    for (int f : incident) {
      const auto d = flood.insert(f);
      loops += d.loops;
      if (d.euler == 0 && d.loops == 0) continue;
      // Fewest events that explain (Δχ, Δb): minima and tails raise χ by one,
      // splits and merges lower it; minima and splits add a loop, tails and
      // merges remove one.
      const int a = (d.euler + d.loops) / 2;  // minima − merges
      const int b = (d.euler - d.loops) / 2;  // tails − splits
      auto put = [&](CriticalKind kind, int count) {
        for (int i = 0; i < count; ++i) r.points.push_back({v, f, value, kind});
      };
      put(CriticalKind::Minimum, std::max(a, 0));
      put(CriticalKind::Merge, std::max(-a, 0));
      put(CriticalKind::Tail, std::max(b, 0));
      put(CriticalKind::Split, std::max(-b, 0));
      r.minima += std::max(a, 0);
      r.merges += std::max(-a, 0);
      r.tails += std::max(b, 0);
      r.splits += std::max(-b, 0);
    }
  }
};

Flooder::Flooder(const SurfaceMesh& mesh, const std::vector<int>& sources)
    : impl_(std::make_unique<Impl>(mesh, sources)) {}
Flooder::~Flooder() = default;

bool Flooder::accepts(int vertex) const {
  return vertex >= 0 && vertex < impl_->mesh.numVertices() && impl_->rank[vertex] < 0;
}

void Flooder::add(int vertex, double value) {
  if (!accepts(vertex))
    throw std::invalid_argument("Flooder::add: vertex " + std::to_string(vertex) + " out of range or added twice");
  impl_->add(vertex, value);
}

int Flooder::added() const { return impl_->added; }

const std::vector<CriticalPoint>& Flooder::points() const { return impl_->r.points; }

bool Flooder::ordered() const { return impl_->ordered; }

FloodResult Flooder::finish() {
  Impl& s = *impl_;
  if (s.added != s.mesh.numVertices())
    throw std::logic_error("Flooder::finish: " + std::to_string(s.added) + " of " +
                           std::to_string(s.mesh.numVertices()) + " vertices added");
  FloodResult r = std::move(s.r);
  r.flood_euler = r.ground_euler + r.minima - r.splits - r.merges + r.tails;
  r.final_loops = s.loops;
  return r;
}

FloodResult floodCriticalPoints(const SurfaceMesh& mesh, const std::vector<double>& field,
                                const std::vector<int>& sources) {
  const int nv = mesh.numVertices();
  if (static_cast<int>(field.size()) != nv)
    throw InputError("flood: field has " + std::to_string(field.size()) + " values for " + std::to_string(nv) +
                     " vertices");
  Flooder flooder(mesh, sources);
  // Vertex rank: order by (value, index) — a symbolic perturbation that
  // makes every comparison strict.
  std::vector<int> order(nv);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return field[a] < field[b] || (field[a] == field[b] && a < b); });
  for (int v : order) flooder.add(v, field[v]);
  return flooder.finish();
}

}  // namespace ropecage::topology
