// PolygonFan: the one Gouraud reconstruction of a polygon face (fan from its area centroid),
// shared by triangulated(), the lightmap baker, the renderer and the error measurement.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "core/rgb.h"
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
