// patchesInsideSolids(): a fixed fan of closest-hit rays from each candidate's centroid.
#include "visibility/inside_solids.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace radmesh {

std::vector<std::uint32_t> patchesInsideSolids(const Scene& scene, const Visibility& visibility,
                                               std::span<const std::uint32_t> candidates) {
  std::vector<std::uint32_t> inside;
  for (std::uint32_t p : candidates) {
    const Patch& patch = scene.patches[p];
    Vec3 centroid = Vec3::Zero();
    for (int k = 0; k < patch.cornerCount; ++k) centroid += scene.corner(patch, k);
    centroid /= patch.cornerCount;
    const Vec3& n = patch.normal;
    const Vec3 t = (std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(n).normalized();
    const Vec3 b = n.cross(t);
    auto meetsBack = [&](double polarDegrees, double azimuth) {
      const double polar = polarDegrees * std::numbers::pi / 180;
      const Vec3 d = std::cos(polar) * n + std::sin(polar) * (std::cos(azimuth) * t + std::sin(azimuth) * b);
      const SurfaceHit hit = visibility.closestHit(centroid, n, d.normalized());
      return hit.valid() && !hit.frontFacing;
    };
    bool enclosed = meetsBack(0, 0);
    for (int k = 0; enclosed && k < 6; ++k) enclosed = meetsBack(40, 2 * std::numbers::pi * k / 6);
    for (int k = 0; enclosed && k < 8; ++k) enclosed = meetsBack(75, 2 * std::numbers::pi * (k + 0.5) / 8);
    if (enclosed) inside.push_back(p);
  }
  std::sort(inside.begin(), inside.end());
  return inside;
}

}  // namespace radmesh
