// conformed(): each face edge collects the mesh's positions on it (SegmentPoints) and gets
// them as interpolated T-vertices.
#include "surface/conformity.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <unordered_map>
#include <utility>
#include <vector>

#include "surface/export_mesh_check.h"
#include "surface/segment_points.h"

namespace radmesh {

ExportMesh conformed(const ExportMesh& mesh, const ConformityOptions& options, ConformityStats* stats) {
  detail::checkExportMesh(mesh, "conformed", std::numeric_limits<std::uint32_t>::max());
  const bool hasUv = !mesh.lightmapUv.empty();
  if (hasUv && mesh.lightmapUv.size() != mesh.positions.size())
    throw std::runtime_error("conformed: " + std::to_string(mesh.lightmapUv.size()) + " lightmap UVs for " +
                             std::to_string(mesh.positions.size()) + " vertices");
  ConformityStats counted;
  if (stats) *stats = counted;
  if (mesh.positions.empty()) return mesh;

  const detail::SegmentPoints grid(mesh.positions, options.onEdge, options.atEnd);

  ExportMesh out;
  out.positions = mesh.positions;
  out.vertexRadiosity = mesh.vertexRadiosity;
  out.lightmapUv = mesh.lightmapUv;
  out.faceRadiosity = mesh.faceRadiosity;
  out.faceStart.reserve(mesh.faceStart.size());
  out.faceVertices.reserve(mesh.faceVertices.size());

  // Inserted vertices of each undirected edge (lo index, hi index), ordered from lo to hi, so
  // the faces sharing an edge share its new vertices.
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> inserted;
  auto pointsOn = [&](std::uint32_t a, std::uint32_t b) -> const std::vector<std::uint32_t>& {
    const std::uint64_t key = static_cast<std::uint64_t>(a) << 32 | b;
    const auto [it, isNew] = inserted.try_emplace(key);
    if (!isNew) return it->second;
    for (const auto& [t, p] : grid.inside(mesh.positions[a], mesh.positions[b])) {
      const auto v = static_cast<std::uint32_t>(out.positions.size());
      out.positions.push_back(p);
      out.vertexRadiosity.push_back(mesh.vertexRadiosity[a] * (1 - t) + mesh.vertexRadiosity[b] * t);
      if (hasUv) out.lightmapUv.push_back(mesh.lightmapUv[a] * (1 - t) + mesh.lightmapUv[b] * t);
      it->second.push_back(v);
    }
    if (!it->second.empty()) ++counted.splitEdges;
    counted.insertedVertices += it->second.size();
    return it->second;
  };

  for (std::size_t f = 0; f < mesh.faceCount(); ++f) {
    const std::uint32_t* corner = mesh.faceVertices.data() + mesh.faceStart[f];
    const std::size_t n = mesh.faceStart[f + 1] - mesh.faceStart[f];
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint32_t a = corner[k], b = corner[(k + 1) % n];
      out.faceVertices.push_back(a);
      if (a == b) continue;
      const std::vector<std::uint32_t>& on = pointsOn(std::min(a, b), std::max(a, b));
      if (a < b)
        out.faceVertices.insert(out.faceVertices.end(), on.begin(), on.end());
      else
        out.faceVertices.insert(out.faceVertices.end(), on.rbegin(), on.rend());
    }
    out.faceStart.push_back(static_cast<std::uint32_t>(out.faceVertices.size()));
  }
  if (out.positions.size() > std::numeric_limits<std::uint32_t>::max())
    throw std::runtime_error("conformed: too many vertices for 32-bit indices");
  if (stats) *stats = counted;
  return out;
}

}  // namespace radmesh
