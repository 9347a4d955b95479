// ropecage/core/io.hpp — loading OFF/OBJ/PLY/STL through CGAL's polygon-soup
// I/O, with checks on every value and welding of duplicate vertices.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "ropecage/core/mesh.hpp"

namespace ropecage::core {

struct LoadOptions {
  /// Merge vertices with identical coordinates (triangle soups exported from
  /// OBJ/STL repeat every vertex once per face).
  bool weld = true;
  /// Vertices closer than this (metres) are merged too; 0 = exact duplicates only.
  double weld_tolerance = 0.0;
};

struct LoadedMesh {
  TriangleSoup soup;             ///< welded triangles (polygons fan-triangulated)
  std::string format;            ///< "off", "obj", "ply" or "stl"
  int input_vertices = 0;        ///< vertices in the file
  int input_polygons = 0;        ///< polygons in the file
  int polygons_triangulated = 0; ///< polygons with more than 3 corners that were split
  /// vertex_map[i] = index in `soup.points` of the file's vertex i, or -1
  /// when the vertex is used by no face (dropped). Identity when nothing changed.
  std::vector<int> vertex_map;
  bool indices_changed = false;  ///< true when vertex_map is not the identity
  int welded_vertices = 0;       ///< file vertices merged into another one
};

/// A token of a file as an error message shows it: its first `max_bytes`
/// bytes, each unprintable one (control or non-ASCII) as '?', and "..." when
/// there was more. Shared by the mesh readers and the cloud pre-checks.
std::string printable(const std::string& token, std::size_t max_bytes);

/// Loads a mesh file. Throws InputError with the file name and the problem:
/// missing/unreadable file, unknown extension, empty file, unparsable content,
/// no faces, NaN/inf coordinates, face indices out of range, polygons with
/// fewer than 3 corners.
LoadedMesh loadMesh(const std::string& path, const LoadOptions& options = {});

/// Welds duplicate vertices of a soup in place (exact, or within `tolerance`),
/// drops unreferenced vertices; returns old→new index map (-1 = dropped).
std::vector<int> weldVertices(TriangleSoup& soup, double tolerance = 0.0);

/// Writes a soup as OFF or PLY (by extension of `path`); throws InputError.
void saveMesh(const std::string& path, const TriangleSoup& soup);

}  // namespace ropecage::core
