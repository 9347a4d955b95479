// ropecage/transport/convert.hpp — LCM messages ↔ ropecage's C++ types, with
// every value checked on the way in (a bad message is an error status, never
// a crash).
#pragma once

#include <string>

#include "ropecage/core/mesh.hpp"
#include "ropecage/grasp/planner.hpp"
#include "ropecage/grasp_set_t.hpp"
#include "ropecage/header_t.hpp"
#include "ropecage/mesh_t.hpp"
#include "ropecage/ring_set_t.hpp"
#include "ropecage/rings/planner.hpp"
#include "ropecage/stage_status_t.hpp"

namespace ropecage::transport {

/// A mesh as carried by mesh_t.
struct MeshInput {
  core::TriangleSoup soup;
  core::Vec3 up = core::Vec3::UnitZ();
  double ground_height = 0;
};

ropecage::header_t makeHeader(std::int64_t seq, const std::string& frame_name, std::int64_t utime = 0);

ropecage::mesh_t toMeshMessage(const ropecage::header_t& header, const core::TriangleSoup& soup, const core::Vec3& up,
                               double ground_height, bool valid, const std::string& summary, int genus);

/// Checks sizes, finiteness, index ranges and `up`; throws InputError naming
/// the first problem ("mesh_t: vertex 12 has a non-finite coordinate").
MeshInput fromMeshMessage(const ropecage::mesh_t& msg);

/// Rings of one planned component, with the mesh they lie on.
ropecage::ring_set_t toRingSetMessage(const ropecage::header_t& header, const ropecage::mesh_t& mesh,
                                      const rings::PlanResult& plan);

/// The rings of a ring set as planner rings (positions, inward normals,
/// lengths, caging flags); throws InputError on sizes, NaNs or zero normals.
std::vector<rings::PlannedRing> ringsFromMessage(const ropecage::ring_set_t& msg);

ropecage::grasp_set_t toGraspSetMessage(const ropecage::header_t& header, const grasp::GraspResult& result);

ropecage::stage_status_t makeStatus(const std::string& stage, const ropecage::header_t& input, bool ok,
                                    const std::string& reason, double latency_ms);

}  // namespace ropecage::transport
