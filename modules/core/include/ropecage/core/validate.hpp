// ropecage/core/validate.hpp — counting every defect that keeps a triangle
// soup from being a closed, orientable 2-manifold.
#pragma once

#include <string>
#include <vector>

#include "ropecage/core/mesh.hpp"

namespace ropecage::core {

struct ValidationOptions {
  /// Faces with area below area_tolerance · (bbox diagonal)² count as degenerate.
  double area_tolerance = 1e-14;
};

struct ValidationReport {
  int vertices = 0;
  int faces = 0;
  int border_edges = 0;            ///< edges with exactly one face
  int holes = 0;                   ///< simple closed loops of border edges (loops touching at a vertex count separately)
  int non_manifold_edges = 0;      ///< edges with three or more faces
  int non_manifold_vertices = 0;   ///< vertices whose faces form more than one fan
  int degenerate_faces = 0;        ///< repeated vertex index or (near) zero area
  int duplicate_faces = 0;         ///< faces with the same three vertices as an earlier one
  int orientation_conflicts = 0;   ///< manifold edges used twice in the same direction
  int invalid_faces = 0;           ///< faces with a vertex index outside [0, #V) (left out of all other counts)
  int unreferenced_vertices = 0;   ///< not a defect: dropped silently
  int components = 0;              ///< connected components (through edges)
  /// True when none of the defects above is present (unreferenced vertices
  /// do not count).
  bool ok() const;
  /// Human-readable list of the defects, e.g. "12 border edges in 2 holes;
  /// 3 non-manifold vertices". "closed orientable 2-manifold" when ok().
  std::string summary() const;
};

/// Faces with a repeated vertex index (counted as degenerate) or out-of-range
/// index, and second copies of a face (duplicates), are left out of the edge
/// and vertex analysis. Faces with zero area but distinct indices count as
/// degenerate and still take part in it. An empty soup is not ok() ("no faces").
ValidationReport validate(const TriangleSoup& soup, const ValidationOptions& options = {});

/// One connected component of a soup (faces connected through shared edges).
struct Component {
  TriangleSoup soup;               ///< compacted: its own vertex numbering
  std::vector<int> vertex_ids;     ///< local vertex -> vertex index in the input soup
  std::vector<int> face_ids;       ///< local face -> face index in the input soup
};

/// Splits a soup into connected components, largest first.
std::vector<Component> splitComponents(const TriangleSoup& soup);

/// Flips every face when the closed mesh encloses negative volume, so that
/// normals point outward. Returns true when it flipped.
bool orientOutward(TriangleSoup& soup);

}  // namespace ropecage::core
