#include "ropecage/pipeline/reconstruct_stage.hpp"

#include <spdlog/spdlog.h>

#include "ropecage/depth_frame_t.hpp"
#include "ropecage/point_cloud_t.hpp"
#include "ropecage/sensing/backproject.hpp"
#include "ropecage/transport/convert.hpp"
#include "ropecage/transport/views.hpp"

namespace ropecage::pipeline {

ReconstructStage::ReconstructStage(transport::Transport& t, Channels channels, reconstruct::ReconstructOptions options,
                                   int views_per_mesh)
    : StageBase(t, std::move(channels), "rc-reconstruct"), options_(std::move(options)), views_per_mesh_(views_per_mesh) {
  reconstruct::validateOptions(options_);
  if (views_per_mesh_ < 1) throw core::InputError("rc-reconstruct: views_per_mesh must be >= 1");
  auto err = [this](const std::string& e, const transport::RawMessage&) { undecodable(e); };
  transport::subscribe<ropecage::point_cloud_t>(
      t_, ch_.cloud,
      [this](const ropecage::point_cloud_t& m, const transport::RawMessage&) {
        guarded(m.header, [&] {
          sensing::View v = transport::viewFromLcm(m);
          transport::requireValid(m);  // what the conversion does not look at (wire.hpp)
          onView(m.header, std::move(v));
          return status_note_;
        });
      },
      err, /*check_values=*/false);
  transport::subscribe<ropecage::depth_frame_t>(
      t_, ch_.depth,
      [this](const ropecage::depth_frame_t& m, const transport::RawMessage&) {
        guarded(m.header, [&] {
          const sensing::DepthFrame f = transport::depthFrameFromLcm(m);
          transport::requireValid(m);  // what the conversion does not look at (wire.hpp)
          onView(m.header, sensing::backProject(f, "seq " + std::to_string(m.header.seq)));
          return status_note_;
        });
      },
      err, /*check_values=*/false);
}

void ReconstructStage::onView(const ropecage::header_t& header, sensing::View view) {
  core::Stopwatch sw;
  buffer_.push_back(std::move(view));
  if (static_cast<int>(buffer_.size()) < views_per_mesh_) {
    status_note_ = "view " + std::to_string(buffer_.size()) + " of " + std::to_string(views_per_mesh_) + " buffered";
    return;
  }
  std::vector<sensing::View> views;
  views.swap(buffer_);
  // Every object of the frame: one mesh_t and one status each (object_id, num_objects); a frame that gives
  // no object (no plane, empty workspace, ...) gets one error status for the whole input.
  const reconstruct::SceneReconstruction scene = reconstruct::reconstructScene(views, options_);
  if (!scene.cloud.ok) throw core::InputError(scene.cloud.status);
  const int n = static_cast<int>(scene.objects.size());
  for (int k = 0; k < n; ++k) {
    const reconstruct::ReconstructionResult& r = scene.objects[k];
    if (!r.ok) {
      status(header, false, "object " + std::to_string(k) + ": " + r.error, sw.elapsedMs(), k, n);
      spdlog::warn("seq {} object {}/{}: {}", header.seq, k, n, r.error);
      continue;
    }
    const core::SurfaceMesh mesh(r.mesh.points, r.mesh.triangles);
    transport::publish(t_, ch_.mesh, transport::toMeshMessage(header, r.mesh, r.up, r.ground_height, true, r.status,
                                                              mesh.genus(), k, n));
    status(header, true, "object " + std::to_string(k) + " of " + std::to_string(n) + ": backend " + r.backend + ": " + r.status,
           sw.elapsedMs(), k, n);
    spdlog::info("seq {} object {}/{}: {} views -> {} faces, genus {}, backend {}: {} in {:.0f} ms", header.seq, k, n,
                 views.size(), mesh.numFaces(), mesh.genus(), r.backend, r.status, sw.elapsedMs());
  }
  objects_reported_ = true;
}

}  // namespace ropecage::pipeline
