// Step 5 of planRings: stretching every initial ring, with early stops.
#include <algorithm>
#include <array>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>

#include <spdlog/spdlog.h>
#include <limits>
#include <numeric>
#include <unordered_map>

#include "parallel.hpp"
#include "planner_steps.hpp"
#include "ropecage/rings/linking.hpp"

namespace ropecage::rings::detail {

using core::SurfaceMesh;

namespace {

double pointSegment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double l2 = d.squaredNorm();
  const double t = l2 > 0 ? std::clamp((p - a).dot(d) / l2, 0.0, 1.0) : 0.0;
  return (a + t * d - p).norm();
}

/// One-sided Hausdorff distance from A's points to B's closed polyline,
/// stopping early once it exceeds `limit`.
double directedHausdorff(const std::vector<SurfacePoint>& A, const std::vector<SurfacePoint>& B, double limit,
                         size_t stride = 1) {
  double worst = 0;
  const size_t nb = B.size();
  size_t near = 0;  // B's segment nearest the last point: where the next point's search starts
  for (size_t i = 0; i < A.size(); i += stride) {
    const SurfacePoint& p = A[i];
    double best = std::numeric_limits<double>::infinity();
    // Every segment until one is within `worst` (then p cannot raise it), so
    // the order only changes how soon that happens, not the result.
    for (size_t k = 0, j = near; k < nb && best > worst; ++k, j = j + 1 < nb ? j + 1 : 0) {
      const double d = pointSegment(p.position, B[j].position, B[j + 1 < nb ? j + 1 : 0].position);
      if (d < best) {
        best = d;
        near = j;
      }
    }
    worst = std::max(worst, best);
    if (worst > limit) return worst;
  }
  return worst;
}

/// Wave size: rings of one wave are stretched in parallel and see only the
/// rings of earlier waves (fixed, so the result does not depend on threads);
/// a wave holds at most one ring per branch.
constexpr int kWave = 2;

/// Per face, the branches (arcs) whose rings swept it and how they ended.
struct Mark {
  int arc = -1;
  int result = -1;
};

enum class Stop { None, Sweep, Near };

struct WaveResult {
  StretchResult s;
  Stop stop = Stop::None;
  int hit = -1;  ///< result id (Sweep) or kept index (Near)
  std::vector<int> swept;
};

}  // namespace

core::BoundingBox RingMatcher::boxOf(const std::vector<SurfacePoint>& pts) {
  core::BoundingBox b{pts.front().position, pts.front().position};
  for (const SurfacePoint& q : pts) {
    b.min = b.min.cwiseMin(q.position);
    b.max = b.max.cwiseMax(q.position);
  }
  return b;
}

int RingMatcher::find(const std::vector<SurfacePoint>& pts, double len, const std::vector<Candidate>& rings,
                      size_t count) const {
  if (pts.empty()) return -1;
  const core::BoundingBox box = boxOf(pts);
  for (size_t k = 0; k < count; ++k) {
    const Candidate& c = rings[k];
    if (std::abs(c.ring.length - len) > tol_) continue;
    // Hausdorff distance ≤ tol needs each box inside the other grown by tol.
    if ((box.min - c.box.min).cwiseAbs().maxCoeff() > tol_ || (box.max - c.box.max).cwiseAbs().maxCoeff() > tol_)
      continue;
    // A few points first: most candidates are rejected there.
    if (directedHausdorff(pts, c.ring.points, tol_, std::max<size_t>(1, pts.size() / 8)) > tol_) continue;
    if (directedHausdorff(pts, c.ring.points, tol_) > tol_) continue;
    if (directedHausdorff(c.ring.points, pts, tol_) > tol_) continue;
    return static_cast<int>(k);
  }
  return -1;
}

