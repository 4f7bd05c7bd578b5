// ExportMesh: a plain polygon mesh with linear radiosity, the hand-off from the solver's
// OpenMesh mesh to the file writers (which then need no OpenMesh).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/rgb.h"
#include "core/vec.h"

namespace radmesh {

/// Polygon soup with shared vertices. Faces are stored flat: face f has the vertex indices
/// faceVertices[faceStart[f] .. faceStart[f+1]), counter-clockwise seen from the lit side.
struct ExportMesh {
  std::vector<Vec3> positions;
  std::vector<Rgb> vertexRadiosity;  ///< linear, one per position
  std::vector<std::uint32_t> faceStart{0};
  std::vector<std::uint32_t> faceVertices;
  std::vector<Rgb> faceRadiosity;  ///< linear, one per face
  /// Lightmap texture coordinates in [0,1]², one per position; empty when there is no
  /// lightmap. (A mesh with a lightmap has its vertices split per chart.)
  std::vector<Vec2> lightmapUv;

  std::size_t faceCount() const { return faceStart.size() - 1; }
};

/// Area of polygon face f: half the length of the summed cross products of a fan from its first
/// corner (exact for planar polygons, convex or not, whatever T-vertices they carry).
inline double faceArea(const ExportMesh& mesh, std::size_t f) {
  const std::uint32_t begin = mesh.faceStart[f], end = mesh.faceStart[f + 1];
  const Vec3& origin = mesh.positions[mesh.faceVertices[begin]];
  Vec3 twiceArea = Vec3::Zero();
  for (std::uint32_t i = begin + 1; i + 1 < end; ++i)
    twiceArea += (mesh.positions[mesh.faceVertices[i]] - origin).cross(mesh.positions[mesh.faceVertices[i + 1]] - origin);
  return 0.5 * twiceArea.norm();
}

}  // namespace radmesh
