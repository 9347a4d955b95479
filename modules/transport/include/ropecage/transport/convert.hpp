// ropecage/transport/convert.hpp — LCM messages ↔ ropecage's C++ types, with
// every value checked on the way in (a bad message is an error status, never
// a crash).
#pragma once

#include <string>

#include "ropecage/core/mesh.hpp"
#include "ropecage/grasp_set_t.hpp"
#include "ropecage/header_t.hpp"
#include "ropecage/mesh_t.hpp"
#include "ropecage/plan/plan.hpp"
#include "ropecage/ring_set_t.hpp"
#include "ropecage/stage_status_t.hpp"

namespace ropecage::transport {

/// A mesh as carried by mesh_t.
struct MeshInput {
  core::TriangleSoup soup;
  core::Vec3 up = core::Vec3::UnitZ();
  double ground_height = 0;
};

ropecage::header_t makeHeader(std::int64_t seq, const std::string& frame_name, std::int64_t utime = 0);

/// `object_id` / `num_objects`: which object of the input frame the mesh is, of how many.
ropecage::mesh_t toMeshMessage(const ropecage::header_t& header, const core::TriangleSoup& soup, const core::Vec3& up,
                               double ground_height, bool valid, const std::string& summary, int genus,
                               int object_id = 0, int num_objects = 1);

/// Checks sizes, finiteness, index ranges and `up`; throws InputError naming
/// the first problem ("mesh_t: vertex 12 has a non-finite coordinate").
MeshInput fromMeshMessage(const ropecage::mesh_t& msg);

/// The rings of every component of `plan`, with the mesh `mesh` they lie
/// on (the whole mesh the components were split from): surface locations in
/// its vertex indices, each ring's component, and its result.json entry.
ropecage::ring_set_t toRingSetMessage(const ropecage::header_t& header, const ropecage::mesh_t& mesh,
                                      const plan::MeshPlan& plan);

/// A ring set back as a plan for grasping: `soup` gets the mesh, the plan
/// one component per component of the mesh (split as rc-rings split it),
/// each with its rings (positions, inward normals, lengths, cage kind,
/// rank, sides; surface locations in the component's own indices). Throws
/// InputError on sizes, NaNs, zero normals, a component or vertex index out
/// of range.
plan::MeshPlan meshPlanFromMessage(const ropecage::ring_set_t& msg, core::TriangleSoup* soup);

/// Every component's grasp candidates (best first within a component), each
/// with its result.json entry; the status sums them up.
ropecage::grasp_set_t toGraspSetMessage(const ropecage::header_t& header, const plan::MeshPlan& plan);

/// `object_id` −1: about the whole input; otherwise about that object of `num_objects`.
ropecage::stage_status_t makeStatus(const std::string& stage, const ropecage::header_t& input, bool ok,
                                    const std::string& reason, double latency_ms, int object_id = -1,
                                    int num_objects = 0);

}  // namespace ropecage::transport