struct Stretcher::State {
  State(const SurfaceMesh& m, const PlannerOptions& opts, double d, int threads, StepStats& stats,
        const topology::HomologyBasis* b)
      : mesh(m), o(opts), diag(d), st(stats), basis(b), matcher(opts.merge_tolerance * d), marks(m.numFaces()),
        stamps(std::max(1, threads)) {
    for (auto& s : stamps) s.assign(m.numFaces(), -1);
  }
  const SurfaceMesh& mesh;
  const PlannerOptions& o;
  double diag;
  StepStats& st;
  const topology::HomologyBasis* basis;
  RingMatcher matcher;
  std::vector<Candidate> kept;
  std::vector<int> kept_result;  // kept index -> its result id
  std::vector<int> result_kept;  // result id -> kept index, −1 = collapsed
  // result id -> homology class of its ring (canonical sign); empty when it
  // collapsed or is separating (then only its own branch may stop on its sweep).
  std::vector<std::vector<int>> result_class;
  // Sweep marks: two inline per face, more in an overflow map.
  std::vector<std::array<Mark, 2>> marks;
  std::unordered_map<int, std::vector<Mark>> overflow;
  std::vector<std::vector<int>> stamps;  // per worker: face -> last ring that swept it
  int rings_seen = 0;                    // over every batch: the rings' ids, for the stamps
  std::function<void(int, const Candidate&)> on_kept;
};

Stretcher::Stretcher(const SurfaceMesh& mesh, const PlannerOptions& o, double diag, int max_threads, StepStats& st,
                     const topology::HomologyBasis* basis)
    : s_(std::make_unique<State>(mesh, o, diag, max_threads, st, basis)) {}

Stretcher::~Stretcher() = default;

std::vector<Candidate> Stretcher::take() { return std::move(s_->kept); }

void Stretcher::onKept(std::function<void(int index, const Candidate&)> observer) {
  s_->on_kept = std::move(observer);
}

