// PolygonFan: area-centroid fan centres and the barycentric interpolation in fan triangles.
#include "surface/polygon_fan.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/sampling.h"

namespace radmesh {
namespace {

/// Convex blend of t's corner values with weights w (negative ones clamped to 0).
Rgb blend(std::array<double, 3> w, const FanTriangle& t) {
  for (double& x : w) x = std::max(x, 0.0);
  const double sum = w[0] + w[1] + w[2];
  if (!(sum > 0)) return t.radiosity[0];
  return (t.radiosity[0] * w[0] + t.radiosity[1] * w[1] + t.radiosity[2] * w[2]) * (1.0 / sum);
}

/// The fan centre's value: FanCentreWeights' plane through the corner values, at the centre.
/// Clamped per channel to the corner values' range, so a curved field cannot overshoot.
Rgb centreValue(const ExportMesh& mesh, const std::uint32_t* corner, std::size_t n, const Vec3& normal, const Vec3& centre) {
  const FanCentreWeights weight =
      fanCentreWeights(n, [&](std::size_t i) -> const Vec3& { return mesh.positions[corner[i]]; }, normal, centre);
  Rgb value, low = mesh.vertexRadiosity[corner[0]], high = low;
  for (std::size_t i = 0; i < n; ++i) {
    const Rgb& v = mesh.vertexRadiosity[corner[i]];
    value += v * weight(mesh.positions[corner[i]]);
    low = {std::min(low.r, v.r), std::min(low.g, v.g), std::min(low.b, v.b)};
    high = {std::max(high.r, v.r), std::max(high.g, v.g), std::max(high.b, v.b)};
  }
  return {std::clamp(value.r, low.r, high.r), std::clamp(value.g, low.g, high.g), std::clamp(value.b, low.b, high.b)};
}

}  // namespace

PolygonFan fanOf(const ExportMesh& mesh, std::size_t face) {
  const std::uint32_t* corner = mesh.faceVertices.data() + mesh.faceStart[face];
  const std::size_t n = mesh.faceStart[face + 1] - mesh.faceStart[face];
  // Area centroid: fan the polygon from corner 0 and weight each triangle's centroid by its
  // signed area along the Newell normal. Collinear T-vertices give zero-area terms, which is
  // right: the centre must not drift towards a side that happens to carry many T-vertices.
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
  PolygonFan fan;
  fan.centre = vertexMean;
  fan.centreRadiosity = radiositySum * (1.0 / static_cast<double>(n));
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
    if (areaSum > 0) fan.centre = weighted / areaSum;
    fan.centreRadiosity = centreValue(mesh, corner, n, normal, fan.centre);
  }
  return fan;
}

std::vector<PolygonFan> fansOf(const ExportMesh& mesh) {
  std::vector<PolygonFan> fans;
  fans.reserve(mesh.faceCount());
  for (std::size_t f = 0; f < mesh.faceCount(); ++f) fans.push_back(fanOf(mesh, f));
  return fans;
}

FanTriangle fanTriangle(const ExportMesh& mesh, std::size_t face, const PolygonFan& fan, std::size_t k) {
  const std::uint32_t* corner = mesh.faceVertices.data() + mesh.faceStart[face];
  const std::size_t n = mesh.faceStart[face + 1] - mesh.faceStart[face];
  FanTriangle t;
  if (n == 3) {
    for (std::size_t i = 0; i < 3; ++i) {
      t.position[i] = mesh.positions[corner[i]];
      t.radiosity[i] = mesh.vertexRadiosity[corner[i]];
    }
    return t;
  }
  const std::uint32_t a = corner[k], b = corner[(k + 1) % n];
  t.position = {fan.centre, mesh.positions[a], mesh.positions[b]};
  t.radiosity = {fan.centreRadiosity, mesh.vertexRadiosity[a], mesh.vertexRadiosity[b]};
  return t;
}

bool fanWeights(const FanTriangle& t, const Vec3& p, const Vec3& normal, std::array<double, 3>& w) {
  const Vec3 &a = t.position[0], &b = t.position[1], &c = t.position[2];
  const double total = (b - a).cross(c - a).dot(normal);
  if (!(std::abs(total) > 0)) return false;
  w[0] = (b - p).cross(c - p).dot(normal) / total;
  w[1] = (c - p).cross(a - p).dot(normal) / total;
  w[2] = 1.0 - w[0] - w[1];
  return true;
}

Rgb interpolate(const FanTriangle& t, const Vec3& p, const Vec3& normal) {
  std::array<double, 3> w{};
  if (!fanWeights(t, p, normal, w)) return t.radiosity[0];
  return blend(w, t);
}

Rgb fanMean(const ExportMesh& mesh, std::size_t face, const PolygonFan& fan) {
  const std::size_t triangles = fanTriangleCount(mesh.faceStart[face + 1] - mesh.faceStart[face]);
  Rgb weighted;
  double area = 0;
  for (std::size_t k = 0; k < triangles; ++k) {
    const FanTriangle t = fanTriangle(mesh, face, fan, k);
    const double a = 0.5 * (t.position[1] - t.position[0]).cross(t.position[2] - t.position[0]).norm();
    weighted += (t.radiosity[0] + t.radiosity[1] + t.radiosity[2]) * (a / 3);
    area += a;
  }
  if (area > 0) return weighted * (1.0 / area);
  Rgb sum;
  const std::size_t n = mesh.faceStart[face + 1] - mesh.faceStart[face];
  for (std::size_t k = 0; k < n; ++k) sum += mesh.vertexRadiosity[mesh.faceVertices[mesh.faceStart[face] + k]];
  return sum * (1.0 / static_cast<double>(n));
}

Rgb fanRadiosity(const ExportMesh& mesh, std::size_t face, const PolygonFan& fan, const Vec3& p, const Vec3& normal) {
  const std::size_t triangles = fanTriangleCount(mesh.faceStart[face + 1] - mesh.faceStart[face]);
  double bestMin = -std::numeric_limits<double>::max();
  FanTriangle best = fanTriangle(mesh, face, fan, 0);
  std::array<double, 3> bestWeights{1, 0, 0};
  bool found = false;
  for (std::size_t k = 0; k < triangles; ++k) {
    const FanTriangle t = fanTriangle(mesh, face, fan, k);
    std::array<double, 3> w{};
    if (!fanWeights(t, p, normal, w)) continue;
    const double smallest = std::min({w[0], w[1], w[2]});
    if (smallest > bestMin) bestMin = smallest, best = t, bestWeights = w, found = true;
  }
  return found ? blend(bestWeights, best) : best.radiosity[0];
}

}  // namespace radmesh
