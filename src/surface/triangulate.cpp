// triangulated(): polygon mesh -> triangles with one centre vertex per polygon, T-vertices kept.
#include "surface/triangulate.h"

#include <limits>
#include <stdexcept>

#include "surface/export_mesh_check.h"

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
    // Area centroid: fan the polygon from corner 0 and weight each triangle's centroid by its
    // signed area along the Newell normal. Collinear T-vertices give zero-area terms, which is
    // right: unlike the vertex mean, the area centroid does not drift towards a side that
    // happens to carry many T-vertices.
    Vec3 newell = Vec3::Zero();
    Vec3 vertexMean = Vec3::Zero();
    Rgb radiositySum;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3& p = mesh.positions[corner[i]];
      newell += p.cross(mesh.positions[corner[(i + 1) % n]]);
      vertexMean += p;
      radiositySum += mesh.vertexRadiosity[corner[i]];
    }
    vertexMean /= static_cast<double>(n);
    Vec3 centre = vertexMean;
    const double newellLength = newell.norm();
    if (newellLength > 0) {
      const Vec3 normal = newell / newellLength;
      const Vec3& p0 = mesh.positions[corner[0]];
      Vec3 weighted = Vec3::Zero();
      double areaSum = 0;
      for (std::size_t i = 1; i + 1 < n; ++i) {
        const Vec3& p1 = mesh.positions[corner[i]];
        const Vec3& p2 = mesh.positions[corner[i + 1]];
        const double area = 0.5 * (p1 - p0).cross(p2 - p0).dot(normal);
        weighted += area * (p0 + p1 + p2) / 3.0;
        areaSum += area;
      }
      // A degenerate (zero-area) polygon keeps the vertex mean rather than dividing by ~0.
      if (areaSum > 0) centre = weighted / areaSum;
    }
    const auto centreIndex = static_cast<std::uint32_t>(out.positions.size());
    out.positions.push_back(centre);
    out.vertexRadiosity.push_back(radiositySum * (1.0 / static_cast<double>(n)));
    for (std::size_t i = 0; i < n; ++i) addTriangle(centreIndex, corner[i], corner[(i + 1) % n], faceRadiosity);
  }
  return out;
}

}  // namespace radmesh