void Stretcher::run(const std::vector<InitialRing>& initial, int threads, core::Progress* progress,
                    const std::function<bool()>& go_parallel) {
  State& S = *s_;
  const SurfaceMesh& mesh = S.mesh;
  const PlannerOptions& o = S.o;
  const double diag = S.diag;
  StepStats& st = S.st;
  const topology::HomologyBasis* basis = S.basis;
  const RingMatcher& matcher = S.matcher;
  std::vector<Candidate>& kept = S.kept;
  std::vector<int>& kept_result = S.kept_result;
  std::vector<int>& result_kept = S.result_kept;
  std::vector<std::vector<int>>& result_class = S.result_class;
  auto& marks = S.marks;
  auto& overflow = S.overflow;
  const int n = static_cast<int>(initial.size());
  const int first_id = S.rings_seen;
  S.rings_seen += n;
  threads = std::min(threads, static_cast<int>(S.stamps.size()));
  auto classOf = [&](const Sleeve& sl) {
    std::vector<int> c;
    if (!basis || basis->genus == 0) return c;
    c = canonicalSign(basis->classOfWalk(mesh, leftChain(mesh, sl)));
    if (std::all_of(c.begin(), c.end(), [](int x) { return x == 0; })) c.clear();
    return c;
  };
  auto markFaces = [&](const std::vector<int>& faces, int arc, int result) {
    if (arc < 0) return;
    for (int f : faces) {
      auto& m = marks[f];
      if (m[0].arc == arc || m[1].arc == arc) continue;
      if (m[0].arc < 0) {
        m[0] = {arc, result};
      } else if (m[1].arc < 0) {
        m[1] = {arc, result};
      } else {
        auto& more = overflow[f];
        if (std::none_of(more.begin(), more.end(), [arc](const Mark& x) { return x.arc == arc; }))
          more.push_back({arc, result});
      }
    }
  };

  for (int w0 = 0, w1 = 0; w0 < n; w0 = w1) {
    // A wave ends after kWave rings, or before a second ring of a branch
    // already in it: rings of one branch then see each other's sweeps.
    w1 = w0 + 1;
    while (w1 < n && w1 - w0 < kWave) {
      const int arc = initial[w1].arc;
      bool repeated = false;
      for (int k = w0; k < w1 && !repeated; ++k) repeated = arc >= 0 && initial[k].arc == arc;
      if (repeated) break;
      ++w1;
    }
    const size_t committed = kept.size();
    std::vector<WaveResult> res(w1 - w0);
    const int wave_threads = go_parallel && !go_parallel() ? 1 : threads;
    parallelFor(w1 - w0, wave_threads, [&](int i, int worker) {
      const InitialRing& ir = initial[w0 + i];
      WaveResult& out = res[i];
      std::vector<int>& stamp = S.stamps[worker];
      const int token = first_id + w0 + i;
      // Records the strip's faces as swept; returns the result of an earlier
      // ring whose sweep holds at least half of the strip: of this branch,
      // or of another one when its ring has this strip's homology class
      // (non-zero: a non-separating class; then they end the same way too).
      std::vector<std::pair<int, int>> same, cross;  // (result, faces)
      auto bump = [](std::vector<std::pair<int, int>>& v, int r) {
        auto it = std::find_if(v.begin(), v.end(), [r](const auto& x) { return x.first == r; });
        if (it == v.end())
          v.emplace_back(r, 1);
        else
          ++it->second;
      };
      auto best = [](const std::vector<std::pair<int, int>>& v, int& count) {
        int b = -1;
        count = 0;
        for (const auto& [r, c] : v)
          if (c > count || (c == count && r < b)) {
            b = r;
            count = c;
          }
        return b;
      };
      int checks = 0;
      auto record = [&](const Sleeve& s) {
        same.clear();
        cross.clear();
        for (int h : s.portals) {
          const int f = SurfaceMesh::faceOf(h);
          if (stamp[f] != token) {
            stamp[f] = token;
            out.swept.push_back(f);
          }
          if (!o.early_sweep) continue;
          const auto& m = marks[f];
          for (int k = 0; k < 2 && m[k].arc >= 0; ++k) {
            if (m[k].arc == ir.arc) bump(same, m[k].result);
            else if (!result_class[m[k].result].empty()) bump(cross, m[k].result);
          }
          if (m[1].arc < 0) continue;
          const auto it = overflow.find(f);
          if (it == overflow.end()) continue;
          for (const Mark& x : it->second) {
            if (x.arc == ir.arc) bump(same, x.result);
            else if (!result_class[x.result].empty()) bump(cross, x.result);
          }
        }
        const int half = (static_cast<int>(s.portals.size()) + 1) / 2;
        int count = 0;
        const int r_same = best(same, count);
        if (r_same >= 0 && count >= half) return r_same;
        const int r_cross = best(cross, count);
        if (r_cross >= 0 && count >= half && (checks++ % 4) == 0 && classOf(s) == result_class[r_cross])
          return r_cross;
        return -1;
      };
      auto stop = [&](const StretchResult& s) {
        const int hit = record(s.sleeve);
        if (hit >= 0) {
          out.stop = Stop::Sweep;
          out.hit = hit;
          return true;
        }
        if (o.early_merge && s.rounds % 4 == 0) {
          const int k = matcher.find(s.points, s.length, kept, committed);
          if (k >= 0) {
            out.stop = Stop::Near;
            out.hit = k;
            return true;
          }
        }
        return false;
      };
      core::Stopwatch ring_clock;
      out.s = stretchRing(mesh, ir.sleeve, diag, o.stretch, stop);
      SPDLOG_TRACE("ring {} (branch {}): {:.4f} -> {:.4f} m in {} rounds, {} portals, stop {}, collapsed {}, {:.2f} ms",
                   w0 + i, ir.arc, ir.length, out.s.length, out.s.rounds, out.s.sleeve.portals.size(),
                   static_cast<int>(out.stop), out.s.collapsed, ring_clock.elapsedMs());
      (void)ring_clock;
      if (out.stop == Stop::None) record(out.s.sleeve);  // the last strip is swept too
    });
    // Commit in order.
    core::Stopwatch msw;
    for (int i = 0; i < w1 - w0; ++i) {
      const InitialRing& ir = initial[w0 + i];
      WaveResult& wr = res[i];
      int result = -1;
      if (wr.stop == Stop::Sweep) {
        result = wr.hit;
        ++st.stopped_early;
        const int k = result_kept[result];
        if (k < 0) {
          ++st.collapsed;
        } else {
          ++st.merged;
          if (!ir.homology) kept[k].merged_isovalues.push_back(ir.isovalue);
        }
      } else if (wr.s.collapsed) {
        ++st.collapsed;
        result = static_cast<int>(result_kept.size());
        result_kept.push_back(-1);
        result_class.emplace_back();
      } else {
        int k = wr.stop == Stop::Near ? wr.hit : matcher.find(wr.s.points, wr.s.length, kept, kept.size());
        if (k >= 0) {
          ++st.merged;
          if (wr.stop == Stop::Near) ++st.stopped_early;
          Candidate& c = kept[k];
          if (!ir.homology) c.merged_isovalues.push_back(ir.isovalue);
          if (wr.stop == Stop::None && wr.s.length < c.ring.length) {  // keep the shortest of the pair
            c.ring = std::move(wr.s);
            c.initial_length = ir.length;
            c.isovalue = ir.isovalue;
            c.homology = ir.homology;
            c.box = RingMatcher::boxOf(c.ring.points);
            if (S.on_kept) S.on_kept(k, c);
          }
          result = kept_result[k];
        } else {
          Candidate c;
          c.initial_length = ir.length;
          c.isovalue = ir.isovalue;
          c.homology = ir.homology;
          if (!ir.homology) c.merged_isovalues.push_back(ir.isovalue);
          c.box = RingMatcher::boxOf(wr.s.points);
          c.ring = std::move(wr.s);
          result = static_cast<int>(result_kept.size());
          result_kept.push_back(static_cast<int>(kept.size()));
          result_class.push_back(classOf(c.ring.sleeve));
          kept_result.push_back(result);
          kept.push_back(std::move(c));
          if (S.on_kept) S.on_kept(static_cast<int>(kept.size()) - 1, kept.back());
        }
      }
      markFaces(wr.swept, ir.arc, result);
    }
    st.merge_ms += msw.elapsedMs();
    if (progress) progress->update(first_id + w1, "stretching rings");
  }
}

