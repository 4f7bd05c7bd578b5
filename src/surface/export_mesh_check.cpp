// ExportMesh consistency check shared by the io writers and triangulated().
#include "surface/export_mesh_check.h"

#include <stdexcept>

namespace radmesh::detail {

void checkExportMesh(const ExportMesh& mesh, const std::string& context, std::size_t maxFaceVertices) {
  auto fail = [&](const std::string& what) { throw std::runtime_error(context + ": " + what); };
  if (mesh.vertexRadiosity.size() != mesh.positions.size()) {
    fail(std::to_string(mesh.vertexRadiosity.size()) + " vertex radiosities for " + std::to_string(mesh.positions.size()) +
         " vertices");
  }
  if (mesh.faceStart.empty() || mesh.faceStart.front() != 0 || mesh.faceStart.back() != mesh.faceVertices.size()) {
    fail("face offsets do not start at 0 and end at the number of face corners");
  }
  const std::size_t faces = mesh.faceCount();
  if (mesh.faceRadiosity.size() != faces) {
    fail(std::to_string(mesh.faceRadiosity.size()) + " face radiosities for " + std::to_string(faces) + " faces");
  }
  for (std::size_t f = 0; f < faces; ++f) {
    if (mesh.faceStart[f + 1] < mesh.faceStart[f]) fail("face offsets decrease at face " + std::to_string(f));
    const std::size_t n = mesh.faceStart[f + 1] - mesh.faceStart[f];
    if (n < 3 || n > maxFaceVertices) {
      fail("face " + std::to_string(f) + " has " + std::to_string(n) + " vertices; allowed are 3 to " +
           std::to_string(maxFaceVertices));
    }
  }
  const std::size_t vertices = mesh.positions.size();
  for (std::size_t i = 0; i < mesh.faceVertices.size(); ++i) {
    if (mesh.faceVertices[i] >= vertices) {
      fail("face corner " + std::to_string(i) + " refers to vertex " + std::to_string(mesh.faceVertices[i]) + " of " +
           std::to_string(vertices));
    }
  }
}

}  // namespace radmesh::detail
