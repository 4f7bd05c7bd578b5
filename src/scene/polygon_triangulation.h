// Polygon geometry for the OBJ reader: Newell normals, diameters and ear clipping.
#pragma once

#include <array>
#include <vector>

#include "core/vec.h"

namespace radmesh::obj {

/// Newell's method: for a planar polygon, |N|/2 is its area and N/|N| its right-hand normal;
/// for a non-planar one it is the normal of the best-fit plane (Sutherland et al. 1974). O(n).
Vec3 newellVector(const std::vector<Vec3>& p);

/// Largest distance between two of the points. O(n²).
double diameter(const std::vector<Vec3>& p);

/// z of the 2D cross product a × b.
double cross2(const Vec2& a, const Vec2& b);
/// Twice the signed area of triangle (a, b, c): > 0 when counter-clockwise.
double orient(const Vec2& a, const Vec2& b, const Vec2& c);

/// Ear clipping (Meisters 1975) of a weakly simple polygon given counter-clockwise in 2D: a
/// simple polygon, concave or not, or a "keyhole" polygon whose hole is joined to the outline
/// by a bridge edge walked twice (as LightWave writes polygons with holes). A corner is an ear
/// when its triangle's orient() exceeds areaEps and the diagonal closing it is a true diagonal
/// (inside at both ends, crossing no edge; O'Rourke 1998, section 1.6) with no corner inside
/// the triangle; corners at the same point as the ear's (the bridge's twin ends) do not block
/// it. Flat corners are dropped when no ear is left. Returns corner-index triples; empty when
/// the polygon self-intersects. O(n³) worst case.
std::vector<std::array<int, 3>> earClip(const std::vector<Vec2>& q, double areaEps);

}  // namespace radmesh::obj
