// conformed(): shares split points across surfaces, so that both sides of every shared edge
// carry the same vertex positions while each side keeps its own colours.
#pragma once

#include <cstddef>

#include "surface/export_mesh.h"

namespace radmesh {

/// Tolerances of conformed(), as fractions of the mesh's bounding-box diagonal.
struct ConformityOptions {
  /// A vertex position lies on an edge when its distance from the edge's segment is at most
  /// this (default 1e-5: far below any element the solver makes, far above double rounding of
  /// midpoints, and above float rounding, so a file's reader finds nothing this pass missed).
  double onEdge = 1e-5;
  /// ... and when it is farther than this from both ends of the edge (default 1e-7: a point
  /// nearer an end is that end; still above float resolution, so no written edge collapses).
  double atEnd = 1e-7;
};

/// What conformed() did.
struct ConformityStats {
  std::size_t splitEdges = 0;        ///< distinct undirected face edges that received vertices
  std::size_t insertedVertices = 0;  ///< new vertices (one per split edge and position)
};

/// A copy of `mesh` in which every face edge (a, b) also runs through every vertex position of
/// the mesh lying on it (ConformityOptions), in order from a to b — T-vertices, so that the
/// faces on both sides of a crease or material boundary, whose vertices are not shared, meet at
/// the same points and no triangulation of the result has a T-junction. An inserted point is a
/// new vertex at exactly the other side's position (bit for bit, so a file's two sides agree
/// after float rounding too), shared by the faces that share the edge (a, b), with radiosity
/// (and lightmap UV, when present) interpolated linearly along a–b from a's and b's values:
/// colours stay per side and the Gouraud surface along the edge is unchanged. Faces keep their
/// order and face radiosity, existing vertices their indices; only polygons grow (a triangle
/// may become a polygon with collinear corners). A convex face stays convex up to the onEdge
/// tolerance, so its PolygonFan (area centroid) stays inside and the fan valid. The fan
/// centre's radiosity, the linear fit of the face's vertex values, can change slightly where
/// vertices are added (not for a field linear along the edge). Throws std::runtime_error for an inconsistent mesh (checkExportMesh). Cost
/// O(vertices log vertices + face corners × (edge length / grid cell + 1)), the grid cell being
/// about diagonal / √vertices.
ExportMesh conformed(const ExportMesh& mesh, const ConformityOptions& options = {}, ConformityStats* stats = nullptr);

}  // namespace radmesh
