// ropecage/reconstruct/reconstruct.hpp — the reconstruction stage: sensor
// views in, a closed, consistently oriented 2-manifold mesh of the object
// standing on its support plane out.
//
//   sensing::processViews (crop, voxel grid, outliers, support plane among the
//   largest RANSAC planes, workspace prism, every object's cluster, normals,
//   missing-depth holes of single views filled); reconstructScene() runs the
//   rest on every object on its own
//   → single views: the unseen back mirrored (CompleteOptions, Bohg et al.
//     2011), octree depth tied to the point spacing, objects of fewer than
//     wrap.below_points points wrapped directly
//   → Poisson back-end by name (reconstructor.hpp)
//   → single views: faces far from every input point removed (no balloon)
//   → density trimming (back-ends that give densities): vertices below the
//     `trim.density_quantile` quantile are removed
//   → vertices closer than 1e-6 of the bounding-box diagonal welded (the
//     slivers marching cubes leaves), then core::repairMesh (CGAL PMP: degenerate/duplicate faces, non-manifold
//     vertices, stitching, hole filling with refinement and fairing,
//     self-intersection check, outward orientation)
//   → the connected component that is the object (most cloud points nearest to it)
//   → the part below the support plane cut away, the cut closed by a flat cap
//     (constrained Delaunay triangulation of the cut loops)
//   → core::repairMesh once more (fixes what the cut broke, checks for
//     self-intersections), the object component again, core::validate()
//   → where that cannot close the surface (or the surface intersects
//     itself, `wrap.on_self_intersection`): CGAL's 3D alpha wrapping
//     (P. Alliez, D. Cohen-Steiner, M. Hemmer, C. Portaneri, M. Rouxel-Labbé,
//     "Alpha Wrapping with an Offset", ACM TOG 41(4), 2022), alpha and offset
//     in multiples of the cloud's point spacing, then the cut again.
//   → single views, topology guard: more handles than holes the sensor saw
//     through → the completed points wrapped with a growing alpha, then
//     coarser octrees (ReconstructOptions::topology_retries).
// The result either passes core::validate() or says what could not be fixed.
#pragma once

#include <string>
#include <vector>

#include "ropecage/sensing/tabletop.hpp"
#include "ropecage/sensing/view.hpp"
#include "ropecage/core/log.hpp"
#include "ropecage/core/repair.hpp"
#include "ropecage/reconstruct/reconstructor.hpp"

