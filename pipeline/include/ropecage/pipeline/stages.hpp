// ropecage/pipeline/stages.hpp — the ring and grasp stages, free of sockets:
// each subscribes on a Transport and, for every input seq, publishes exactly
// one result or one error status (stage.hpp). They plan with the same
// functions as rc-plan (plan/plan.hpp). Unit-tested with
// transport::InMemoryTransport.
#pragma once

#include "ropecage/mesh_t.hpp"
#include "ropecage/pipeline/stage.hpp"
#include "ropecage/plan/config.hpp"
#include "ropecage/ring_set_t.hpp"

namespace ropecage::pipeline {

/// rc-rings: mesh_t in → ring_set_t out: the rings of every connected
/// component (each ring says which), with the mesh they lie on.
class RingsStage : public StageBase {
 public:
  RingsStage(transport::Transport& t, Channels channels, plan::PlanConfig config);

 private:
  void onMesh(const ropecage::mesh_t& msg);
  plan::PlanConfig config_;
};

/// rc-grasp: ring_set_t in (rings + the mesh they lie on) → grasp_set_t out
/// (every candidate, best first).
class GraspStage : public StageBase {
 public:
  GraspStage(transport::Transport& t, Channels channels, plan::PlanConfig config);

 private:
  void onRings(const ropecage::ring_set_t& msg);
  plan::PlanConfig config_;
};

}  // namespace ropecage::pipeline
