// ExportMesh: a plain polygon mesh with linear radiosity, the hand-off from the solver's
// OpenMesh mesh to the file writers (which then need no OpenMesh).
#pragma once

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

}  // namespace radmesh
