// ropecage/rings/caging.hpp — what a ring means for caging (beyond the paper).
//
// Separating vs not: the surface is cut along the ring's strip (every face
// the ring crosses split into its left and right piece, a ring through a
// vertex taken as pushed infinitesimally to its strip's side) and the two
// sides are flooded in turns through uncut edges from the ring's first face
// (the flood that ends first bounds the smaller side, so a ring costs its
// smaller side, not the mesh). If the floods meet, the ring is
// non-separating: it goes around a handle and a closed rope there cannot
// slip off without passing through the object. The mesh must be connected
// (the planner analyses one component at a time).
//
// Escape margin of a separating ring (isocurve-sweep estimate, documented
// in docs/output-format.md): for each side, the side's *width* — the
// longest closed curve a rope must pass over to slide off that side — is
// estimated as the largest total length of the field's level set on that
// side, over `sweep_levels` uniform levels outside the ring's own field
// range (levels above the ring's highest value, or below its lowest). That
// is the min–max of a sweep by isocurves, an upper bound of the true width
// up to the gap between the ring and the first level. margin = width − |ring|.
#pragma once

#include <mutex>
#include <string>
#include <vector>

#include "ropecage/rings/ring.hpp"

namespace ropecage::rings {

struct CagingOptions {
  int sweep_levels = 128;  ///< uniform levels in (0, g_max) for the sweep
  /// A separating ring is a cage (a waist) only when its escape margin is at
  /// least this fraction of its length; the others are dropped (planner.hpp).
  double min_escape_margin = 0.01;
};

struct RingSide {
  bool touches_ground = false;  ///< holds a ground (source) vertex
  int faces = 0;                ///< uncut faces on this side
  double width = 0;             ///< isocurve-sweep width (metres)
  double margin = 0;            ///< width − ring length (metres)
};

struct CagingAnalysis {
  bool simple = true;       ///< crosses every face at most once (else sides are not computed)
  bool separating = true;   ///< cutting along the ring splits the surface in two
  RingSide sides[2];        ///< left and right of the ring, valid when separating && simple
  /// min(sides[·].margin): how much longer than the ring a rope must be to
  /// slide off; +inf for a non-separating ring.
  double escape_margin = 0;
  std::string method = "isocurve_sweep";
  /// Side (0 left, 1 right) of every landmark vertex given to the analyzer,
  /// valid when separating && simple: rings with the same sides (up to
  /// swapping them) split the surface the same way.
  std::vector<signed char> landmark_sides;
};

/// Precomputes the level sets once per mesh and field, then analyses rings.
class CagingAnalyzer {
 public:
  /// `landmarks`: vertices whose side every separating ring reports (the
  /// planner passes a ground vertex and the critical points).
  CagingAnalyzer(const core::SurfaceMesh& mesh, const std::vector<double>& field, const CagingOptions& options = {},
                 std::vector<int> landmarks = {});
  CagingAnalysis analyze(const Sleeve& sleeve, const std::vector<SurfacePoint>& ring) const;
  /// Builds now what analyze() needs from the field alone (the sweep's
  /// isocurve pieces), e.g. on a thread that would otherwise wait; the
  /// first analyze() of a separating ring does it otherwise. Thread-safe.
  void prepare() const { pieces(); }

 private:
  /// One connected piece of a sweep level's isocurve: a ring outside the
  /// level's range does not meet it, so the whole piece lies on one side,
  /// that of `above` (a vertex over the level next to it) when the ring is
  /// below the level and of `below` when it is above.
  struct Piece {
    int level;
    double length;
    int above, below;
  };
  /// The sweep's pieces, built by the first separating ring that needs them.
  const std::vector<Piece>& pieces() const;
  void buildPieces() const;
  const core::SurfaceMesh& mesh_;
  const std::vector<double>& field_;
  double gmax_ = 0;
  std::vector<double> levels_;
  mutable std::once_flag pieces_once_;
  mutable std::vector<Piece> pieces_;
  std::vector<int> landmarks_;
  std::vector<int> ground_;  ///< vertices where the field is 0
};

}  // namespace ropecage::rings