struct EarlySettler::State {
  State(const SurfaceMesh& m, const PlannerOptions& opts, double d) : mesh(m), o(opts), diag(d) {}
  struct Job {
    int index, version;
    StretchResult ring;
  };
  const SurfaceMesh& mesh;
  const PlannerOptions& o;
  double diag;
  mutable std::mutex mutex;
  std::condition_variable wake;
  std::deque<Job> jobs;
  std::vector<int> version;  // per ring: its latest offer
  std::vector<std::pair<int, StabilityResult>> done;  // per ring: (version tested, test); version −1 none
  std::atomic<bool> cancel{false};
  std::atomic<bool> busy{true};  // a test is queued or running, or work() has not started
  bool stopped = false;
};

EarlySettler::EarlySettler(const SurfaceMesh& mesh, const PlannerOptions& o, double diagonal)
    : s_(std::make_unique<State>(mesh, o, diagonal)) {}
EarlySettler::~EarlySettler() = default;

void EarlySettler::offer(int index, const StretchResult& ring) {
  State& S = *s_;
  std::lock_guard<std::mutex> lock(S.mutex);
  if (static_cast<int>(S.version.size()) <= index) {
    S.version.resize(index + 1, 0);
    S.done.resize(index + 1, {-1, StabilityResult{}});
  }
  const int v = ++S.version[index];
  if (!ring.converged || S.stopped) return;  // an unconverged ring is not tested (settleAll)
  S.jobs.push_back({index, v, ring});
  S.busy.store(true);
  S.wake.notify_one();
}

bool EarlySettler::idle() const { return !s_->busy.load(); }

