// Private: the steps of planRings (planner.hpp), one function each.
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include "ropecage/rings/planner.hpp"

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
  int collapsed = 0, merged = 0, stopped_early = 0, unstable = 0, descended = 0, unconverged = 0;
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

 private:
  struct State;
  std::unique_ptr<State> s_;
};

/// Step 6 and 7: stability test of every ring, then merging of rings that
/// became the same.
std::vector<Candidate> settleAll(const core::SurfaceMesh& mesh, std::vector<Candidate> rings,
                                 const PlannerOptions& options, double diagonal, int threads, StepStats& stats,
                                 std::vector<int>* descents, std::vector<char>* stable);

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
