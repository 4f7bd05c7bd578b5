// triangulated(): polygon mesh -> triangles with one centre vertex per polygon, T-vertices kept.
#include "surface/triangulate.h"

#include <limits>
#include <stdexcept>

#include "surface/export_mesh_check.h"
#include "surface/polygon_fan.h"

namespace radmesh {

ExportMesh triangulated(const ExportMesh& mesh) {
  detail::checkExportMesh(mesh, "triangulated", std::numeric_limits<std::uint32_t>::max());

  // Sizes first, so every vector is allocated once.
  std::size_t polygons = 0, triangles = 0;
  for (std::size_t f = 0; f < mesh.faceCount(); ++f) {
    const std::size_t n = mesh.faceStart[f + 1] - mesh.faceStart[f];
    if (n > 3) ++polygons;
    triangles += n > 3 ? n : 1;
  }
  if (mesh.positions.size() + polygons > std::numeric_limits<std::uint32_t>::max()) {
    throw std::runtime_error("triangulated: too many vertices for 32-bit indices");
  }

  ExportMesh out;
  out.positions = mesh.positions;
  out.vertexRadiosity = mesh.vertexRadiosity;
  out.positions.reserve(mesh.positions.size() + polygons);
  out.vertexRadiosity.reserve(mesh.positions.size() + polygons);
  out.faceStart.reserve(triangles + 1);
  out.faceVertices.reserve(3 * triangles);
  out.faceRadiosity.reserve(triangles);

  auto addTriangle = [&out](std::uint32_t a, std::uint32_t b, std::uint32_t c, const Rgb& radiosity) {
    out.faceVertices.insert(out.faceVertices.end(), {a, b, c});
    out.faceStart.push_back(static_cast<std::uint32_t>(out.faceVertices.size()));
    out.faceRadiosity.push_back(radiosity);
  };

  for (std::size_t f = 0; f < mesh.faceCount(); ++f) {
    const std::uint32_t* corner = mesh.faceVertices.data() + mesh.faceStart[f];
    const std::size_t n = mesh.faceStart[f + 1] - mesh.faceStart[f];
    const Rgb& faceRadiosity = mesh.faceRadiosity[f];
    if (n == 3) {
      addTriangle(corner[0], corner[1], corner[2], faceRadiosity);
      continue;
    }
    // The one fan every output shares (surface/polygon_fan.h), so the file is what the
    // lightmap bakes, render draws and eval measures.
    const PolygonFan fan = fanOf(mesh, f);
    const auto centreIndex = static_cast<std::uint32_t>(out.positions.size());
    out.positions.push_back(fan.centre);
    out.vertexRadiosity.push_back(fan.centreRadiosity);
    for (std::size_t i = 0; i < n; ++i) addTriangle(centreIndex, corner[i], corner[(i + 1) % n], faceRadiosity);
  }
  return out;
}

}  // namespace radmesh