void EarlySettler::work() {
  State& S = *s_;
  for (;;) {
    State::Job job;
    {
      std::unique_lock<std::mutex> lock(S.mutex);
      if (S.jobs.empty()) S.busy.store(false);
      S.wake.wait(lock, [&] { return S.stopped || !S.jobs.empty(); });
      if (S.stopped) return;
      job = std::move(S.jobs.front());
      S.jobs.pop_front();
      if (job.version != S.version[job.index]) continue;  // replaced since
    }
    StabilityResult r;
    try {
      r = settleRing(S.mesh, job.ring, S.diag, S.o.stretch, S.o.stability, &S.cancel);
    } catch (...) {
      continue;  // settleAll tests it again and reports what it throws
    }
    if (r.cancelled) return;
    std::lock_guard<std::mutex> lock(S.mutex);
    S.done[job.index] = {job.version, std::move(r)};
  }
}

void EarlySettler::stop() {
  State& S = *s_;
  S.cancel.store(true);
  std::lock_guard<std::mutex> lock(S.mutex);
  S.stopped = true;
  S.wake.notify_all();
}

std::vector<std::optional<StabilityResult>> EarlySettler::results(size_t n) const {
  const State& S = *s_;
  std::lock_guard<std::mutex> lock(S.mutex);
  std::vector<std::optional<StabilityResult>> out(n);
  for (size_t i = 0; i < n && i < S.version.size(); ++i)
    if (S.done[i].first == S.version[i]) out[i] = S.done[i].second;
  return out;
}

std::vector<Candidate> settleAll(const SurfaceMesh& mesh, std::vector<Candidate> rings, const PlannerOptions& o,
                                 double diag, int threads, StepStats& st, std::vector<int>* descents,
                                 std::vector<char>* stable, std::vector<std::optional<StabilityResult>>* early) {
  const int n = static_cast<int>(rings.size());
  std::vector<StabilityResult> res(n);
  // Longest rings first (their tests cost the most: the longest-processing-
  // time rule), so that no thread is left with one long test at the end.
  std::vector<int> order;
  for (int i = 0; i < n; ++i) {
    if (early && i < static_cast<int>(early->size()) && (*early)[i] && rings[i].ring.converged)
      res[i] = std::move(*(*early)[i]);  // tested while the stretching ran (the same ring)
    else
      order.push_back(i);
  }
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return rings[a].ring.sleeve.portals.size() > rings[b].ring.sleeve.portals.size();
  });
  parallelFor(static_cast<int>(order.size()), threads, [&](int k, int) {
    const int i = order[k];
    if (rings[i].ring.converged)
      res[i] = settleRing(mesh, rings[i].ring, diag, o.stretch, o.stability);
    else
      res[i].stable = false;  // unconverged: not tested, kept as it is
  });
  const RingMatcher matcher(o.merge_tolerance * diag);
  std::vector<Candidate> out;
  descents->clear();
  stable->clear();
  core::Stopwatch msw;
  for (int i = 0; i < n; ++i) {
    if (res[i].collapsed) {
      ++st.unstable;
      continue;
    }
    Candidate c = std::move(rings[i]);
    if (res[i].descents > 0) {
      ++st.descended;
      c.ring = std::move(res[i].ring);
      c.box = RingMatcher::boxOf(c.ring.points);
    }
    const int k = matcher.find(c.ring.points, c.ring.length, out, out.size());
    if (k >= 0) {
      ++st.merged;
      Candidate& t = out[k];
      t.merged_isovalues.insert(t.merged_isovalues.end(), c.merged_isovalues.begin(), c.merged_isovalues.end());
      if (c.ring.length < t.ring.length) {
        std::swap(t.ring, c.ring);
        t.box = c.box;
        t.initial_length = c.initial_length;
        t.isovalue = c.isovalue;
        t.homology = c.homology;
        (*descents)[k] = res[i].descents;
        (*stable)[k] = res[i].stable;
      }
      continue;
    }
    descents->push_back(res[i].descents);
    stable->push_back(res[i].stable);
    out.push_back(std::move(c));
  }
  st.merge_ms += msw.elapsedMs();
  return out;
}

}  // namespace ropecage::rings::detail
