// ropecage/pipeline/stages.hpp — the logic of the LCM stage processes, free of
// sockets: each stage subscribes on a Transport, and for every input seq
// publishes exactly one result or one error status (ropecage::stage_status_t)
// and goes on. Unit-tested with transport::InMemoryTransport.
#pragma once

#include <string>

#include "ropecage/pipeline/plan_io.hpp"
#include "ropecage/cloud/view.hpp"
#include "ropecage/depth_frame_t.hpp"
#include "ropecage/grasp/gripper.hpp"
#include "ropecage/point_cloud_t.hpp"
#include "ropecage/reconstruct/reconstruct.hpp"
#include "ropecage/grasp/planner.hpp"
#include "ropecage/mesh_t.hpp"
#include "ropecage/ring_set_t.hpp"
#include "ropecage/transport/transport.hpp"

namespace ropecage::pipeline {

/// Channel names (configurable in configs/pipeline.yaml).
struct Channels {
  std::string cloud = "ROPECAGE_CLOUD";
  std::string depth = "ROPECAGE_DEPTH";
  std::string mesh = "ROPECAGE_MESH";
  std::string rings = "ROPECAGE_RINGS";
  std::string grasps = "ROPECAGE_GRASPS";
  std::string status = "ROPECAGE_STATUS";
};

/// The pipeline file: LCM URL, channels, and per-stage settings.
struct PipelineConfig {
  std::string lcm_url;            ///< "" = LCM_DEFAULT_URL (or LCM's default)
  Channels channels;
  std::string rings_config;       ///< rc-rings: planner YAML (configs/rings.yaml); "" = defaults
  std::string gripper;            ///< rc-grasp: gripper YAML (configs/gripper/*.yaml); "" = built-in soft gripper
  std::string reconstruct_config; ///< rc-reconstruct: reconstruction YAML (configs/reconstruct.yaml); "" = defaults
  int views_per_mesh = 1;         ///< rc-reconstruct: views fused into one mesh (1 = every view on its own)
  core::Vec3 up = core::Vec3::UnitZ();  ///< rc-reconstruct: up when no support plane is found
  std::string base_dir;           ///< directory the file was read from (relative paths resolve here)
};

/// Reads configs/pipeline.yaml-style files; throws InputError naming the key.
PipelineConfig loadPipelineConfig(const std::string& path);

/// What every stage shares: its transport, channels and name, and the rule
/// that each input ends in exactly one stage_status_t (handled() counts them).
class StageBase {
 public:
  int handled() const { return handled_; }

 protected:
  StageBase(transport::Transport& t, Channels channels, std::string name)
      : t_(t), ch_(std::move(channels)), name_(std::move(name)) {}
  /// The one status of one input.
  void status(const ropecage::header_t& input, bool ok, const std::string& reason, double latency_ms);
  /// An undecodable message: an error status with input_seq −1.
  void undecodable(const std::string& reason);
  transport::Transport& t_;
  Channels ch_;
  std::string name_;

 private:
  int handled_ = 0;
};

/// rc-rings: mesh_t in → ring_set_t out (one per mesh; the largest component
/// when a mesh has several), status for every input.
class RingsStage : public StageBase {
 public:
  RingsStage(transport::Transport& t, Channels channels, PlanConfig config);

 private:
  void onMesh(const ropecage::mesh_t& msg);
  PlanConfig config_;
};

/// rc-reconstruct: point_cloud_t (cloud channel) or depth_frame_t (depth
/// channel) views in → mesh_t out: a closed, oriented 2-manifold on its
/// support plane (with up and ground height), or an error status naming what
/// failed. With views_per_mesh = N > 1, views are fused N at a time: the
/// first N − 1 get an ok status "view k of N buffered", the N-th the mesh.
class ReconstructStage : public StageBase {
 public:
  ReconstructStage(transport::Transport& t, Channels channels, reconstruct::ReconstructOptions options,
                   int views_per_mesh = 1);

 private:
  template <class Message>
  void onMessage(const Message& m);
  void onView(const ropecage::header_t& header, cloud::View view);
  reconstruct::ReconstructOptions options_;
  int views_per_mesh_;
  std::vector<cloud::View> buffer_;
};

/// Views from messages; throw InputError on bad sizes, intrinsics or poses.
cloud::View viewFromMessage(const ropecage::point_cloud_t& msg);
cloud::View viewFromMessage(const ropecage::depth_frame_t& msg);

/// Every view (depth_frame_t or point_cloud_t event) of an LCM log, in log
/// order, converted exactly as rc-reconstruct converts the messages; `names`
/// gets "log#event" labels. Throws InputError naming the file or event.
std::vector<cloud::View> viewsFromLog(const std::string& path, std::vector<std::string>* names = nullptr);

/// rc-grasp: ring_set_t in (rings + the mesh they lie on) → grasp_set_t out
/// (every candidate, best first), status for every input.
class GraspStage : public StageBase {
 public:
  GraspStage(transport::Transport& t, Channels channels, grasp::GripperModel gripper, grasp::GraspOptions options = {});

 private:
  void onRings(const ropecage::ring_set_t& msg);
  grasp::GripperModel gripper_;
  grasp::GraspOptions options_;
};

}  // namespace ropecage::pipeline