namespace ropecage::reconstruct {

struct TrimOptions {
  /// Vertices whose density is below this quantile of all densities are
  /// removed before repair (the holes are filled again); 0 = no trimming.
  /// Only back-ends that provide densities (open3d_poisson) are trimmed.
  double density_quantile = 0.02;
  /// Single views (mirrored): faces with a vertex farther than this × the
  /// point spacing from every input point (seen, filled or mirrored) are removed before repair, which
  /// closes the holes again: the surface Poisson extrapolates where nothing
  /// was sampled does not inflate the object. 0 = off.
  double max_distance_spacing = 3.0;
};

struct CutOptions {
  /// Cut away what lies below the ground (support plane, or the object's
  /// lowest point when none was found) and close the cut with a flat cap.
  bool enabled = true;
  /// The cut plane is this far above the ground (m); may be negative.
  double offset = 0.0;
};

struct WrapOptions {
  /// "fallback": alpha wrap only when repair cannot close the surface;
  /// "always": wrap every time; "never": report the error instead.
  std::string mode = "fallback";
  /// Alpha (the size of the carving ball) in multiples of the object's mean
  /// point spacing (at least 1/1000 of the object's bounding-box diagonal);
  /// openings narrower than about alpha get closed.
  double alpha_spacing = 3.0;
  /// Offset of the wrap from the input in multiples of the spacing.
  double offset_spacing = 0.3;
  /// In "fallback" mode, also wrap when the repaired surface intersects
  /// itself (it would not bound a solid).
  bool on_self_intersection = true;
  /// Objects with fewer points than this are wrapped directly (no surface
  /// back-end: on a few hundred points Poisson is no better and costs more); 0 = never.
  int below_points = 1000;
  /// Wrap the points (seen, filled, mirrored) rather than the repaired
  /// surface (the topology guard does; not in the YAML).
  bool points_only = false;
};

/// Single views see one side of an object: the unseen back is closed from
/// the seen front by symmetry (J. Bohg, M. Johnson-Roberson, B. León, J.
/// Felip, X. Gratal, N. Bergström, D. Kragic, A. Morales, "Mind the gap —
/// robotic grasping under incomplete observation", ICRA 2011): the points
/// are mirrored about the plane that contains `up` and is perpendicular to
/// the horizontal view direction, at the depth of the object's silhouette
/// (the points at its left and right edges: for a round object, its axis). The extent across the
/// view is that of the cloud; the mirrored points only feed the surface
/// back-end (the cloud result and the component vote use the seen points).
struct CompleteOptions {
  /// "auto": mirror when every point of the object comes from one view;
  /// "mirror": always; "none": never.
  std::string mode = "auto";
  /// The silhouette: the points in this outer fraction of the lateral range
  /// on either side; the mirror plane is at their median depth; (0, 0.5].
  double silhouette_fraction = 0.1;
  /// ... but at least this × the lateral half-width behind the nearest point
  /// (an object seen face-on keeps a thickness); >= 0.
  double min_half_depth = 0.5;
};

struct ReconstructOptions {
  sensing::CloudOptions cloud;
  /// Surface back-end by name (reconstructor.hpp): pcl_poisson,
  /// open3d_poisson, or one a plugin registers.
  std::string backend = "pcl_poisson";
  /// The back-end's own options, validated by its factory (configs/
  /// reconstruct.yaml `poisson:` without `backend`); null = its defaults.
  /// (A YAML::Node copy shares the node: YAML::Clone before changing a copy.)
  YAML::Node backend_options;
  CompleteOptions complete;
  TrimOptions trim;
  /// Keep only the connected component of the mesh that holds the object
  /// (most cloud points have their nearest mesh vertex on it).
  bool keep_object_component = true;
  core::RepairOptions repair;
  CutOptions cut;
  WrapOptions wrap;
  /// Single views (CloudResult::see_through_holes known): when the mesh has
  /// more handles than the holes the sensor saw through, Poisson is run
  /// again with a coarser octree (depth − 1, …, at most this many times,
  /// not below 4; pcl_poisson / open3d_poisson) and the lowest genus kept;
  /// the status says so. 0 = off.
  int topology_retries = 3;
  /// Single views, pcl_poisson / open3d_poisson: the octree depth is lowered (not below 5)
  /// so that its cells are no finer than this × the object's point spacing;
  /// 0 = always the configured depth.
  double poisson_cell_spacing = 2.0;
};

/// Throws core::InputError naming the first invalid option (including an
/// unknown back-end, with the known ones).
void validateOptions(const ReconstructOptions& options);

/// Reads configs/reconstruct.yaml (every key optional; unknown sections,
/// unknown keys and wrong types are rejected with the key's name). Its
/// `plugins:` list (files relative to the config) is added to the extra
/// plugins (core::addConfigPlugins) before the back-end is looked up.
ReconstructOptions loadReconstructOptions(const std::string& path);

/// What each step did to the surface.
struct ReconstructionQuality {
  int raw_vertices = 0, raw_faces = 0;   ///< back-end output
  int trimmed_vertices = 0;              ///< removed by density trimming
  int trimmed_faces = 0;
  int unsupported_faces = 0;             ///< removed for being far from every input point (TrimOptions::max_distance_spacing)
  int vertices_welded = 0;               ///< closer than 1e-6 of the bbox diagonal (sub-micrometre marching-cubes slivers)
  int components_removed = 0;            ///< mesh components that are not the object
  int cut_faces_removed = 0;             ///< faces entirely below the cut plane
  int cut_faces_split = 0;               ///< faces crossing it (clipped)
  int cap_faces = 0;                     ///< faces of the flat cap
  int cap_loops = 0;                     ///< cut loops closed by the cap
  int holes_filled = 0;                  ///< by repair (all passes)
  int faces_added = 0;                   ///< by hole filling
  int degenerate_faces_removed = 0;
  int duplicate_faces_removed = 0;
  int non_manifold_vertices_split = 0;
  int repair_passes = 0;                 ///< core::repairMesh calls (2, or 3 with the wrap)
  bool self_intersecting = false;        ///< the final mesh, as the last repair pass found it
  bool wrapped = false;                  ///< alpha wrap made the final mesh
  std::string wrap_reason;               ///< why it was wrapped
  double alpha = 0, offset = 0;          ///< alpha-wrap parameters used (m)
  int vertices = 0, faces = 0;           ///< final mesh
  int genus = -1;                        ///< final mesh (one component), −1 when not ok
  double point_spacing = 0;              ///< mean nearest-neighbour distance of the object's points (m)
  bool mirrored = false;                 ///< the back was completed by mirroring (CompleteOptions)
  int mirrored_points = 0;               ///< points added by the mirror
  int octree_depth = 0;                  ///< Poisson octree depth used (pcl_poisson / open3d_poisson; 0 = other back-end)
};

struct ReconstructionResult {
  bool ok = false;
  /// When !ok: what went wrong — the cloud step's message, or "reconstruction
  /// failed: …" naming what could not be fixed.
  std::string error;
  /// When ok: "ok", or "ok; " + notes (no support plane found, alpha wrapped…).
  std::string status;
  core::TriangleSoup mesh;     ///< closed, outward-oriented 2-manifold (passes core::validate) when ok
  Vec3 up = Vec3::UnitZ();     ///< unit
  double ground_height = 0;    ///< up · p of the ground
  bool plane_found = false;
  std::string backend;
  /// The cloud step's result: the chosen cluster's points and normals,
  /// cluster sizes, the chosen index, points in/out of every filter, timings.
  sensing::CloudResult cloud;
  ReconstructionQuality quality;
  core::Timings timings;       ///< cloud, poisson, trim, repair, component, cut, wrap, validate (ms)
};

/// The whole stage. Never throws on bad data (the result says what was
/// wrong); throws core::InputError on invalid options.
ReconstructionResult reconstructFromViews(const std::vector<sensing::View>& views, const ReconstructOptions& options = {});

/// The stage after the cloud step (for callers that ran processViews themselves).
/// Several threads may call it with the same options: it reads a private
/// copy of them (the PCL Poisson back-end serialises its own calls).
ReconstructionResult reconstructFromCloud(const sensing::CloudResult& cloud, const ReconstructOptions& options = {});

/// Every object of a scene, each reconstructed on its own.
struct SceneReconstruction {
  /// The cloud step (plane, workspace, every object's points). When !cloud.ok
  /// there is no object and cloud.status says why.
  sensing::CloudResult cloud;
  /// One per cloud.objects entry (same order, same id), each with its own
  /// status; its `cloud` holds only that object's points.
  std::vector<ReconstructionResult> objects;
  core::Timings timings;       ///< cloud, objects (ms)
  int succeeded() const {
    int n = 0;
    for (const auto& o : objects) n += o.ok ? 1 : 0;
    return n;
  }
};

/// The cloud step once, then reconstructFromCloud on every object (in
/// parallel on `threads` threads, 0 = hardware; the result does not depend
/// on it). Never throws on bad data; throws core::InputError on invalid options.
SceneReconstruction reconstructScene(const std::vector<sensing::View>& views, const ReconstructOptions& options = {},
                                     int threads = 0);

/// The same on a cloud result already made (processViews), for the objects
/// `ids` only (empty: all); the others keep an empty result whose error is
/// "not reconstructed (not selected)".
SceneReconstruction reconstructObjects(sensing::CloudResult cloud, const ReconstructOptions& options,
                                       const std::vector<int>& ids = {}, int threads = 0);

/// The object's cloud result of `scene` for object `k` (what reconstructScene reconstructs).
sensing::CloudResult objectCloudResult(const sensing::CloudResult& scene, int k);

}  // namespace ropecage::reconstruct
