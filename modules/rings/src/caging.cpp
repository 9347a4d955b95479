#include "ropecage/rings/caging.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>

namespace ropecage::rings {

using core::SurfaceMesh;

CagingAnalyzer::CagingAnalyzer(const SurfaceMesh& mesh, const std::vector<double>& field, const CagingOptions& o,
                               std::vector<int> landmarks)
    : mesh_(mesh), field_(field), landmarks_(std::move(landmarks)) {
  const int s = std::max(1, o.sweep_levels);
  gmax_ = *std::max_element(field.begin(), field.end());
  for (int j = 0; j < s; ++j) levels_.push_back((j + 0.5) / s * gmax_);
  for (int v = 0; v < mesh.numVertices(); ++v)
    if (field[v] == 0.0) ground_.push_back(v);
}

const std::vector<CagingAnalyzer::Piece>& CagingAnalyzer::pieces() const {
  std::call_once(pieces_once_, [this] { buildPieces(); });
  return pieces_;
}

void CagingAnalyzer::buildPieces() const {
  const SurfaceMesh& mesh = mesh_;
  const std::vector<double>& field = field_;
  const int s = static_cast<int>(levels_.size());
  const double gmax = gmax_;
  // Isocurve segments per (face, level), joined into pieces across the
  // edges they cross: union-find, with a slot per (edge, level crossing it)
  // holding the first segment seen there.
  struct Segment {
    int level;
    float length;
    int above, below;
  };
  std::vector<Segment> segments;
  std::vector<int> parent;
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  const int ne = mesh.numEdges();
  std::vector<int> edge_j0(ne), edge_off(ne + 1, 0);
  // First level ≥ x: the uniform spacing's guess, corrected by the exact comparison.
  auto firstLevelAtLeast = [&](double x) {
    int j = gmax > 0 ? static_cast<int>(std::clamp(std::ceil(x / gmax * s - 0.5), 0.0, double(s))) : 0;
    while (j > 0 && levels_[j - 1] >= x) --j;
    while (j < s && levels_[j] < x) ++j;
    return j;
  };
  for (int e = 0; e < ne; ++e) {  // levels c with min ≤ c < max cross the edge
    const int h = mesh.edgeHalfedge(e);
    const double ga = field[mesh.tail(h)], gb = field[mesh.head(h)];
    const int j0 = firstLevelAtLeast(std::min(ga, gb));
    edge_j0[e] = j0;
    edge_off[e + 1] = edge_off[e] + (firstLevelAtLeast(std::max(ga, gb)) - j0);
  }
  segments.reserve(edge_off[ne]);  // each segment crosses two edges, each (edge, level) has two segments
  parent.reserve(edge_off[ne]);
  std::vector<int> first_at(edge_off[ne], -1);
  for (int f = 0; f < mesh.numFaces(); ++f) {
    const core::Tri& t = mesh.face(f);
    double lo = field[t[0]], hi = lo;
    for (int k = 1; k < 3; ++k) {
      lo = std::min(lo, field[t[k]]);
      hi = std::max(hi, field[t[k]]);
    }
    if (!(hi > lo) || gmax <= 0) continue;
    const int j0 = std::max(0, static_cast<int>(std::ceil(lo / gmax * s - 0.5)));
    for (int j = j0; j < s && levels_[j] < hi; ++j) {
      const double c = levels_[j];
      if (c <= lo) continue;
      Vec3 pts[2];
      int edges[2];
      int np = 0;
      for (int k = 0; k < 3 && np < 2; ++k) {
        const int a = t[k], b = t[(k + 1) % 3];
        const double ga = field[a], gb = field[b];
        if ((ga > c) != (gb > c)) {
          const double u = (ga - c) / (ga - gb);
          edges[np] = mesh.edge(3 * f + k);
          pts[np++] = (1 - u) * mesh.position(a) + u * mesh.position(b);
        }
      }
      if (np != 2) continue;
      Segment g{j, static_cast<float>((pts[1] - pts[0]).norm()), -1, -1};
      for (int k = 0; k < 3; ++k) (field[t[k]] > c ? g.above : g.below) = t[k];
      if (g.above < 0 || g.below < 0) continue;
      const int id = static_cast<int>(segments.size());
      segments.push_back(g);
      parent.push_back(id);
      for (int e : edges) {
        int& first = first_at[edge_off[e] + (j - edge_j0[e])];
        if (first < 0) first = id;
        else parent[find(id)] = find(first);
      }
    }
  }
  std::vector<int> piece_of(segments.size(), -1);
  for (size_t i = 0; i < segments.size(); ++i) {
    const int root = find(static_cast<int>(i));
    if (piece_of[root] < 0) {
      piece_of[root] = static_cast<int>(pieces_.size());
      pieces_.push_back({segments[i].level, 0.0, segments[i].above, segments[i].below});
    }
    pieces_[piece_of[root]].length += segments[i].length;
  }
}

namespace {

/// Per-thread scratch of analyze(), cleared by stamps instead of refilled.
struct CutScratch {
  std::vector<unsigned> face_stamp;   // face -> stamp when the ring crosses it
  std::vector<int> face_portal;       // face -> portal index (valid with the stamp)
  std::vector<unsigned> piece_stamp;  // piece -> stamp when reached
  std::vector<unsigned char> piece_side;
  std::vector<int> queue[2];
  unsigned stamp = 0;
  unsigned next(size_t faces, size_t pieces) {
    if (face_stamp.size() < faces) {
      face_stamp.assign(faces, 0);
      face_portal.assign(faces, -1);
    }
    if (piece_stamp.size() < pieces) {
      piece_stamp.assign(pieces, 0);
      piece_side.assign(pieces, 0);
    }
    if (++stamp == 0) {
      std::fill(face_stamp.begin(), face_stamp.end(), 0);
      std::fill(piece_stamp.begin(), piece_stamp.end(), 0);
      stamp = 1;
    }
    return stamp;
  }
};

/// This thread's scratch, behind a call the compiler cannot see through (a
/// visible thread-local is looked up again in every helper specialised for it).
__attribute__((noinline)) CutScratch& threadScratch() {
  thread_local CutScratch scratch;
  return scratch;
}

}  // namespace

CagingAnalysis CagingAnalyzer::analyze(const Sleeve& sleeve, const std::vector<SurfacePoint>& ring) const {
  CagingAnalysis r;
  const auto& p = sleeve.portals;
  const int n = static_cast<int>(p.size());
  const int nf = mesh_.numFaces();
  CutScratch& S = threadScratch();
  const unsigned token = S.next(nf, static_cast<size_t>(nf) + 2 * n);
  for (int i = 0; i < n; ++i) {
    const int f = SurfaceMesh::faceOf(p[i]);
    if (S.face_stamp[f] == token) r.simple = false;
    S.face_stamp[f] = token;
    S.face_portal[f] = i;
  }
  if (!r.simple) {
    r.escape_margin = std::numeric_limits<double>::quiet_NaN();
    return r;
  }
  // The surface cut along the ring's strip: every uncut face is a piece, and
  // every face the ring crosses is split into its left and right piece
  // (nf + 2i, nf + 2i + 1); pieces meet across uncut edges and, along the
  // strip, left meets left and right meets right.
  auto visit = [&](int f) { return S.face_stamp[f] == token ? S.face_portal[f] : -1; };
  auto exitsNext = [&](int i) { return mesh_.twin(p[(i + 1) % n]) == SurfaceMesh::next(p[i]); };
  // Piece of face(h) that holds the whole of edge(h) (h is not a portal edge).
  auto pieceOf = [&](int h) {
    const int g = SurfaceMesh::faceOf(h);
    const int i = visit(g);
    if (i < 0) return g;
    return nf + 2 * i + (exitsNext(i) ? 0 : 1);  // third edge: left when exiting through next
  };
  // Flood the left and the right side in turns from the two pieces of the
  // first crossed face: when one side's flood ends without meeting the
  // other, that side is complete and every piece not reached is the other's
  // (a connected surface cut along a simple closed curve falls into at most
  // two parts). Costs the smaller side, not the whole mesh.
  for (int k = 0; k < 2; ++k) {
    S.queue[k].clear();
    S.queue[k].push_back(nf + k);
    S.piece_stamp[nf + k] = token;
    S.piece_side[nf + k] = static_cast<unsigned char>(k);
  }
  size_t head[2] = {0, 0};
  bool met = false;
  int done = -1;  // the side whose flood ended
  auto reach = [&](int piece, int k) {
    if (S.piece_stamp[piece] == token) {
      if (S.piece_side[piece] != k) met = true;
      return;
    }
    S.piece_stamp[piece] = token;
    S.piece_side[piece] = static_cast<unsigned char>(k);
    S.queue[k].push_back(piece);
  };
  while (!met && done < 0) {
    for (int k = 0; k < 2 && !met && done < 0; ++k) {
      if (head[k] == S.queue[k].size()) {
        done = k;
        break;
      }
      const int x = S.queue[k][head[k]++];
      if (x < nf) {
        for (int c = 0; c < 3; ++c) reach(pieceOf(mesh_.twin(3 * x + c)), k);
        continue;
      }
      const int i = (x - nf) / 2;
      const bool is_left = (x - nf) % 2 == 0;
      reach(nf + 2 * ((i + n - 1) % n) + (is_left ? 0 : 1), k);
      reach(nf + 2 * ((i + 1) % n) + (is_left ? 0 : 1), k);
      const bool exits_next = exitsNext(i);
      if (exits_next == is_left) {  // this piece holds the face's third edge
        const int third = exits_next ? SurfaceMesh::prev(p[i]) : SurfaceMesh::next(p[i]);
        reach(pieceOf(mesh_.twin(third)), k);
      }
    }
  }
  r.separating = !met;
  if (!r.separating) {
    r.escape_margin = std::numeric_limits<double>::infinity();
    return r;
  }
  // Side of a piece: the side that reached it, else the side whose flood did not end.
  auto sideOfPiece = [&](int piece) {
    return S.piece_stamp[piece] == token ? static_cast<int>(S.piece_side[piece]) : 1 - done;
  };
  // Side of a vertex (0 left, 1 right): the side of the piece holding it at
  // its first halfedge's face.
  auto sideOf = [&](int v) {
    const int h = mesh_.vertexHalfedge(v);
    const int g = SurfaceMesh::faceOf(h);
    const int i = visit(g);
    if (i < 0) return sideOfPiece(g);
    const bool is_left = v == mesh_.tail(p[i]) || (v != mesh_.head(p[i]) && exitsNext(i));
    return sideOfPiece(nf + 2 * i + (is_left ? 0 : 1));
  };
  for (int v : ground_)
    r.sides[sideOf(v)].touches_ground = true;
  for (int v : landmarks_) r.landmark_sides.push_back(static_cast<signed char>(sideOf(v)));
  {
    int counted = 0;  // uncut faces of the completed side; the rest are the other's
    for (int x : S.queue[done])
      if (x < nf) ++counted;
    r.sides[done].faces = counted;
    r.sides[1 - done].faces = nf - n - counted;
  }
  // Ring's own field range (interpolated at its points).
  double rmin = std::numeric_limits<double>::infinity(), rmax = -rmin;
  for (const SurfacePoint& q : ring) {
    const double g = q.onVertex() ? field_[q.vertex] : (1 - q.t) * field_[q.a] + q.t * field_[q.b];
    rmin = std::min(rmin, g);
    rmax = std::max(rmax, g);
  }
  const int s = static_cast<int>(levels_.size());
  std::vector<double> acc(2 * s, 0.0);
  for (const Piece& piece : pieces()) {
    const double c = levels_[piece.level];
    if (c >= rmin && c <= rmax) continue;
    acc[sideOf(c > rmax ? piece.above : piece.below) * s + piece.level] += piece.length;
  }
  const double len = closedLength(ring);
  r.escape_margin = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 2; ++k) {
    double w = len;
    for (int j = 0; j < s; ++j) w = std::max(w, acc[k * s + j]);
    r.sides[k].width = w;
    r.sides[k].margin = w - len;
    r.escape_margin = std::min(r.escape_margin, r.sides[k].margin);
  }
  return r;
}

}  // namespace ropecage::rings
