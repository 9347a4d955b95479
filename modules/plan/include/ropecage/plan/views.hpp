// ropecage/plan/views.hpp — what rc-plan does with depth-camera views instead
// of a mesh: load them (files with a views file, or every view of a recorded
// LCM log, converted exactly as rc-reconstruct converts the messages),
// reconstruct the object on its support plane (reconstruct::
// reconstructFromViews), and hand the closed mesh to the same planning as a
// mesh file (plan.hpp). The implementation links the heavy libraries (PCL,
// Open3D, OpenCV, LCM); this header does not, so rc-plan on a mesh never
// loads them.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ropecage/core/log.hpp"
#include "ropecage/core/mesh.hpp"
#include "ropecage/core/registry.hpp"

namespace ropecage::plan {

struct ViewsInput {
  std::vector<std::string> files;   ///< .pcd / .ply / .png views
  std::string views_yaml;           ///< their poses etc. (sensing/frame_yaml.hpp); "" = none
  std::string lcm_log;              ///< or every view of this LCM log
  std::string reconstruct_config;   ///< configs/reconstruct.yaml; "" = defaults
  core::Vec3 up = core::Vec3::UnitZ();  ///< the up override (used only when up_given)
  /// --up was given: it constrains the support-plane search and allows a
  /// frame without a plane (an object-only crop: up from it, ground at the
  /// object's lowest point). Otherwise up is the support plane's normal.
  bool up_given = false;
  /// Which objects are planned: "all", "nearest" (centroid nearest to a
  /// sensor) or an object id (clusters sorted by size, largest first).
  std::string object = "all";
};

/// One object of the scene (result.json's `objects` entry, before planning).
struct ReconstructedObject {
  int id = 0;
  bool ok = false;
  bool selected = false;        ///< chosen by ViewsInput::object
  core::TriangleSoup mesh;      ///< when ok
  nlohmann::json entry;         ///< id, cluster_points, centroid, bbox, status / error, reconstruction
  std::vector<core::Vec3> points;  ///< its points (world frame)
  int vertex_begin = -1, vertex_end = -1;  ///< its vertices in ReconstructedViews::mesh (planned objects only)
};

/// The views reconstructed into a closed mesh, ready for planReport().
struct ReconstructedViews {
  /// Closed, outward-oriented 2-manifold: the meshes of the selected objects
  /// that were reconstructed, one after the other (one component each).
  core::TriangleSoup mesh;
  std::vector<ReconstructedObject> objects;  ///< every object of the scene
  core::Vec3 up = core::Vec3::UnitZ();
  double ground_height = 0;     ///< the support plane's height along up
  nlohmann::json input;         ///< result.json's "input" block
  nlohmann::json reconstruction;  ///< result.json's "reconstruction" block
  std::vector<core::Vec3> input_points;  ///< the object's points (world frame) the mesh was made from
  core::Timings timings;        ///< load, reconstruct (ms)
};

/// The views front end: a plugin family ("views_front_end"), so that the
/// heavy implementation is loaded only when views are given. The in-tree one,
/// "reconstruct" (ropecage_views_frontend.so), loads the views with
/// sensing, fuses them with reconstruct::reconstructFromViews and reads LCM
/// logs with transport.
class ViewsFrontEnd {
 public:
  virtual ~ViewsFrontEnd() = default;
  /// Throws core::InputError naming what failed (a file, an event, the
  /// scene's reason — no plane, empty workspace, no object —, a selection
  /// that names no object, or every selected object's failure).
  virtual ReconstructedViews reconstruct(const ViewsInput& input) const = 0;
};
core::Registry<ViewsFrontEnd>& viewsFrontEnds();

/// viewsFrontEnds().create("reconstruct")->reconstruct(input).
ReconstructedViews reconstructViews(const ViewsInput& input);

}  // namespace ropecage::plan
