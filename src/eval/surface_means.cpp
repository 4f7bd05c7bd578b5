// Planar surfaces of a scene and their mean radiosity in a solution and in a reference.
#include "eval/surface_means.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace radmesh {
namespace {

/// "+x", "-y", ... for the axis the normal points along most.
std::string axisName(const Vec3& n) {
  int axis = 0;
  for (int k = 1; k < 3; ++k)
    if (std::abs(n[k]) > std::abs(n[axis])) axis = k;
  return std::string(n[axis] >= 0 ? "+" : "-") + "xyz"[axis];
}

/// Rec. 709 weights, for the luminance of a standard error per channel.
double luminanceStandardError(const Rgb& variance) {
  return std::sqrt(0.2126 * 0.2126 * variance.r + 0.7152 * 0.7152 * variance.g + 0.0722 * 0.0722 * variance.b);
}

}  // namespace

std::vector<PlanarSurface> planarSurfaces(const Scene& scene) {
  Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
  for (const Vec3& p : scene.positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double offsetTolerance = 1e-3 * (scene.positions.empty() ? 1.0 : (hi - lo).norm());
  const double cosTolerance = std::cos(M_PI / 180);
  std::vector<PlanarSurface> surfaces;
  std::vector<double> offsets;
  for (std::uint32_t p = 0; p < scene.patches.size(); ++p) {
    const Patch& patch = scene.patches[p];
    const double offset = patch.normal.dot(scene.corner(patch, 0));
    std::size_t s = 0;
    for (; s < surfaces.size(); ++s)
      if (surfaces[s].material == patch.material && surfaces[s].normal.dot(patch.normal) >= cosTolerance &&
          std::abs(offsets[s] - offset) <= offsetTolerance)
        break;
    if (s == surfaces.size()) {
      PlanarSurface surface;
      surface.material = patch.material;
      surface.normal = patch.normal;
      char plane[32];
      std::snprintf(plane, sizeof plane, "%.6g", offset);
      surface.name = scene.materials[patch.material].name + " " + axisName(patch.normal) + " " + plane;
      surfaces.push_back(std::move(surface));
      offsets.push_back(offset);
    }
    surfaces[s].patches.push_back(p);
    surfaces[s].area += patch.area;
  }
  // Two different planes can print alike (same material, axis and rounded offset): number them.
  for (std::size_t s = 0; s < surfaces.size(); ++s) {
    int seen = 0;
    for (std::size_t t = 0; t < s; ++t) seen += surfaces[t].name == surfaces[s].name;
    if (seen > 0) surfaces[s].name += " #" + std::to_string(seen + 1);
  }
  return surfaces;
}

std::vector<SurfaceMean> surfaceMeans(const RadiosityMesh& mesh, const Reference& reference,
                                      std::span<const Rgb> displayedAtProbes) {
  const bool withDisplayed = !displayedAtProbes.empty();
  if (withDisplayed && displayedAtProbes.size() != reference.probes.size())
    throw std::invalid_argument("surfaceMeans: " + std::to_string(displayedAtProbes.size()) + " displayed values for " +
                                std::to_string(reference.probes.size()) + " probes");
  const Scene& scene = mesh.scene();
  const std::vector<PlanarSurface> surfaces = planarSurfaces(scene);
  std::vector<std::size_t> surfaceOfPatch(scene.patches.size());
  for (std::size_t s = 0; s < surfaces.size(); ++s)
    for (const std::uint32_t p : surfaces[s].patches) surfaceOfPatch[p] = s;
  const std::size_t n = surfaces.size();
  std::vector<Rgb> solution(n), referenceSum(n), variance(n), displayedSum(n);
  std::vector<double> solutionArea(n, 0.0), probeArea(n, 0.0);
  std::vector<std::size_t> probes(n, 0);
  for (const ElementId e : mesh.leaves()) {
    const std::size_t s = surfaceOfPatch[mesh.patch(e)];
    solution[s] += mesh.faceRadiosity(mesh.face(e)) * mesh.area(e);
    solutionArea[s] += mesh.area(e);
  }
  for (std::size_t k = 0; k < reference.probes.size(); ++k) {
    const Probe& probe = reference.probes[k];
    const std::size_t s = surfaceOfPatch.at(probe.patch);
    referenceSum[s] += reference.radiosity[k] * probe.area;
    if (withDisplayed) displayedSum[s] += displayedAtProbes[k] * probe.area;
    const Rgb& se = reference.standardError[k];
    variance[s] += Rgb{se.r * se.r, se.g * se.g, se.b * se.b} * (probe.area * probe.area);
    probeArea[s] += probe.area;
    ++probes[s];
  }
  std::vector<SurfaceMean> out;
  for (std::size_t s = 0; s < n; ++s) {
    if (probes[s] == 0 || probeArea[s] <= 0 || solutionArea[s] <= 0) continue;
    SurfaceMean m;
    m.name = surfaces[s].name;
    m.area = surfaces[s].area;
    m.probes = probes[s];
    m.solution = solution[s] * (1.0 / solutionArea[s]);
    m.reference = referenceSum[s] * (1.0 / probeArea[s]);
    const Rgb v = variance[s] * (1.0 / (probeArea[s] * probeArea[s]));
    m.referenceStandardError = {std::sqrt(v.r), std::sqrt(v.g), std::sqrt(v.b)};
    const double ls = m.solution.luminance(), lr = m.reference.luminance(), se = luminanceStandardError(v);
    m.referenceLuminanceStandardError = se;
    m.relativeDifference = lr > 0 ? (ls - lr) / lr : 0.0;
    m.standardErrors = se > 0 ? std::abs(ls - lr) / se : 0.0;
    if (withDisplayed) {
      m.displayed = displayedSum[s] * (1.0 / probeArea[s]);
      m.displayedRelativeDifference = lr > 0 ? (m.displayed->luminance() - lr) / lr : 0.0;
    }
    out.push_back(std::move(m));
  }
  return out;
}

}  // namespace radmesh
