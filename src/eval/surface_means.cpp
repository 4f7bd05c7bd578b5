// Planar surfaces of a scene and their mean radiosity in a solution and in a reference.
#include "eval/surface_means.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <unordered_map>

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
  // Normals within 1° differ by at most 2 sin(0.5°) in every component, offsets by at most
  // offsetTolerance: a patch's matching surfaces lie in its (normal, offset) cell or the 80
  // around it. Each surface is filed under its first patch's cell, and a patch takes the
  // first-made of the matching ones, as a scan over all surfaces in order would: O(patches),
  // where that scan was O(patches × surfaces), hours for a tessellated model.
  const double normalCell = 2 * std::sin(0.5 * M_PI / 180) * (1 + 1e-9);
  using Cell = std::array<std::int64_t, 5>;
  struct CellHash {
    std::size_t operator()(const Cell& c) const {
      std::uint64_t h = 1469598103934665603ull;
      for (std::int64_t x : c) h = (h ^ static_cast<std::uint64_t>(x)) * 1099511628211ull;
      return static_cast<std::size_t>(h);
    }
  };
  const auto cellOf = [&](std::uint32_t material, const Vec3& n, double offset) {
    return Cell{static_cast<std::int64_t>(material), static_cast<std::int64_t>(std::floor(n.x() / normalCell)),
                static_cast<std::int64_t>(std::floor(n.y() / normalCell)),
                static_cast<std::int64_t>(std::floor(n.z() / normalCell)),
                static_cast<std::int64_t>(std::floor(offset / std::max(offsetTolerance, 1e-300)))};
  };
  std::unordered_map<Cell, std::vector<std::size_t>, CellHash> byCell;
  std::vector<PlanarSurface> surfaces;
  std::vector<double> offsets;
  for (std::uint32_t p = 0; p < scene.patches.size(); ++p) {
    const Patch& patch = scene.patches[p];
    const double offset = patch.normal.dot(scene.corner(patch, 0));
    const Cell home = cellOf(patch.material, patch.normal, offset);
    std::size_t s = surfaces.size();
    Cell c = home;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz)
          for (int dw = -1; dw <= 1; ++dw) {
            c[1] = home[1] + dx, c[2] = home[2] + dy, c[3] = home[3] + dz, c[4] = home[4] + dw;
            const auto it = byCell.find(c);
            if (it == byCell.end()) continue;
            for (std::size_t t : it->second)
              if (t < s && surfaces[t].normal.dot(patch.normal) >= cosTolerance &&
                  std::abs(offsets[t] - offset) <= offsetTolerance)
                s = t;
          }
    if (s == surfaces.size()) {
      PlanarSurface surface;
      surface.material = patch.material;
      surface.normal = patch.normal;
      char plane[32];
      std::snprintf(plane, sizeof plane, "%.6g", offset);
      surface.name = scene.materials[patch.material].name + " " + axisName(patch.normal) + " " + plane;
      surfaces.push_back(std::move(surface));
      offsets.push_back(offset);
      byCell[home].push_back(s);
    }
    surfaces[s].patches.push_back(p);
    surfaces[s].area += patch.area;
  }
  // Two different planes can print alike (same material, axis and rounded offset): number them.
  std::unordered_map<std::string, int> seen;
  for (PlanarSurface& surface : surfaces) {
    const int before = seen[surface.name]++;
    if (before > 0) surface.name += " #" + std::to_string(before + 1);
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
    m.emitter = scene.materials[surfaces[s].material].isEmitter();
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
