// Private: the steps of planRings (planner.hpp), one function each.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "ropecage/rings/planner.hpp"
#include "ropecage/rings/stability.hpp"

namespace ropecage::rings::detail {

/// An initial ring.
struct InitialRing {
  Sleeve sleeve;
  double length = 0;
  double isovalue = 0;
  int arc = -1;           ///< branch of an isocurve ring; a unique id for a homology ring
  bool homology = false;  ///< from a shortest loop of a linked class
};

/// A ring on its way to the output.
struct Candidate {
  StretchResult ring;
  double initial_length = 0;
  double isovalue = 0;
  bool homology = false;
  std::vector<double> merged_isovalues;
  core::BoundingBox box;
};

/// Counts and timings the steps add to.
struct StepStats {
  int collapsed = 0, merged = 0, stopped_early = 0, unstable = 0, descended = 0, unconverged = 0, explored = 0;
  double merge_ms = 0;
};

/// Rings closer than `tolerance` (Hausdorff distance of the polylines, and
/// difference of length) are the same ring.
class RingMatcher {
 public:
  explicit RingMatcher(double tolerance) : tol_(tolerance) {}
  static core::BoundingBox boxOf(const std::vector<SurfacePoint>& pts);
  /// Index in `rings` of the first ring that is the same as (pts, length), or −1.
  int find(const std::vector<SurfacePoint>& pts, double length, const std::vector<Candidate>& rings, size_t count) const;
  double tolerance() const { return tol_; }

 private:
  double tol_;
};

/// Step 5, in batches: rings of a later batch see every ring of the earlier
/// ones (as a later wave does), so one run over A then one over B gives the
/// same rings as one run over A + B when A ends a wave. The isocurve rings
/// are stretched while the homology loops are still being searched; the
/// homology rings are the second batch. `basis` (may be null) lets rings of
/// different branches stop on each other's sweeps when their classes agree.
class Stretcher {
 public:
  Stretcher(const core::SurfaceMesh& mesh, const PlannerOptions& options, double diagonal, int max_threads,
            StepStats& stats, const topology::HomologyBasis* basis);
  ~Stretcher();
  /// Stretches the rings of one batch in waves on up to `threads` threads;
  /// a wave runs on one thread while go_parallel() says false.
  void run(const std::vector<InitialRing>& initial, int threads, core::Progress* progress,
           const std::function<bool()>& go_parallel = {});
  /// The distinct converged rings, in order of first convergence.
  std::vector<Candidate> take();
  /// Called (on the committing thread) whenever ring `index` of take()'s
  /// list is added or replaced by a shorter one.
  void onKept(std::function<void(int index, const Candidate&)> observer);

 private:
  struct State;
  std::unique_ptr<State> s_;
};

/// Stability tests (settleRing) of the stretching's rings on a thread that
/// would otherwise wait: offer() each ring as the stretching keeps or
/// replaces it (Stretcher::onKept); work() runs the tests in that order
/// until stop(); results() gives per ring the test of its latest offer if
/// one finished. A ring replaced after its test is tested again by
/// settleAll, so what settleAll returns does not depend on how far this got.
class EarlySettler {
 public:
  EarlySettler(const core::SurfaceMesh& mesh, const PlannerOptions& options, double diagonal);
  ~EarlySettler();
  /// Ring `index` is now `ring` (any thread).
  void offer(int index, const StretchResult& ring);
  /// Runs the offered tests until stop() (on the waiting thread).
  void work();
  /// Ends work(): the test under way stops after its current stretch.
  void stop();
  /// Per ring index below n, the finished test of its latest offer (once work() returned).
  std::vector<std::optional<StabilityResult>> results(size_t n) const;
  /// No test queued or under way: the thread running work() is waiting.
  bool idle() const;

 private:
  struct State;
  std::unique_ptr<State> s_;
};

/// Step 6 and 7: stability test of every ring, then merging of rings that
/// became the same. `early` (may be null): tests already done, per ring.
std::vector<Candidate> settleAll(const core::SurfaceMesh& mesh, std::vector<Candidate> rings,
                                 const PlannerOptions& options, double diagonal, int threads, StepStats& stats,
                                 std::vector<int>* descents, std::vector<char>* stable,
                                 std::vector<std::optional<StabilityResult>>* early = nullptr);

/// Step 7b: the shortest stable ring of every linked class displaced by
/// 2, 4, 8, … rows of vertices to each side (homology.explore_rows) and
/// stretched again; the shortest stable ring that comes back shorter is
/// added (and displaced in turn, at most four times), so the class's old
/// ring becomes its alternate. Classes are searched independently (on up
/// to `threads` threads) and added in the order of their rings: the result
/// does not depend on the thread count.
void exploreLinkedClasses(const core::SurfaceMesh& mesh, const topology::HomologyBasis& homology,
                          std::vector<Candidate>& rings, std::vector<int>& descents, std::vector<char>& stable,
                          const PlannerOptions& options, double diagonal, int threads, StepStats& stats);

/// Steps 8 and 9: classification, cages, alternates, ranks.
struct CageInput {
  const core::SurfaceMesh& mesh;
  const topology::HomologyBasis& homology;
  const CagingAnalyzer& analyzer;
  const PlannerOptions& options;
  int threads;
};
std::vector<PlannedRing> buildCages(const CageInput& in, std::vector<Candidate> rings, const std::vector<int>& descents,
                                    const std::vector<char>& stable, PlanResult& result);

}  // namespace ropecage::rings::detail
