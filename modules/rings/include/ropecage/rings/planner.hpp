// ropecage/rings/planner.hpp — the ring planner: closed manifold mesh in, the
// caging rings a user needs out (paper §III, Kwok et al., "Rope Caging and
// Grasping", ICRA 2016, plus the caging analysis of shared/paper-notes.md,
// "Beyond the paper").
//
// Steps (each timed in PlanResult::timings):
//  1. field     — AGD from the ground (topology/field.hpp);
//  2. flooding  — critical points, Euler's relation checked (topology/critical.hpp);
//  3. isocurves — k uniform isovalues plus one per otherwise missed branch,
//                 every loop with its branch (arc of the Reeb graph) (isocurve.hpp);
//  4. homology  — tree–cotree basis rooted at the lowest vertex, the solid's
//                 cycles and the linking matrix (topology/homology.hpp); and,
//                 so that classes no isocurve crosses are tried too (a loop
//                 through a bolt hole around its bridge), the shortest
//                 "tree path + edge + tree path" loops of every linked class
//                 as extra initial rings;
//  5. stretching — every initial ring stretched to a closed geodesic
//                 (stretch.hpp), shortest first, in waves of a fixed size run
//                 on `threads` threads. A ring stops early when it enters the
//                 faces an earlier ring of its branch swept on its way (it
//                 would end the same way: merged, or collapsed) or comes
//                 within merge_tolerance of a converged ring (early_merge).
//                 Every ring of a wave sees only the waves before it, so the
//                 result does not depend on the number of threads;
//  6. stability — only strict local minima are kept (stability.hpp): a
//                 displaced copy that collapses drops the ring, one that comes
//                 back shorter replaces it;
//  7. merging   — rings within merge_tolerance of each other are one ring;
//     exploring — the shortest ring of each class of the greedy basis of
//                 linked classes displaced by 2, 4, 8, … rows to each side
//                 and stretched again; a shorter stable ring it comes back to
//                 is added, the old one becomes its alternate
//                 (HomologyRingOptions::explore_rows);
//  8. caging    — certificate, inward normals, homology class and linking
//                 numbers (linking.hpp), and for separating rings the sides
//                 and escape margins (caging.hpp);
//  9. cages     — one ring per cage: linked rings with the same linking
//                 numbers (up to sign), waists splitting the critical points
//                 the same way (same branch) are one cage; the shortest is the
//                 ring, the others its `alternates`. Waists whose escape margin
//                 is below caging.min_escape_margin · length are dropped;
//                 non-separating rings that are not linked stay, with cage
//                 None and the reason. Rings are ranked and sorted by rank.
#pragma once

#include <string>
#include <vector>

#include "ropecage/core/log.hpp"
#include "ropecage/rings/caging.hpp"
#include "ropecage/rings/certificate.hpp"
#include "ropecage/rings/stability.hpp"
#include "ropecage/rings/stretch.hpp"
#include "ropecage/topology/critical.hpp"
#include "ropecage/topology/field.hpp"
#include "ropecage/topology/homology.hpp"

