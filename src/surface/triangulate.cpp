// triangulated(): polygon mesh -> triangles with one centre vertex per polygon, T-vertices kept.
#include "surface/triangulate.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

#include "surface/conformity.h"
#include "surface/export_mesh_check.h"
#include "surface/polygon_fan.h"
#include "surface/segment_points.h"

namespace radmesh {

ExportMesh triangulated(const ExportMesh& mesh, std::vector<std::uint32_t>* faceTriangleStart) {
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

  const ConformityOptions tolerance;
  const detail::SegmentPoints interiorPoints(mesh.positions, tolerance.onEdge, tolerance.atEnd);
  std::vector<std::array<std::uint32_t, 3>> local;  // the current polygon's triangles
  std::vector<Vec3> candidates;                     // positions near its plane and box
  auto distanceToSegment = [](const Vec3& p, const Vec3& a, const Vec3& b) {
    const Vec3 d = b - a;
    const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
    return (p - a - t * d).norm();
  };
  // Inserts p into `local` if it lies inside an edge between two of its triangles (see below)
  // and says whether it did.
  auto insertPoint = [&](const Vec3& p) {
    const double atEnd = interiorPoints.atEnd(), onEdge = interiorPoints.onEdge();
    for (const auto& t : local)
      for (std::uint32_t v : t)
        if ((out.positions[v] - p).norm() <= atEnd) return false;  // already a vertex
    for (std::size_t i = 0; i < local.size(); ++i) {
      const std::array<std::uint32_t, 3> t = local[i];
      for (int e = 0; e < 3; ++e) {
        const std::uint32_t a = t[e], b = t[(e + 1) % 3], c = t[(e + 2) % 3];
        if (distanceToSegment(p, out.positions[a], out.positions[b]) > onEdge) continue;
        // On edge a-b: split it in this triangle and in its twin (b, a, d), if there is one
        // (without, a-b is the polygon's boundary, which conformed() already split).
        for (std::size_t j = 0; j < local.size(); ++j) {
          const std::array<std::uint32_t, 3> u = local[j];
          for (int g = 0; g < 3; ++g) {
            if (u[g] != b || u[(g + 1) % 3] != a) continue;
            const std::uint32_t d = u[(g + 2) % 3];
            const Vec3 pa = out.positions[a], ab = out.positions[b] - pa;
            const double s = std::clamp((p - pa).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
            const auto v = static_cast<std::uint32_t>(out.positions.size());
            out.positions.push_back(p);
            out.vertexRadiosity.push_back(out.vertexRadiosity[a] * (1 - s) + out.vertexRadiosity[b] * s);
            local[i] = {a, v, c};
            local.push_back({v, b, c});
            local[j] = {b, v, d};
            local.push_back({v, a, d});
            return true;
          }
        }
        return false;  // on the polygon's boundary
      }
    }
    return false;  // strictly inside a triangle (no T-junction: left alone), or outside
  };
  auto addTriangle = [&out](std::uint32_t a, std::uint32_t b, std::uint32_t c, const Rgb& radiosity) {
    out.faceVertices.insert(out.faceVertices.end(), {a, b, c});
    out.faceStart.push_back(static_cast<std::uint32_t>(out.faceVertices.size()));
    out.faceRadiosity.push_back(radiosity);
  };

  if (faceTriangleStart) faceTriangleStart->assign(1, 0);
  for (std::size_t f = 0; f < mesh.faceCount(); ++f) {
    const std::uint32_t* corner = mesh.faceVertices.data() + mesh.faceStart[f];
    const std::size_t n = mesh.faceStart[f + 1] - mesh.faceStart[f];
    const Rgb& faceRadiosity = mesh.faceRadiosity[f];
    if (n == 3) {
      addTriangle(corner[0], corner[1], corner[2], faceRadiosity);
      if (faceTriangleStart) faceTriangleStart->push_back(static_cast<std::uint32_t>(out.faceCount()));
      continue;
    }
    // The one fan every output shares (surface/polygon_fan.h), so the file is what the
    // lightmap bakes, render draws and eval measures.
    const PolygonFan fan = fanOf(mesh, f);
    const auto centreIndex = static_cast<std::uint32_t>(out.positions.size());
    out.positions.push_back(fan.centre);
    out.vertexRadiosity.push_back(fan.centreRadiosity);
    // The fan triangles, then every other vertex position of the mesh that lies inside one of
    // their edges between two of them (another surface's vertex on this face, e.g. a chair
    // leg's corner on a floor's spoke) inserted, splitting both triangles, with radiosity
    // interpolated along the edge: the Gouraud surface stays the fan's, and no T-junction
    // remains inside the face (conformed() handles the face edges). New edges may run through
    // further points, so passes repeat until one inserts nothing. A point strictly inside a
    // triangle is no T-junction and is left alone; without points on edges the triangles are
    // the fan itself.
    local.clear();
    for (std::size_t k = 0; k < n; ++k) local.push_back({centreIndex, corner[k], corner[(k + 1) % n]});
    Vec3 lo = fan.centre, hi = fan.centre, newell = Vec3::Zero();
    for (std::size_t k = 0; k < n; ++k) {
      const Vec3& p = mesh.positions[corner[k]];
      lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
      newell += p.cross(mesh.positions[corner[(k + 1) % n]]);
    }
    if (newell.norm() > 0) {
      const Vec3 normal = newell.normalized();
      candidates.clear();
      for (const Vec3& p : interiorPoints.inBox(lo, hi))
        if (std::abs((p - fan.centre).dot(normal)) <= interiorPoints.onEdge()) candidates.push_back(p);  // on the plane
      for (bool inserted = true; inserted && !candidates.empty();) {
        inserted = false;
        for (std::size_t c = 0; c < candidates.size();) {
          if (insertPoint(candidates[c])) {
            candidates.erase(candidates.begin() + static_cast<std::ptrdiff_t>(c));
            inserted = true;
          } else {
            ++c;
          }
        }
      }
    }
    for (const auto& t : local) addTriangle(t[0], t[1], t[2], faceRadiosity);
    if (faceTriangleStart) faceTriangleStart->push_back(static_cast<std::uint32_t>(out.faceCount()));
  }
  if (out.positions.size() > std::numeric_limits<std::uint32_t>::max())
    throw std::runtime_error("triangulated: too many vertices for 32-bit indices");
  return out;
}

}  // namespace radmesh
