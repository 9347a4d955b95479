// ropecage/plan/ply.hpp — rings and grasps as PLY line sets (vertices +
// edges with colours) to open in MeshLab next to the planned mesh.
#pragma once

#include <string>

#include "ropecage/plan/plan.hpp"

namespace ropecage::plan {

/// Rings as PLY polylines, coloured by cage kind.
void writeRingsPly(const std::string& path, const MeshPlan& plan);

/// Grasp candidates as PLY line sets: hand position to each fingertip and
/// the ring point, green when accepted, red when rejected (like the paper's Fig. 8).
void writeGraspsPly(const std::string& path, const MeshPlan& plan);

}  // namespace ropecage::plan
