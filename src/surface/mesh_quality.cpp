// Face aspect ratios of a polygon mesh, T-vertices merged into the sides they lie on.
#include "surface/mesh_quality.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace radmesh {

double faceAspectRatio(const ExportMesh& mesh, std::size_t face) {
  const std::uint32_t begin = mesh.faceStart[face], end = mesh.faceStart[face + 1];
  const std::size_t n = end - begin;
  auto at = [&](std::size_t k) -> const Vec3& { return mesh.positions[mesh.faceVertices[begin + k % n]]; };
  // Area by the vector area (planar faces) and the corners: the vertices where the boundary
  // turns (a T-vertex lies on the straight side between two corners).
  Vec3 vectorArea = Vec3::Zero();
  for (std::size_t k = 1; k + 1 < n; ++k) vectorArea += (at(k) - at(0)).cross(at(k + 1) - at(0));
  const double area = 0.5 * vectorArea.norm();
  if (!(area > 0)) return std::numeric_limits<double>::infinity();
  std::vector<std::size_t> corners;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3 in = at(k) - at(k + n - 1), out = at(k + 1) - at(k);
    if (in.cross(out).norm() > 1e-9 * in.norm() * out.norm()) corners.push_back(k);
  }
  double longest = 0;
  for (std::size_t c = 0; c < corners.size(); ++c)
    longest = std::max(longest, (at(corners[(c + 1) % corners.size()]) - at(corners[c])).squaredNorm());
  // A triangle counts as the parallelogram it halves (2 × its area), so the halves of a k × 1
  // rectangle score (k² + 1)/k ≈ k as the rectangle does, and a right isosceles one scores 1.
  return longest / (corners.size() == 3 ? 2 * area : area);
}

AspectStats aspectStats(const ExportMesh& mesh, double bound) {
  AspectStats s;
  s.bound = bound;
  s.faces = mesh.faceCount();
  for (std::size_t f = 0; f < mesh.faceCount(); ++f) {
    const std::uint32_t begin = mesh.faceStart[f], end = mesh.faceStart[f + 1];
    Vec3 vectorArea = Vec3::Zero();
    const Vec3& p0 = mesh.positions[mesh.faceVertices[begin]];
    for (std::uint32_t k = begin + 1; k + 1 < end; ++k)
      vectorArea += (mesh.positions[mesh.faceVertices[k]] - p0).cross(mesh.positions[mesh.faceVertices[k + 1]] - p0);
    const double area = 0.5 * vectorArea.norm();
    s.area += area;
    if (faceAspectRatio(mesh, f) > bound) {
      ++s.elongatedFaces;
      s.elongatedArea += area;
    }
  }
  return s;
}

}  // namespace radmesh
