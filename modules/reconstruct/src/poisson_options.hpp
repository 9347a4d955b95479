// Internal to the Poisson plugins: their options, read from the back-end's
// own YAML node (configs/reconstruct.yaml `poisson:` without `backend`).
#pragma once

#include "ropecage/core/registry.hpp"

namespace ropecage::reconstruct::detail {

struct PoissonOptions {
  /// Octree depth: the reconstruction cube (bounding cube · scale) is split
  /// into 2^depth cells per axis. 7 on a 15 cm object gives ~1.3 mm cells.
  int depth = 7;
  /// Ratio of the reconstruction cube to the points' bounding cube.
  double scale = 1.1;
  /// Minimum number of points per octree node (PCL; noisy data wants 1.5–5).
  /// 5: at 1.5 the fused 16-view simulated logs grew spurious handles
  /// (spool genus 5, mug genus 3); at 5 they keep genus 0 and 1.
  double samples_per_node = 5.0;
  /// Screening weight of the point interpolation (PCL; Open3D does not
  /// expose it and uses its own fixed default).
  double point_weight = 4.0;
  /// Threads (PCL's OpenMP loops; Open3D's solver). 1 is deterministic and
  /// avoids the crashes reported for multithreaded Open3D Poisson.
  int threads = 1;
};

/// Reads and checks the options; `pcl` adds samples_per_node and point_weight
/// (Open3D has neither, so open3d_poisson rejects them as unknown keys).
inline PoissonOptions readPoissonOptions(const YAML::Node& options, bool pcl) {
  PoissonOptions o;
  core::OptionReader r(options);
  r.get("depth", o.depth).get("scale", o.scale).get("threads", o.threads);
  if (pcl) r.get("samples_per_node", o.samples_per_node).get("point_weight", o.point_weight);
  r.finish();
  r.check("depth", o.depth >= 1 && o.depth <= 12, "in [1, 12]", o.depth);
  r.check("scale", o.scale >= 1.0 && o.scale <= 100.0, "in [1, 100]", o.scale);
  r.check("threads", o.threads >= 1 && o.threads <= 64, "in [1, 64]", o.threads);
  if (pcl) {
    r.check("samples_per_node", o.samples_per_node > 0 && o.samples_per_node < 1e9, "> 0", o.samples_per_node);
    r.check("point_weight", o.point_weight >= 0 && o.point_weight < 1e9, ">= 0", o.point_weight);
  }
  return o;
}

}  // namespace ropecage::reconstruct::detail
