// ropecage/topology/homology.hpp — a homology basis of a closed surface, the
// solid's cycles and linking numbers (what makes a ring a cage, beyond the
// paper: shared/paper-notes.md, "Beyond the paper").
//
// Method: tree–cotree decomposition (D. Eppstein, "Dynamic generators of
// topologically embedded graphs", SODA 2003), with the primal tree the
// shortest-path tree of the edge graph from one root (as in J. Erickson,
// K. Whittlesey, "Greedy optimal homotopy and homology generators", SODA
// 2005). T = shortest-path tree, C = a spanning tree of the dual graph using
// only edges not in T (breadth first from face 0), X = the 2g edges in
// neither. For x_i ∈ X:
//   - the primal loop X_i = tree path + x_i + tree path (vertices, on the
//     surface; the common part of the two tree paths is cut off),
//   - the dual loop D_i = x_i crossed from its left face to its right face,
//     closed through C (faces, crossed edges).
// D_i crosses no edge of T and no x_j but x_i, so X_i · D_j = δ_ij: the
// coefficients of any closed walk W of the edge graph in the basis {X_i} are
// b_i(W) = Σ_{e∈W} (signed number of times D_i crosses e).
//
// Linking: every D_k pushed slightly into the solid (along the inward face
// normals) is a cycle of the solid; they span H1(solid) (the surface's H1
// maps onto it), and g of them whose linking columns are independent are
// the *solid basis*. lk(X_i, D_k⁻) is computed once in 3-D by counting
// signed crossings of a projection (exact integers, retried in another
// direction when a crossing is too close to call); any closed walk W on the
// surface then has lk(W, D_k⁻) = Σ_i b_i(W) · lk(X_i, D_k⁻). By Alexander
// duality the linking pairing between the solid's cycles and the cycles
// around it is perfect: W is linked with the solid (non-trivial in H1 of
// the space around the object) iff some lk(W, D_k⁻), k in the solid basis,
// is non-zero. A separating curve has b = 0, hence no linking.
//
// Contract: the mesh is closed, connected and oriented (SurfaceMesh); the
// root is a vertex. computeHomology throws InputError on a bad root or a
// disconnected mesh. Cost: one Dijkstra, two tree sweeps, O(Σ|D_k|) for the
// coefficients and (2g)² projections of polylines (grid-accelerated).
#pragma once

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "ropecage/core/mesh.hpp"

namespace ropecage::topology {

struct HomologyOptions {
  /// The dual loops are pushed into the solid by this fraction of the length
  /// of the edge they cross (and of the mean edge length at face centres).
  double push_fraction = 1e-3;
};

/// A closed walk of the edge graph: consecutive vertices (cyclically) are
/// joined by an edge. Its length is in metres.
struct VertexLoop {
  std::vector<int> vertices;
  double length = 0;
};

struct HomologyBasis {
  int genus = 0;
  int root = -1;  ///< root vertex of the shortest-path tree
  /// Shortest-path tree of the edge graph: distance from the root (m) and
  /// the halfedge from parent to vertex (−1 at the root).
  std::vector<double> distance;
  std::vector<int> parent_halfedge;
  std::vector<int> depth;
  /// X: the 2g generator halfedges, in edge order; generator i is oriented
  /// as generators[i] (tail → head).
  std::vector<int> generators;
  std::vector<VertexLoop> primal_loops;             ///< X_i, on the surface
  std::vector<std::vector<core::Vec3>> dual_loops;  ///< D_k, pushed into the solid (closed polylines)
  /// linking_matrix[i][k] = lk(X_i, D_k⁻).
  std::vector<std::vector<int>> linking_matrix;
  /// g indices k (ascending) whose D_k⁻ form a basis of H1(solid; Q): the
  /// "solid's cycles" linking numbers are given against.
  std::vector<int> solid_basis;

  /// Coefficient vector (2g entries) of the closed walk in the basis {X_i}.
  /// Throws std::invalid_argument when consecutive vertices are not adjacent.
  std::vector<int> classOfWalk(const core::SurfaceMesh& mesh, const std::vector<int>& walk) const;
  /// Coefficients of the loop "tree path + edge(h) + tree path" (h not in the tree).
  std::vector<int> classOfEdge(const core::SurfaceMesh& mesh, int halfedge) const;
  /// Linking numbers (g entries) with the solid basis of a class from classOf*().
  std::vector<int> linkingOf(const std::vector<int>& cls) const;
  /// The solid's cycles: dual_loops[solid_basis[k]].
  std::vector<std::vector<core::Vec3>> solidCycles() const;

