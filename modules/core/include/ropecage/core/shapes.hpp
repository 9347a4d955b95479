// ropecage/core/shapes.hpp — analytic closed meshes with known answers, for
// tests and benchmarks. Every shape is a closed, outward-oriented 2-manifold.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "ropecage/core/mesh.hpp"

namespace ropecage::core::shapes {

/// Icosphere of `radius` centred at `centre`, `subdivisions` Loop-free
/// midpoint refinements of an icosahedron (20·4^s faces).
TriangleSoup icosphere(double radius, int subdivisions, const Vec3& centre = Vec3::Zero());

/// Surface of revolution around +z: radius r(z) for z in [z0, z1], closed
/// by a pole vertex at each end. `rings` latitude rings, `segments` around.
/// The rings lie at z_i = z0 + i·(z1 - z0)/(rings + 1), i = 1..rings
/// (uniform in z, strictly inside); ring vertex j is at angle 2πj/segments.
/// Throws std::invalid_argument unless rings >= 1, segments >= 3, z0 < z1
/// and r(z_i) > 0 (finite) on every ring.
TriangleSoup revolution(const std::function<double(double)>& radius, double z0, double z1, int rings, int segments);

/// Spool: two flanges of radius R joined by a neck of radius r at mid-height
/// (smooth profile), height h, standing on z = 0. The neck circle is at
/// z = h/2, radius r exactly (a latitude ring lies there).
/// Profile r(z) = r + (R - r)(1 + cos(2πz/h))/2 on the side (R at both rims
/// z = 0 and z = h, r at z = h/2), flat disk caps at z = 0 and z = h made of
/// concentric rings down to the pole vertices (0,0,0) and (0,0,h). The side
/// has 2m + 1 rings, m = max(1, rings/2), uniform in z (rims included); each
/// cap has max(1, rings/4) inner rings. Throws std::invalid_argument unless
/// 0 < r < R, h > 0, rings >= 1, segments >= 3.
TriangleSoup spool(double flange_radius, double neck_radius, double height, int rings, int segments);

/// Dumbbell standing on z = 0 along +z: two spheres of radius Rb ("bulbs")
/// centred on the axis at z = Rb and z = Rb + d, d = 2·Rb + gap (gap = the
/// distance between the spheres along the axis), joined between their
/// centres by a smooth neck r(z) = rn + c·(z − zm)² with zm = Rb + d/2 (the
/// neck's height) and c = 4·(Rb − rn)/d², which meets the bulbs' radius at
/// their centres. Profile r(z) = the largest of the two spheres' radii there
/// and (between the centres) the neck's; height 4·Rb + gap. Profile rings
/// uniform in z strictly inside (0, height); `rings` is rounded up to an odd
/// number so that one ring lies exactly on the neck circle (z = zm, radius
/// rn), the strict minimum of the profile between the bulbs. Known answers:
/// neck girth 2π·rn, each bulb's girth (the escape width of a loop around
/// the neck, on either side) 2π·Rb. Throws std::invalid_argument unless
/// 0 < rn < Rb, gap > 0, rings >= 3, segments >= 3.
TriangleSoup dumbbell(double bulb_radius, double neck_radius, double gap, int rings, int segments);

/// Torus with tube radius r around a circle of radius R. `axis` is the
/// direction of the torus' symmetry axis; "upright" (standing on its rim
/// like a wheel) is axis = x with up = z. Lowest point at z = -(R + r).
/// Major angle 0 points along -z projected off the axis (or +x when the
/// axis is ±z), so for a horizontal axis a vertex lies exactly at the
/// lowest point. Throws std::invalid_argument unless 0 < r < R, segments
/// >= 3 and axis != 0 (it is normalised).
TriangleSoup torus(double major_radius, double minor_radius, int major_segments, int minor_segments,
                   const Vec3& axis = Vec3::UnitZ());

/// Closed surface of an implicit function f(p) = 0 (inside f < 0) by
/// marching tetrahedra on a regular grid of `cells` cells per axis over the
/// box [lo, hi]; the iso-level is nudged off grid values so the output is a
/// closed manifold. Outward oriented, vertices welded.
/// Each cube is split into the 6 Kuhn tetrahedra around its main diagonal
/// (consistent across cubes). Grid values exactly 0 count as outside, and
/// grid nodes on the box boundary are forced outside so the output is always
/// closed (a surface crossing the box is capped there). Crossings on a grid
/// edge are placed at t clamped to [1e-3, 1 - 1e-3], so no vertex coincides
/// with a grid node and no triangle is degenerate.
TriangleSoup implicitSurface(const std::function<double(const Vec3&)>& f, const Vec3& lo, const Vec3& hi, int cells);

/// A genus-2 surface (two-holed pretzel) about 2 × 1 × 0.4 in size, lying
/// in the xy-plane, made with implicitSurface.
/// f = smin(torus(x - 0.4), torus(x + 0.4), k = 0.05), each torus the
/// distance function of major radius 0.4, tube radius 0.2 around z, over the
/// box [-1.25, 1.25] x [-0.75, 0.75] x [-0.35, 0.35] (`cells` per axis).
TriangleSoup genus2(int cells);

/// A row of `holes` tori blended into one surface of genus `holes` (a
/// "pretzel"; holes = 2 is genus2() exactly), lying in the xy-plane, made
/// with implicitSurface: torus i has major radius 0.4, tube radius 0.2 and
/// centre x_i = 0.8·(i − (holes − 1)/2), blended with smin (k = 0.05), over
/// the box [−0.4·(holes − 1) − 0.85, +…] × [−0.75, 0.75] × [−0.35, 0.35]
/// (`cells` per axis). Known answers: genus `holes`; the loop around the tube
/// of the outer half of torus 0 or holes−1 is linked with the solid, length
/// ≈ 2π·0.2 (the tube's meridian; the blend only touches the inner halves).
/// Throws std::invalid_argument unless holes >= 1 and cells >= 8.
TriangleSoup pretzel(int holes, int cells);

/// A square plate with a round hole through it: the plate is
/// [−a, a] × [−a, a] × [0, t] (standing on z = 0), the hole the cylinder of
/// radius r around the z axis (0 < r < a, t > 0). Built exactly (no
/// sampling): `segments` (a multiple of 4, >= 8) vertices around the hole
/// and around the square, the square's corners among them, `rings` rings of
/// vertices between hole and square on the top and bottom faces, `layers`
/// rows of faces up each wall. Known answers: genus 1; the circle along the
/// hole's wall (z = t/2, an inscribed `segments`-gon of radius r) is
/// non-separating and not linked with the solid (a rope there slides out
/// along the hole's axis); the loop through the hole around the bridge at
/// θ = 0, 90°, 180°, 270° (the narrowest places: the rectangle of
/// cross-section (a − r) × t) is linked, length 2(a − r + t), the shortest
/// linked loop; the outer wall's loop (z = t/2, length 8a) is non-separating
/// and not linked.
TriangleSoup plateWithHole(double a, double t, double r, int segments, int rings, int layers);

/// A vase standing on z = 0, surface of revolution of
/// r(z) = 0.3 − 0.12·cos(4πz) − 0.05·z, z in [0, 1.125], with flat disk caps
/// at both ends (concentric rings down to the pole vertices). `rings`
/// latitude rings uniform in z on the side (rims included), `segments`
/// around. Known answers: two waists, the body's at z ≈ 0.5 (r ≈ 0.155,
/// length ≈ 0.974) and the neck at z ≈ 1.0 (r ≈ 0.13, length ≈ 0.817), with
/// the bulges r ≈ 0.4075 (z ≈ 0.25) and 0.3825 (z ≈ 0.75) between and the lip
/// r ≈ 0.244 (z = 1.125) above: the neck's escape margin is ≈ 2π(0.244 −
/// 0.13) ≈ 0.716 (upwards, over the lip), the body waist's ≈ 2π(0.3825 −
/// 0.155) ≈ 1.43. Both split the surface the same way (one branch).
/// Throws std::invalid_argument unless rings >= 8 and segments >= 3.
TriangleSoup vase(int rings, int segments);

/// Surface of revolution around +z of a profile polyline: `profile` holds
/// (radius, z) pairs in order from the bottom pole to the top pole (all
/// radii > 0, consecutive points distinct), closed by pole vertices at
/// (0, 0, z_bottom) and (0, 0, z_top). Each profile point becomes a ring of
/// `segments` vertices at angles 2πj/segments. Outward oriented when the
/// profile runs counter-clockwise in the (r, z) half-plane (bottom to top).
TriangleSoup revolveProfile(const std::vector<std::pair<double, double>>& profile, double z_bottom, double z_top,
                            int segments);

/// The soups one after the other (indices shifted): a union of closed
/// meshes that may overlap (a ray caster sees the union's visible surface).
TriangleSoup concatenate(const std::vector<TriangleSoup>& parts);

/// Closed test objects in metres, outward oriented, standing on z = 0 with
/// their bounding-box centre on the z axis, with known topology — the one
/// set the tests, benchmarks and simulated datasets use:
///  - "sphere": icosphere of radius 0.05 (genus 0, touches the table at one point);
///  - "bottle": surface of revolution, body radius 0.035, neck radius 0.013,
///    height 0.2, flat bottom and top (genus 0, a neck);
///  - "spool": spool(0.04, 0.02, 0.10, 48, 64): flanges R = 40 mm, neck
///    r = 20 mm at z = 50 mm, height 100 mm (genus 0, a waist);
///  - "mug": rounded solid cylinder of radius 0.04 and height 0.1 with a
///    handle (torus of radii 0.03 / 0.008 in the xz-plane, centred 0.055
///    from the axis at z = 0.05), smooth union by marching tetrahedra: one
///    closed manifold of genus 1 whose handle hole is about 37 × 44 mm; its
///    body's axis (not its bounding-box centre) is the z axis, the handle on +x;
///  - "genus2": genus2(48) scaled by 0.1 (a 250 × 150 × 40 mm pretzel lying flat).
/// Throws std::invalid_argument on another name, listing the known ones.
TriangleSoup testObject(const std::string& name);
/// Names accepted by testObject, sorted.
std::vector<std::string> testObjectNames();

/// The soup with every point moved by `offset`.
TriangleSoup translate(TriangleSoup soup, const Vec3& offset);

/// Loop-style midpoint subdivision without smoothing: each triangle -> 4.
/// Keeps the surface (for making larger benchmark meshes).
TriangleSoup subdivideMidpoint(const TriangleSoup& soup);

}  // namespace ropecage::core::shapes
