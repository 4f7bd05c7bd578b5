// Test support: export meshes built face by face.
#pragma once

#include <cstdint>
#include <vector>

#include "core/rgb.h"
#include "surface/export_mesh.h"

namespace radmesh::test {

/// Appends a face with these corners (vertex indices) and flat radiosity to `mesh`.
inline void addFace(ExportMesh& mesh, const std::vector<std::uint32_t>& corners, const Rgb& radiosity) {
  mesh.faceVertices.insert(mesh.faceVertices.end(), corners.begin(), corners.end());
  mesh.faceStart.push_back(static_cast<std::uint32_t>(mesh.faceVertices.size()));
  mesh.faceRadiosity.push_back(radiosity);
}

}  // namespace radmesh::test
