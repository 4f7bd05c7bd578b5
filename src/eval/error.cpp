// Mesh-versus-reference error metrics.
#include "eval/error.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

namespace radmesh {

namespace {

Vec3 toVec3(const SurfaceMesh::Point& p) { return {p[0], p[1], p[2]}; }

/// Accumulates the weighted sums behind ErrorMetrics.
struct Accumulator {
  double error[4] = {0, 0, 0, 0};  // luminance, r, g, b
  double norm[4] = {0, 0, 0, 0};
  std::vector<std::pair<double, double>> relative;  // (relative luminance error, weight)

  void add(const Rgb& mesh, const Rgb& ref, double w) {
    const double m[4] = {mesh.luminance(), mesh.r, mesh.g, mesh.b};
    const double r[4] = {ref.luminance(), ref.r, ref.g, ref.b};
    for (int c = 0; c < 4; ++c) {
      error[c] += w * (m[c] - r[c]) * (m[c] - r[c]);
      norm[c] += w * r[c] * r[c];
    }
    relative.emplace_back(std::abs(m[0] - r[0]), w);
  }

  ErrorMetrics finish(double meanLuminance) {
    ErrorMetrics out;
    auto ratio = [](double e, double n) { return n > 0 ? std::sqrt(e / n) : 0.0; };
    out.relativeL2Luminance = ratio(error[0], norm[0]);
    for (int c = 0; c < 3; ++c) out.relativeL2[c] = ratio(error[c + 1], norm[c + 1]);
    // Weighted 95th percentile of |ΔL| relative to the scene's mean luminance (relative to the
    // probe's own value would explode in deep shadow, where any error is "infinite").
    std::sort(relative.begin(), relative.end());
    const double total = std::accumulate(relative.begin(), relative.end(), 0.0, [](double s, const auto& x) { return s + x.second; });
    double seen = 0;
    for (const auto& [value, weight] : relative) {
      seen += weight;
      if (seen >= 0.95 * total) {
        out.percentile95 = meanLuminance > 0 ? value / meanLuminance : 0;
        break;
      }
    }
    return out;
  }
};

}  // namespace

Rgb gouraudRadiosity(const RadiosityMesh& mesh, std::span<const Rgb> vertexRadiosity, ElementId leaf, const Vec3& p) {
  const SurfaceMesh& surface = mesh.surface();
  const auto face = mesh.face(leaf);
  std::vector<Vec3> corners;
  std::vector<Rgb> values;
  for (auto v : surface.fv_range(face)) {
    corners.push_back(toVec3(surface.point(v)));
    values.push_back(vertexRadiosity[v.idx()]);
  }
  const std::size_t n = corners.size();
  if (n == 3) {
    // Plain barycentric interpolation.
    const Vec3& nrm = mesh.normal(leaf);
    const double total = (corners[1] - corners[0]).cross(corners[2] - corners[0]).dot(nrm);
    const double w0 = (corners[1] - p).cross(corners[2] - p).dot(nrm) / total;
    const double w1 = (corners[2] - p).cross(corners[0] - p).dot(nrm) / total;
    return values[0] * w0 + values[1] * w1 + values[2] * (1 - w0 - w1);
  }
  Vec3 centre = Vec3::Zero();
  Rgb centreValue;
  for (std::size_t k = 0; k < n; ++k) {
    centre += corners[k];
    centreValue += values[k];
  }
  centre /= static_cast<double>(n);
  centreValue *= 1.0 / static_cast<double>(n);
  // The fan triangle containing p: the one whose smallest barycentric weight is largest
  // (exactly the containing one for p inside; the nearest for p on an edge or rounding off).
  const Vec3& nrm = mesh.normal(leaf);
  double best = -1e300;
  Rgb result = centreValue;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3& a = corners[k];
    const Vec3& b = corners[(k + 1) % n];
    const double total = (a - centre).cross(b - centre).dot(nrm);
    if (!(std::abs(total) > 0)) continue;
    const double wa = (b - p).cross(centre - p).dot(nrm) / total;
    const double wb = (centre - p).cross(a - p).dot(nrm) / total;
    const double wc = 1 - wa - wb;
    const double worst = std::min({wa, wb, wc});
    if (worst > best) {
      best = worst;
      result = values[k] * wa + values[(k + 1) % n] * wb + centreValue * wc;
    }
  }
  return result;
}

MeshError meshError(const RadiosityMesh& mesh, const ExportMesh& exported, const Reference& reference) {
  Accumulator flat, gouraud;
  double noise = 0, norm = 0, weightedLuminance = 0, totalWeight = 0;
  for (std::size_t k = 0; k < reference.probes.size(); ++k) {
    const Probe& probe = reference.probes[k];
    // Emitters are left out: their emission is known exactly and, being far brighter, it would
    // dominate the norm and hide the error of the lighting itself.
    if (mesh.material(mesh.topElement(probe.patch)).isEmitter()) continue;
    const ElementId leaf = mesh.leafContaining(mesh.topElement(probe.patch), probe.point);
    const Rgb& ref = reference.radiosity[k];
    flat.add(mesh.faceRadiosity(mesh.face(leaf)), ref, probe.area);
    gouraud.add(gouraudRadiosity(mesh, exported.vertexRadiosity, leaf, probe.point), ref, probe.area);
    const double se = reference.standardError[k].luminance();
    noise += probe.area * se * se;
    norm += probe.area * ref.luminance() * ref.luminance();
    weightedLuminance += probe.area * ref.luminance();
    totalWeight += probe.area;
  }
  const double meanLuminance = totalWeight > 0 ? weightedLuminance / totalWeight : 0;
  MeshError out;
  out.flat = flat.finish(meanLuminance);
  out.gouraud = gouraud.finish(meanLuminance);
  out.referenceNoise = norm > 0 ? std::sqrt(noise / norm) : 0;
  return out;
}

}  // namespace radmesh
