// ropecage/reconstruct/reconstructor.cpp — the back-end registry.
#include <cmath>

#include "backends.hpp"

namespace ropecage::reconstruct {

core::Registry<Reconstructor>& reconstructors() {
  static core::Registry<Reconstructor>* registry = [] {
    auto* r = new core::Registry<Reconstructor>();
    r->add("pcl_poisson", [] { return detail::makePclPoisson(); });
    r->add("open3d_poisson", [] { return detail::makeOpen3dPoisson(); });
    return r;
  }();
  return *registry;
}

namespace detail {

void checkInput(const OrientedPoints& in, const PoissonOptions& o, const char* backend) {
  const std::string b = backend;
  if (in.points.size() != in.normals.size())
    throw core::InputError(b + ": " + std::to_string(in.points.size()) + " points but " +
                           std::to_string(in.normals.size()) + " normals");
  if (in.points.size() < 10)
    throw core::InputError(b + ": too few points (" + std::to_string(in.points.size()) + ", need at least 10)");
  for (std::size_t i = 0; i < in.points.size(); ++i)
    if (!in.points[i].allFinite() || !in.normals[i].allFinite() || !(in.normals[i].norm() > 0))
      throw core::InputError(b + ": point " + std::to_string(i) + " has a non-finite position or a zero normal");
  if (o.depth < 1 || o.depth > 12) throw core::InputError(b + ": depth must be in [1, 12]");
  if (!(o.scale >= 1.0) || !std::isfinite(o.scale)) throw core::InputError(b + ": scale must be >= 1");
  if (!(o.samples_per_node > 0)) throw core::InputError(b + ": samples_per_node must be > 0");
  if (!(o.point_weight >= 0)) throw core::InputError(b + ": point_weight must be >= 0");
  if (o.threads < 1) throw core::InputError(b + ": threads must be >= 1");
}

}  // namespace detail
}  // namespace ropecage::reconstruct
