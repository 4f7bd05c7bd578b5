// triangulated(): a polygon ExportMesh as triangles, each polygon fanned around one centre
// vertex, T-vertices kept (for glTF and --triangulate).
#pragma once

#include <cstdint>
#include <vector>

#include "surface/export_mesh.h"

namespace radmesh {

/// Triangle-only copy of a polygon mesh that keeps every vertex, including T-vertices (a
/// polygon's collinear vertices where a neighbour was split), so the result stays crack-free.
/// Triangles are copied. A polygon with n > 3 vertices gets one new vertex at its area
/// centroid and is fanned into n triangles (centre, v_i, v_{i+1}) — its PolygonFan
/// (surface/polygon_fan.h), bit for bit; for a convex polygon the
/// centre is strictly inside, so no triangle is degenerate even with collinear vertices (a
/// fan from a corner would be). All triangles keep the polygon's face radiosity; the centre's
/// vertex radiosity is the linear fit of the polygon's vertex radiosities there (PolygonFan),
/// within their range, so Gouraud shading
/// inside the polygon stays a blend of its own vertex colours instead of showing a star
/// around a centre set to the (differently averaged) face value.
/// Every other vertex position of the mesh lying inside an edge between two fan triangles
/// (another surface's vertex on this face, e.g. a chair leg's corner on a floor's spoke) is
/// inserted, the two triangles split in two each, with radiosity interpolated along the edge:
/// the Gouraud surface is the fan's, and with conformed() for the face edges no T-junction
/// remains. Points strictly inside a triangle are left alone. Tolerances as ConformityOptions'.
/// Preconditions as for the writers (valid indices, one radiosity per vertex and per face);
/// throws std::runtime_error otherwise. Cost O(vertices + face corners).
/// With faceTriangleStart, it receives faceCount() + 1 offsets: face f's triangles are
/// [start[f], start[f+1]) of the result, in face order; vertices below mesh.positions.size()
/// are the input's, the rest (fan centres, inserted points) belong to one face each.
ExportMesh triangulated(const ExportMesh& mesh, std::vector<std::uint32_t>* faceTriangleStart = nullptr);

}  // namespace radmesh