  /// The loop through the tree closed by halfedge h (tail → head), with the
  /// common part of the two tree paths removed.
  VertexLoop treeLoop(const core::SurfaceMesh& mesh, int halfedge) const;
  bool inTree(const core::SurfaceMesh& mesh, int halfedge) const;

  // CSR of the crossing coefficients: edge e has entries
  // [coef_begin[e], coef_begin[e+1]) of (generator, coefficient relative to
  // edgeHalfedge(e)).
  std::vector<int> coef_begin;
  std::vector<std::pair<int, int>> coef;
};

/// Tree–cotree basis rooted at `root`, dual loops pushed inside, linking matrix
/// and solid basis. Genus 0 gives an empty basis.
HomologyBasis computeHomology(const core::SurfaceMesh& mesh, int root, const HomologyOptions& options = {});

/// Greedy choice of linearly independent integer vectors (exact, fraction-
/// free): the indices, in order, of the vectors independent of the chosen
/// ones before them, at most `want`. Given classes shortest first, that is
/// Erickson–Whittlesey's greedy basis. All vectors must have one length.
std::vector<int> independentVectors(const std::vector<std::vector<int>>& vectors,
                                    int want = std::numeric_limits<int>::max());

/// Candidate loops for linked rings: loops "tree path + edge + tree path"
/// linked with the solid, from the basis' own tree and from shortest-path
/// trees grown from `roots` (Erickson–Whittlesey's greedy basis takes such
/// loops from every vertex; the planner samples the roots at the critical
/// points of the field, where handles attach). Loops are grouped by linking
/// vector up to sign; classes with a linking number beyond ±max_linking are
/// left out; per class the `per_class` shortest loops that share less than
/// half their vertices. The classes of a greedy basis (each the shortest
/// class independent of the shorter ones) come first, then the others by
/// their shortest loop, at most `max_classes` classes (and at least the basis).
struct LoopSearchOptions {
  int max_classes = 0;
  int per_class = 1;
  int max_linking = 1;
  /// Trees from the roots stop at this distance (m).
  double radius = std::numeric_limits<double>::infinity();
  std::vector<int> roots;
  /// At most this many roots are searched (in the order given).
  int max_roots = std::numeric_limits<int>::max();
  /// Skip a root closer than this (m) to an earlier root (its loops add little).
  double cover_radius = 0;
};
struct LinkedLoop {
  VertexLoop loop;
  std::vector<int> linking;  ///< canonical sign: first non-zero entry > 0
};
std::vector<LinkedLoop> shortLinkedLoops(const core::SurfaceMesh& mesh, const HomologyBasis& basis,
                                         const LoopSearchOptions& options);

/// shortLinkedLoops one root at a time, for roots that become known while
/// other work runs (the planner's flood): constructing it searches the
/// basis' own tree (`options.roots` is not read); addRoot() then the roots in
/// order; result() the loops. Given the same roots in the same order it
/// returns what shortLinkedLoops returns (which is built on it). It keeps
/// references to `mesh` and `basis`: they must outlive it.
class LinkedLoopSearch {
 public:
  LinkedLoopSearch(const core::SurfaceMesh& mesh, const HomologyBasis& basis, const LoopSearchOptions& options);
  ~LinkedLoopSearch();
  LinkedLoopSearch(const LinkedLoopSearch&) = delete;
  LinkedLoopSearch& operator=(const LinkedLoopSearch&) = delete;
  /// Grows the tree from `root` and collects its loops; false, doing
  /// nothing, for a root out of range, within cover_radius of an earlier
  /// one, or past max_roots.
  bool addRoot(int root);
  /// No root will be searched any more (max_roots reached, or no local trees).
  bool done() const;
  std::vector<LinkedLoop> result() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Linking number of two disjoint closed polylines by the signed crossings
/// of a projection (exact integer; projections where a crossing is within
/// rounding of degenerate are rejected and another direction is tried).
/// Throws std::runtime_error when no direction in the fixed set works
/// (curves that touch).
int linkingNumber(const std::vector<core::Vec3>& a, const std::vector<core::Vec3>& b);

/// Gauss linking integral of two closed polylines, evaluated exactly per
/// pair of segments (signed solid angles, K. Klenin, J. Langowski,
/// Biopolymers 54, 2000): an independent check of linkingNumber(), O(|a|·|b|).
double gaussLinkingIntegral(const std::vector<core::Vec3>& a, const std::vector<core::Vec3>& b);

}  // namespace ropecage::topology
