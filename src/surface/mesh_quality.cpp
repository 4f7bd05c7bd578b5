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
  const double area = faceArea(mesh, face);
  if (!(area > 0)) return std::numeric_limits<double>::infinity();
  // The corners: the vertices where the boundary turns (a T-vertex lies on the straight side
  // between two corners).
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
    const double area = faceArea(mesh, f);
    s.area += area;
    if (faceAspectRatio(mesh, f) > bound) {
      ++s.elongatedFaces;
      s.elongatedArea += area;
    }
  }
  return s;
}

}  // namespace radmesh
