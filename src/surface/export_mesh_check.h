// checkExportMesh(): the consistency check the io writers and triangulated() run first.
#pragma once

#include <cstddef>
#include <string>

#include "surface/export_mesh.h"

namespace radmesh::detail {

/// Throws std::runtime_error("<context>: <what is wrong>") unless the mesh has one radiosity
/// per vertex and per face, non-decreasing face offsets ending at faceVertices.size(), indices
/// < positions.size(), and every face between 3 and maxFaceVertices vertices. O(face corners).
void checkExportMesh(const ExportMesh& mesh, const std::string& context, std::size_t maxFaceVertices);

}  // namespace radmesh::detail