namespace ropecage::rings {

/// Initial rings from the homology basis (step 4).
struct HomologyRingOptions {
  /// Start rings from the shortest loops of every linked class too (off: the
  /// paper's isocurve rings only; linking numbers are still computed).
  bool enabled = true;
  /// At most this many linked classes (times the genus), shortest first.
  int classes_per_genus = 2;
  /// Initial rings per linked class (its shortest tree loops).
  int loops_per_class = 2;
  /// Only classes whose linking numbers are all within ±this (1: loops
  /// around one or several handles once; a knotted tube's longitudes, which
  /// link its core several times, are left out).
  int max_linking = 1;
  /// Besides the tree from the lowest vertex, full shortest-path trees from
  /// up to this many split and merge critical points (where handles attach),
  /// in flooding order, skipping those closer than root_spacing to an
  /// earlier root; their loops find the shortest ring of classes the first
  /// tree only crosses with long loops.
  int roots = 8;
  /// ... or this many per handle, when that is more: a genus-g mesh has at
  /// least 2g split and merge points, and a handle none of the trees starts
  /// near may have its shortest class missed (a casting with nine bolt
  /// holes). The number of roots is max(roots, roots_per_genus · genus).
  int roots_per_genus = 2;
  /// Cap on the work of those trees, in vertices visited: the number of
  /// roots is then at most max(2, root_budget / #vertices).
  double root_budget = 2e6;
  /// Minimum distance between roots, as a fraction of the bounding-box diagonal.
  double root_spacing = 0.05;
  /// The solid's cycles are pushed inside by this fraction of the local edge length.
  double push_fraction = 1e-3;
  /// After the stability test, the shortest ring of every linked class is
  /// displaced by 2, 4, 8, … rows of vertices to each side (at most this
  /// many, and at most half its length away) and stretched again; a shorter
  /// stable ring found that way replaces it (the old one becomes an
  /// alternate), and is displaced in turn. On a tube whose width wavers (a
  /// scanned or remeshed bar) the class has many local minima a fraction of
  /// a percent apart, and the stability test reaches only the neighbouring
  /// one. 0 = off.
  int explore_rows = 64;
};

/// Large meshes are planned on a simplification first (simplify.hpp).
struct CoarseOptions {
  /// Meshes with at least this many faces get the coarse path; 0 = never.
  int above_faces = 150000;
  /// Faces of the simplification (≥ 1000).
  int faces = 40000;
};

struct PlannerOptions {
  topology::FieldOptions field;
  /// k: uniform isovalues i/(k+1)·g_max (the paper uses 50).
  int isovalues = 50;
  /// Add a ring between consecutive critical values no uniform isovalue separates.
  bool missed_branches = true;
  StretchOptions stretch;
  /// Rings closer than this fraction of the bounding-box diagonal (Hausdorff
  /// distance between their polylines, and difference of length) are merged.
  double merge_tolerance = 0.01;
  /// Stop stretching a ring as soon as it is within merge_tolerance of a ring
  /// that has already converged (it would merge with it anyway).
  bool early_merge = true;
  /// Stop stretching a ring as soon as its strip enters faces an earlier ring
  /// of the same branch swept while it stretched: it ends the same way.
  bool early_sweep = true;
  HomologyRingOptions homology;
  StabilityOptions stability;
  CoarseOptions coarse;
  CagingOptions caging;
  /// Threads for stretching, stability and caging (with two or more, the
  /// homology basis, the flood and some of the homology loops' trees run
  /// beside the field, the isocurve rings beside the rest of the loop search
  /// and then beside early stability tests of the rings already kept):
  /// 0 = std::thread::hardware_concurrency(). The result is the same for
  /// every value.
  int threads = 0;
  /// Log progress (step, fraction, elapsed, ETA) at info level for meshes
  /// with at least this many faces; 0 = never.
  int progress_faces = 100000;
};

/// Throws InputError naming the first invalid option.
void validateOptions(const PlannerOptions& options);

/// What a ring can cage (paper-notes, "Beyond the paper").
enum class CageKind {
  /// Linked with the solid (non-trivial in H1 of the space around the
  /// object): a closed rope on it cannot come off, whatever its length.
  Linked,
  /// Separating, with an escape margin of at least caging.min_escape_margin
  /// of its length: it cages a rope whose length lies between the ring's
  /// length and its escape width.
  Waist,
  /// Neither (non-separating but not linked, or not simple and not linked):
  /// no grasp is planned on it; `cage_reason` says why.
  None,
};
/// "linked", "waist", "none" (the spelling in result.json and ring_t).
std::string toString(CageKind kind);

struct PlannedRing {
  /// What the ring cages, and why not when None.
  CageKind cage = CageKind::None;
  std::string cage_reason;
  /// Linking numbers of the ring with the solid basis (PlanResult::homology,
  /// solidCycles(); sign depends on the ring's direction); empty for genus 0.
  /// Some non-zero entry ⇔ Linked.
  std::vector<int> linking;
  /// Homology class: 2g coefficients in the tree–cotree basis; all zero ⇔
  /// separating. Empty for genus 0.
  std::vector<int> homology;
  /// 0 = the best cage of the result, then 1, 2, …: linked cages first
  /// (shortest first: the tightest loop around the handle), then waists by
  /// escape margin relative to length (largest first). −1 = not a cage
  /// (None), and for alternates.
  int rank = -1;
  /// Other rings of the same cage (same linked class, or the same split of
  /// the surface), longer than this one, each a complete ring (its own
  /// alternates empty), sorted by length. Grasps may use them too.
  std::vector<PlannedRing> alternates;
  std::vector<SurfacePoint> points;
  std::vector<Vec3> normals;          ///< inward unit normals, parallel to points
  double length = 0;                  ///< final length (metres)
  Vec3 centroid = Vec3::Zero();       ///< length-weighted centre of the ring
  double initial_length = 0;          ///< length of the initial ring
  /// "isocurve" (paper §III-B) or "homology" (a shortest loop of a linked class).
  std::string source = "isocurve";
  double isovalue = 0;                ///< isovalue of the initial ring (isocurve rings; 0 otherwise)
  std::vector<double> merged_isovalues;  ///< isovalues of isocurve rings merged into this one (including its own)
  CagingAnalysis caging;
  Certificate certificate;
  bool converged = false;
  /// Strict local minimum by the stability test (stability.hpp).
  bool stable = false;
  int descents = 0;  ///< times the stability test replaced it by a shorter displaced copy
  int rounds = 0, pushes = 0;
  Sleeve sleeve;
};

struct PlanResult {
  topology::FieldResult field;
  topology::FloodResult flood;
  /// Homology basis of the surface: genus, the solid's cycles
  /// (solidCycles(), pushed inside) the linking numbers refer to.
  topology::HomologyBasis homology;
  std::vector<double> isovalues;      ///< every isovalue used
  /// The cages, sorted by rank (0 first), then the rings with cage None (by length).
  std::vector<PlannedRing> rings;
  int initial_rings = 0;              ///< isocurve loops extracted
  int homology_rings = 0;             ///< initial rings from shortest loops of linked classes
  int collapsed = 0;                  ///< removed: shrank to a point (or entered a collapsed ring's sweep)
  int merged = 0;                     ///< removed: converged onto another ring (or stopped next to one)
  int stopped_early = 0;              ///< of collapsed + merged: stopped before converging (early_sweep, early_merge)
  int unstable = 0;                   ///< removed by the stability test (a displaced copy collapsed)
  int descended = 0;                  ///< rings the stability test replaced by a shorter one
  int explored = 0;                   ///< linked classes whose ring the wider displacement search shortened
  int low_margin = 0;                 ///< separating rings dropped: escape margin below the minimum
  int alternates = 0;                 ///< rings kept as alternates of a shorter ring of the same cage
  int unconverged = 0;                ///< kept, but hit the round cap
  int threads = 1;                    ///< threads used
  /// Faces of the simplification the rings were stretched on first (0: none,
  /// the mesh was small enough). The counts above then refer to it.
  int coarse_faces = 0;
  /// field, flooding, [simplify], isocurves, homology, stretching, [refine,
  /// homology of the full mesh], stability, merging, caging (ms). With more
  /// than one thread the homology basis and the flood run beside the field
  /// (`flooding` is then the flood's time after the field's), the isocurves
  /// and stretching beside the homology loops and early stability tests
  /// (`stability` counts only the tests left after the stretching): the
  /// steps can add up to more than wall_ms.
  core::Timings timings;
  double wall_ms = 0;  ///< planRings' wall-clock time (ms)
};

PlanResult planRings(const core::SurfaceMesh& mesh, const Vec3& up, const PlannerOptions& options = {});

/// Starts the planner's worker threads for `threads` (0 = all hardware
/// threads; PlannerOptions::threads) now, if they are not running yet; they
/// sleep until a plan uses them, and are kept for the process. planRings
/// starts them itself, but a thread started or first woken while a plan runs
/// can share the planner's core until the scheduler moves it: call this
/// before the work that precedes the first plan (loading the mesh). The
/// femur's plan in a fresh rc-plan process: median 38 → 32 ms (BENCHMARKS.md).
void startPlannerThreads(int threads = 0);

}  // namespace ropecage::rings
