// ropecage/pipeline/reconstruct_stage.hpp — rc-reconstruct's logic, free of
// sockets: point_cloud_t (cloud channel) or depth_frame_t (depth channel)
// views in → mesh_t out: a closed, oriented 2-manifold on its support plane
// (with up and ground height), or an error status naming what failed. With
// views_per_mesh = N > 1, views are fused N at a time: the first N − 1 get
// an ok status "view k of N buffered", the N-th the mesh.
#pragma once

#include <vector>

#include "ropecage/pipeline/stage.hpp"
#include "ropecage/reconstruct/reconstruct.hpp"
#include "ropecage/sensing/view.hpp"

namespace ropecage::pipeline {

class ReconstructStage : public StageBase {
 public:
  ReconstructStage(transport::Transport& t, Channels channels, reconstruct::ReconstructOptions options,
                   int views_per_mesh = 1);

 private:
  /// Buffers or reconstructs; sets status_note_ (the ok status' reason) or throws.
  void onView(const ropecage::header_t& header, sensing::View view);
  std::string status_note_;
  reconstruct::ReconstructOptions options_;
  int views_per_mesh_;
  std::vector<sensing::View> buffer_;
};

}  // namespace ropecage::pipeline
