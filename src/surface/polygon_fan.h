// PolygonFan: the one Gouraud reconstruction of a polygon face (fan from its area centroid),
// shared by triangulated(), the lightmap baker, the renderer and the error measurement.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "core/rgb.h"
#include "core/sampling.h"
#include "core/vec.h"
#include "surface/export_mesh.h"

namespace radmesh {

/// The fan of one ExportMesh face. A triangle is its own fan (one fan triangle, the face
/// itself). A polygon with n > 3 corners is fanned into n triangles (centre, v_k, v_{k+1})
/// around one centre vertex: the polygon's area centroid (the vertex mean if its area is 0),
/// carrying the least-squares linear fit of its vertex radiosities evaluated there (clamped to
/// their range; for a parallelogram without T-vertices, their mean), so a linear field is
/// reproduced exactly even on a polygon with T-vertices along one side. Unlike the vertex mean, the area centroid does
/// not drift towards a side with many collinear T-vertices, and for a convex polygon it is
/// strictly inside, so no fan triangle is degenerate. This is the surface every output shows:
/// triangulated() writes it, the lightmap bakes it, render draws it and eval measures it.
struct PolygonFan {
  Vec3 centre = Vec3::Zero();  ///< area centroid, world units (computed for triangles too)
  Rgb centreRadiosity;         ///< linear fit of the vertex radiosities at the centre, linear RGB
};

/// The fan centre's value as a linear function of the corner values, before PolygonFan clamps
/// it: the least-squares plane through the corners' (position, value) pairs evaluated at the
/// centre, Σ_j weight(p_j) v_j with Σ_j weight(p_j) = 1. The display (fanOf) and the vertex fit
/// (display/vertex_fit.h) both use it, so the fit optimises the surface that is shown (a fit
/// that took the corners' mean instead fitted, on the Cornell box's short block top, a surface
/// 0.3 % brighter than the one shown; README). A triangle's or parallelogram's weights are all
/// 1/n.
struct FanCentreWeights {
  Vec3 vertexMean = Vec3::Zero(), t = Vec3::Zero(), b = Vec3::Zero();  ///< in-plane frame at the corners' mean
  double wu = 0, wv = 0;                                                ///< S⁻¹ (centre − vertexMean) in that frame
  double mean = 0;                                                      ///< 1/n
  /// Weight of the corner at `corner`. Cost O(1).
  double operator()(const Vec3& corner) const {
    const Vec3 d = corner - vertexMean;
    return mean + d.dot(t) * wu + d.dot(b) * wv;
  }
};

/// FanCentreWeights of a polygon with n >= 1 corners at position(0..n−1), in the plane of unit
/// `normal`, for the fan centre `centre`. Corners that are collinear (no plane through them)
/// get the plain mean's 1/n. Cost O(n), no allocation.
template <class PositionAt>
FanCentreWeights fanCentreWeights(std::size_t n, PositionAt position, const Vec3& normal, const Vec3& centre) {
  FanCentreWeights w;
  w.mean = 1.0 / static_cast<double>(n);
  for (std::size_t i = 0; i < n; ++i) w.vertexMean += position(i);
  w.vertexMean *= w.mean;
  basisAround(normal, w.t, w.b);
  double suu = 0, suv = 0, svv = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 d = position(i) - w.vertexMean;
    const double u = d.dot(w.t), v = d.dot(w.b);
    suu += u * u;
    suv += u * v;
    svv += v * v;
  }
  const double det = suu * svv - suv * suv;
  if (!(det > 1e-12 * (suu + svv) * (suu + svv))) return w;
  const Vec3 d = centre - w.vertexMean;
  const double u = d.dot(w.t), v = d.dot(w.b);
  // The plane's gradient is S⁻¹ Σ_j (v_j − v̄)(u_j, v_j), S = [[suu, suv], [suv, svv]]; at the
  // centre it adds (v_j − v̄)·(u_j, v_j)·S⁻¹(u, v), and Σ_j (u_j, v_j) = 0 drops the v̄ term.
  w.wu = (svv * u - suv * v) / det;
  w.wv = (suu * v - suv * u) / det;
  return w;
}

/// Fan of face `face` of `mesh`. Precondition: face < mesh.faceCount() with >= 3 valid corners
/// (checkExportMesh). Cost O(corners).
PolygonFan fanOf(const ExportMesh& mesh, std::size_t face);

/// fanOf() of every face, in face order. Cost O(face corners).
std::vector<PolygonFan> fansOf(const ExportMesh& mesh);

/// Number of fan triangles of a face with `corners` corners: 1 for a triangle, else corners.
inline std::size_t fanTriangleCount(std::size_t corners) { return corners == 3 ? 1 : corners; }

/// One fan triangle with its corner positions and linear radiosities, counter-clockwise as the
/// face. For a polygon, corner 0 is the fan centre.
struct FanTriangle {
  std::array<Vec3, 3> position;
  std::array<Rgb, 3> radiosity;
};

/// Fan triangle k (< fanTriangleCount) of face `face`, whose fan is `fan` (from fanOf). A
/// triangle face gives (v0, v1, v2); a polygon (centre, v_k, v_{k+1 mod n}). Cost O(1).
FanTriangle fanTriangle(const ExportMesh& mesh, std::size_t face, const PolygonFan& fan, std::size_t k);

/// Barycentric weights of p in triangle t, measured along normal (any length, not
/// perpendicular to the triangle's plane): w[i] belongs to corner i, w[2] = 1 − w[0] − w[1].
/// Returns false (w untouched) for a degenerate triangle. Cost O(1).
bool fanWeights(const FanTriangle& t, const Vec3& p, const Vec3& normal, std::array<double, 3>& w);

/// Mean of the Gouraud radiosity over face `face` (whose fan is `fan`): the fan triangles'
/// corner means weighted by their areas; for a face of zero area, its corners' mean. What a
/// viewer sees of the face, on average. Cost O(corners).
Rgb fanMean(const ExportMesh& mesh, std::size_t face, const PolygonFan& fan);

/// Linear radiosity at point p of fan triangle t: the barycentric blend of its corner values,
/// with negative weights (p a rounding error outside) clamped to 0 and the rest renormalised, so
/// the result is always a convex blend of the corners. A degenerate triangle gives corner 0's
/// value. Cost O(1).
Rgb interpolate(const FanTriangle& t, const Vec3& p, const Vec3& normal);

/// Gouraud radiosity at point p on (or near) face `face`: interpolate() in the fan triangle that
/// contains p — the one whose smallest barycentric weight is largest, which is exactly the
/// containing one for p inside and the nearest for p on an edge or just outside. `normal` is
/// the face's plane normal. With every fan triangle degenerate, the first corner's value (the
/// centre's for a polygon). Cost O(corners).
Rgb fanRadiosity(const ExportMesh& mesh, std::size_t face, const PolygonFan& fan, const Vec3& p, const Vec3& normal);

}  // namespace radmesh
