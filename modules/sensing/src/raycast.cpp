// First-hit ray casting with CGAL's AABB tree. The only CGAL translation unit
// of the dataset module (CGAL headers are slow to compile).
#include "ropecage/sensing/raycast.hpp"

#include <cmath>
#include <string>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

namespace ropecage::sensing {

namespace {
using K = CGAL::Simple_cartesian<double>;
using Triangle = K::Triangle_3;
using TriangleIterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<K, TriangleIterator>;
using Traits = CGAL::AABB_traits<K, Primitive>;
using Tree = CGAL::AABB_tree<Traits>;
}  // namespace

struct RayCaster::Impl {
  std::vector<Triangle> triangles;
  std::vector<int> original;      // tree triangle -> constructor index
  std::vector<core::Vec3> normals;
  Tree tree;
};

RayCaster::RayCaster(const std::vector<core::Vec3>& points, const std::vector<core::Tri>& triangles)
    : impl_(std::make_unique<Impl>()) {
  for (size_t i = 0; i < points.size(); ++i)
    if (!points[i].allFinite()) throw core::InputError("ray caster: point " + std::to_string(i) + " is not finite");
  impl_->triangles.reserve(triangles.size());
  for (size_t f = 0; f < triangles.size(); ++f) {
    const auto& t = triangles[f];
    for (int c : t)
      if (c < 0 || static_cast<size_t>(c) >= points.size())
        throw core::InputError("ray caster: triangle " + std::to_string(f) + " has vertex index " + std::to_string(c) +
                               " out of range");
    const core::Vec3 n = (points[t[1]] - points[t[0]]).cross(points[t[2]] - points[t[0]]);
    if (!(n.norm() > 0)) continue;  // degenerate: nothing to hit
    auto p = [&](int i) { return K::Point_3(points[i].x(), points[i].y(), points[i].z()); };
    impl_->triangles.emplace_back(p(t[0]), p(t[1]), p(t[2]));
    impl_->original.push_back(static_cast<int>(f));
    impl_->normals.push_back(n.normalized());
  }
  impl_->tree.insert(impl_->triangles.cbegin(), impl_->triangles.cend());
  impl_->tree.build();
}

RayCaster::~RayCaster() = default;

int RayCaster::numTriangles() const { return static_cast<int>(impl_->triangles.size()); }

std::optional<RayCaster::Hit> RayCaster::cast(const core::Vec3& origin, const core::Vec3& direction) const {
  if (impl_->triangles.empty() || !(direction.norm() > 0)) return std::nullopt;
  const K::Ray_3 ray(K::Point_3(origin.x(), origin.y(), origin.z()),
                     K::Vector_3(direction.x(), direction.y(), direction.z()));
  const auto hit = impl_->tree.first_intersection(ray);
  if (!hit) return std::nullopt;
  const size_t index = static_cast<size_t>(hit->second - impl_->triangles.cbegin());
  core::Vec3 point;
  if (const K::Point_3* p = boost::get<K::Point_3>(&hit->first)) {
    point = core::Vec3(p->x(), p->y(), p->z());
  } else if (const K::Segment_3* s = boost::get<K::Segment_3>(&hit->first)) {
    // Ray in the triangle's plane: the nearer end of the overlap.
    const core::Vec3 a(s->source().x(), s->source().y(), s->source().z());
    const core::Vec3 b(s->target().x(), s->target().y(), s->target().z());
    point = (a - origin).squaredNorm() <= (b - origin).squaredNorm() ? a : b;
  } else {
    return std::nullopt;
  }
  Hit h;
  h.t = (point - origin).dot(direction) / direction.squaredNorm();
  if (!(h.t > 0)) return std::nullopt;
  h.triangle = impl_->original[index];
  h.normal = impl_->normals[index];
  return h;
}

}  // namespace ropecage::sensing
