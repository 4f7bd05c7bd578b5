// Form factors: the point-to-point kernel, the differential-area-to-polygon form factor
// (Lambert), and the cheap unoccluded estimate the power oracle uses. Argument order is
// always (receiver, source).
#pragma once

#include <span>

#include "core/vec.h"

namespace radmesh {

/// Point-to-point kernel without visibility:
///   G(x, y) = cosθx · cosθy / (π |x − y|²),  0 when either point faces away or x == y.
/// x, nx: receiver point and unit normal; y, ny: source point and unit normal. Units 1/area.
double pointKernel(const Vec3& x, const Vec3& nx, const Vec3& y, const Vec3& ny);

/// Form factor from a differential area at x (unit normal n) to a planar polygon, no
/// occlusion (Lambert's formula). The polygon is clipped to the half-space above x's tangent
/// plane first, so partly-below polygons are handled. Dimensionless, in [0, 1].
/// The polygon is planar and one-sided like the kernel: corners counter-clockwise seen from
/// its lit side (the Patch convention); seen from behind it gives 0. n is a unit vector.
/// Cost: O(polygon.size()), no allocation.
double pointToPolygonFormFactor(const Vec3& x, const Vec3& n, std::span<const Vec3> polygon);

/// Hanrahan's cheap unoccluded estimate of the form factor from a receiver at x (normal nx)
/// to a source of area sourceArea centred at y (normal ny):
///   F̃ = A_j / (π d² + A_j) · cosθx · cosθy, clamped to [0, 1].
double discFormFactorEstimate(const Vec3& x, const Vec3& nx, const Vec3& y, const Vec3& ny, double sourceArea);

/// Closed form: parallel, directly opposed a×b rectangles at distance c (FACTS.md).
double parallelRectanglesFormFactor(double a, double b, double c);
/// Closed form: perpendicular rectangles sharing an edge of length l; from w×l to h×l.
double perpendicularRectanglesFormFactor(double w, double h, double l);

}  // namespace radmesh
