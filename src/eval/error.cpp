// Mesh-versus-reference error metrics.
#include "eval/error.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <utility>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/random.h"
#include "surface/polygon_fan.h"

namespace radmesh {

namespace {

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
    const double total =
        std::accumulate(relative.begin(), relative.end(), 0.0, [](double s, const auto& x) { return s + x.second; });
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

Rgb gouraudRadiosity(const RadiosityMesh& mesh, const ExportMesh& exported, ElementId leaf, const Vec3& p) {
  const auto face = static_cast<std::size_t>(mesh.face(leaf).idx());
  return fanRadiosity(exported, face, fanOf(exported, face), p, mesh.normal(leaf));
}

namespace {

/// Distance from p to segment [a, b].
double pointSegmentDistance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

/// Distance from p to the convex planar polygon of patch q.
double pointPatchDistance(const Scene& scene, const Patch& q, const Vec3& p) {
  bool inside = true;
  double edge = 1e300;
  for (int k = 0; k < q.cornerCount; ++k) {
    const Vec3& a = scene.corner(q, k);
    const Vec3& b = scene.corner(q, (k + 1) % q.cornerCount);
    if ((b - a).cross(p - a).dot(q.normal) < 0) inside = false;
    edge = std::min(edge, pointSegmentDistance(p, a, b));
  }
  return inside ? std::abs(q.normal.dot(p - scene.corner(q, 0))) : edge;
}

Vec3 patchCentroid(const Scene& scene, const Patch& q) {
  Vec3 c = Vec3::Zero();
  for (int k = 0; k < q.cornerCount; ++k) c += scene.corner(q, k);
  return c / q.cornerCount;
}

/// Axis-aligned boxes binned into a uniform grid of cubic cells (sorted (cell, item) pairs),
/// so that the items whose box may hold a point are one cell's, not all of them. Why: the crease
/// search and the edge bands compared every patch edge with every patch and every probe with
/// every crease, O(E·P): 0.7 s of a 2 s refine of a 4 326-patch model, hours at 100 000.
class BoxGrid {
 public:
  /// Cells of side `cell` from `origin` (every box added must lie above it); at most 2^20
  /// cells along an axis.
  BoxGrid(const Vec3& origin, double cell) : origin_(origin), cell_(cell) {}
  void add(std::uint32_t item, const Vec3& lo, const Vec3& hi) {
    const std::array<std::uint64_t, 3> a = index(lo), b = index(hi);
    if ((b[0] - a[0] + 1) * (b[1] - a[1] + 1) * (b[2] - a[2] + 1) > kMostCellsPerItem) {
      everywhere_.push_back(item);  // a large tilted patch: every query looks at it
      return;
    }
    for (std::uint64_t x = a[0]; x <= b[0]; ++x)
      for (std::uint64_t y = a[1]; y <= b[1]; ++y)
        for (std::uint64_t z = a[2]; z <= b[2]; ++z) entries_.emplace_back(key({x, y, z}), item);
  }
  /// Call once after the last add().
  void finish() { std::sort(entries_.begin(), entries_.end()); }
  /// Calls visit(item) for the items whose box overlaps p's cell (each once, in no particular
  /// order) until it returns true.
  template <class Visit>
  void forEachAt(const Vec3& p, Visit&& visit) const {
    const std::uint64_t k = key(index(p));
    auto it = std::lower_bound(entries_.begin(), entries_.end(), std::pair<std::uint64_t, std::uint32_t>(k, 0));
    for (; it != entries_.end() && it->first == k; ++it)
      if (visit(it->second)) return;
    for (std::uint32_t item : everywhere_)
      if (visit(item)) return;
  }

 private:
  static constexpr std::uint64_t kMaxIndex = (1u << 20) - 1;
  /// A box over more cells than this is kept apart (a patch tilted across the whole scene would
  /// fill up to 66³ cells), so the grid's memory stays O(items × this).
  static constexpr std::uint64_t kMostCellsPerItem = 4096;
  std::array<std::uint64_t, 3> index(const Vec3& p) const {
    std::array<std::uint64_t, 3> out{};
    for (int c = 0; c < 3; ++c) {
      const double i = std::floor((p[c] - origin_[c]) / cell_);
      out[c] = static_cast<std::uint64_t>(std::clamp(i, 0.0, static_cast<double>(kMaxIndex)));
    }
    return out;
  }
  static std::uint64_t key(const std::array<std::uint64_t, 3>& i) { return (i[0] << 42) | (i[1] << 21) | i[2]; }
  Vec3 origin_;
  double cell_;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> entries_;
  std::vector<std::uint32_t> everywhere_;
};

/// The scene's bounding box.
std::pair<Vec3, Vec3> sceneBounds(const Scene& scene) {
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const Vec3& p : scene.positions) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  return {lo, hi};
}

/// A grid for boxes grown by `reach` in the scene: cells no smaller than reach nor than 1/64
/// of the scene's diagonal, so a box covers at most about 66 cells along an axis.
BoxGrid sceneGrid(const Scene& scene, double reach) {
  const auto [lo, hi] = sceneBounds(scene);
  const double cell = std::max({reach, (hi - lo).norm() / 64, 1e-300});
  return BoxGrid(lo - Vec3::Constant(reach + cell), cell);
}

/// Patch edges along which another, non-coplanar patch meets this one concavely: the edge
/// lies (within d) on the other patch, this patch rises into the other's lit side and the
/// other reaches into this one's lit side.
std::vector<std::pair<Vec3, Vec3>> creaseEdges(const Scene& scene, double d) {
  // Patches meeting at less than ~10° are one surface (e.g. the Cornell red wall, non-planar
  // by 3 mm, written as two triangles), not a crease.
  const double coplanarCosine = std::cos(10.0 * 3.14159265358979323846 / 180.0);
  std::vector<std::pair<Vec3, Vec3>> out;
  if (scene.patches.empty()) return out;
  // A patch within d of an edge's midpoint has its box, grown by d, around that midpoint.
  BoxGrid near = sceneGrid(scene, d);
  for (std::size_t ib = 0; ib < scene.patches.size(); ++ib) {
    const Patch& b = scene.patches[ib];
    Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
    for (int j = 0; j < b.cornerCount; ++j) lo = lo.cwiseMin(scene.corner(b, j)), hi = hi.cwiseMax(scene.corner(b, j));
    near.add(static_cast<std::uint32_t>(ib), lo - Vec3::Constant(d), hi + Vec3::Constant(d));
  }
  near.finish();
  for (std::size_t ia = 0; ia < scene.patches.size(); ++ia) {
    const Patch& a = scene.patches[ia];
    const Vec3 ca = patchCentroid(scene, a);
    for (int k = 0; k < a.cornerCount; ++k) {
      const Vec3& e0 = scene.corner(a, k);
      const Vec3& e1 = scene.corner(a, (k + 1) % a.cornerCount);
      const Vec3 mid = 0.5 * (e0 + e1);
      const Vec3 along = (e1 - e0).normalized();
      Vec3 inward = ca - mid;
      inward -= inward.dot(along) * along;
      if (!(inward.norm() > 0)) continue;
      inward.normalize();
      near.forEachAt(mid, [&](std::uint32_t ib) {
        if (ib == ia) return false;
        const Patch& b = scene.patches[ib];
        if (std::abs(a.normal.dot(b.normal)) > coplanarCosine) return false;
        if (b.normal.dot(inward) <= 0.1) return false;  // a does not rise into b's lit side
        double reach = -1e300;
        for (int j = 0; j < b.cornerCount; ++j) reach = std::max(reach, a.normal.dot(scene.corner(b, j) - mid));
        if (reach <= 1e-3 * d) return false;  // b is not on a's lit side
        if (pointPatchDistance(scene, b, e0) > d || pointPatchDistance(scene, b, e1) > d || pointPatchDistance(scene, b, mid) > d)
          return false;
        out.emplace_back(e0, e1);
        return true;
      });
    }
  }
  return out;
}

/// The metrics over the probes, with evaluate(k) giving probe k's (flat, Gouraud) radiosity.
template <class Evaluate>
MeshError accumulateErrors(const RadiosityMesh& mesh, const Reference& reference, const ProbeRegions* regions,
                           Evaluate&& evaluate) {
  Accumulator flat, gouraud;
  const std::size_t regionCount = regions ? regions->names.size() : 0;
  std::vector<Accumulator> regionFlat(regionCount), regionGouraud(regionCount);
  std::vector<std::size_t> regionProbes(regionCount, 0);
  std::vector<double> regionArea(regionCount, 0.0), regionNoise(regionCount, 0.0), regionNorm(regionCount, 0.0);
  double noise = 0, norm = 0, weightedLuminance = 0, totalWeight = 0;
  MeshError out;
  out.gouraudAtProbes.resize(reference.probes.size());
  for (std::size_t k = 0; k < reference.probes.size(); ++k) {
    const Probe& probe = reference.probes[k];
    const auto [flatValue, gouraudValue] = evaluate(k);
    out.gouraudAtProbes[k] = gouraudValue;
    // Emitters are left out: their emission is known exactly and, being far brighter, it would
    // dominate the norm and hide the error of the lighting itself.
    if (mesh.material(mesh.topElement(probe.patch)).isEmitter()) continue;
    const Rgb& ref = reference.radiosity[k];
    const double se = reference.standardError[k].luminance();
    flat.add(flatValue, ref, probe.area);
    gouraud.add(gouraudValue, ref, probe.area);
    for (std::size_t r = 0; r < regionCount; ++r) {
      if (!(regions->mask[k] & (1u << r))) continue;
      regionFlat[r].add(flatValue, ref, probe.area);
      regionGouraud[r].add(gouraudValue, ref, probe.area);
      ++regionProbes[r];
      regionArea[r] += probe.area;
      regionNoise[r] += probe.area * se * se;
      regionNorm[r] += probe.area * ref.luminance() * ref.luminance();
    }
    noise += probe.area * se * se;
    norm += probe.area * ref.luminance() * ref.luminance();
    weightedLuminance += probe.area * ref.luminance();
    totalWeight += probe.area;
  }
  const double meanLuminance = totalWeight > 0 ? weightedLuminance / totalWeight : 0;
  out.flat = flat.finish(meanLuminance);
  out.gouraud = gouraud.finish(meanLuminance);
  out.referenceNoise = norm > 0 ? std::sqrt(noise / norm) : 0;
  for (std::size_t r = 0; r < regionCount; ++r) {
    RegionError& e = out.regions[regions->names[r]];
    e.flat = regionFlat[r].finish(meanLuminance);
    e.gouraud = regionGouraud[r].finish(meanLuminance);
    e.probes = regionProbes[r];
    e.area = regionArea[r];
    e.referenceNoise = regionNorm[r] > 0 ? std::sqrt(regionNoise[r] / regionNorm[r]) : 0;
  }
  return out;
}

MeshError meshErrorImpl(const RadiosityMesh& mesh, const ExportMesh& exported, const Reference& reference,
                        const ProbeRegions* regions) {
  if (exported.faceCount() != mesh.surface().n_faces())
    throw std::invalid_argument("meshError: the export has " + std::to_string(exported.faceCount()) + " faces, the mesh " +
                                std::to_string(mesh.surface().n_faces()) + " (pass RadiosityMesh::toExportMesh())");
  // Every leaf's fan once: the probes of one leaf share it.
  const std::vector<PolygonFan> fans = fansOf(exported);
  return accumulateErrors(mesh, reference, regions, [&](std::size_t k) {
    const Probe& probe = reference.probes[k];
    const ElementId leaf = mesh.leafContaining(mesh.topElement(probe.patch), probe.point);
    const auto face = static_cast<std::size_t>(mesh.face(leaf).idx());
    return std::pair<Rgb, Rgb>(mesh.faceRadiosity(mesh.face(leaf)),
                               fanRadiosity(exported, face, fans[face], probe.point, mesh.normal(leaf)));
  });
}

}  // namespace

std::vector<double> emitterVisibleFraction(const Scene& scene, const Visibility& visibility, std::span<const Probe> probes,
                                           int samples, std::uint64_t seed) {
  // The fixed sample set: emitters chosen by area through a stratified CDF, a uniform point
  // on the chosen one (a triangle, or a quad as two triangles split along corner 0-2).
  struct Sample {
    Vec3 point, normal;
    std::uint32_t patch;
  };
  std::vector<std::uint32_t> emitters;
  std::vector<double> cdf;
  double total = 0;
  for (std::uint32_t p = 0; p < scene.patches.size(); ++p) {
    if (!scene.materials[scene.patches[p].material].isEmitter()) continue;
    emitters.push_back(p);
    total += scene.patches[p].area;
    cdf.push_back(total);
  }
  std::vector<Sample> points;
  if (total > 0) {
    for (int s = 0; s < samples; ++s) {
      RandomStream rng(seed, 0x656D6974ull, static_cast<std::uint64_t>(s));
      const double u = (s + rng.uniform()) / samples * total;
      const std::size_t e = std::min<std::size_t>(std::lower_bound(cdf.begin(), cdf.end(), u) - cdf.begin(), emitters.size() - 1);
      const Patch& q = scene.patches[emitters[e]];
      Vec3 a = scene.corner(q, 0), b = scene.corner(q, 1), c = scene.corner(q, 2);
      if (q.cornerCount == 4) {
        const double first = 0.5 * (b - a).cross(c - a).norm();
        if (rng.uniform() * q.area >= first) b = c, c = scene.corner(q, 3);
      }
      double u1 = rng.uniform(), u2 = rng.uniform();
      if (u1 + u2 > 1) u1 = 1 - u1, u2 = 1 - u2;
      points.push_back({a + u1 * (b - a) + u2 * (c - a), q.normal, emitters[e]});
    }
  }
  std::vector<double> fraction(probes.size(), 0.0);
  if (points.empty()) return fraction;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, probes.size(), 64), [&](const auto& range) {
    std::vector<Segment> segments;
    std::vector<std::uint8_t> visible;
    for (std::size_t k = range.begin(); k != range.end(); ++k) {
      const Probe& probe = probes[k];
      const Vec3& n = scene.patches[probe.patch].normal;
      segments.clear();
      for (const Sample& s : points) {
        if (s.patch == probe.patch) continue;
        const Vec3 d = s.point - probe.point;
        if (n.dot(d) > 0 && s.normal.dot(d) < 0) segments.push_back({probe.point, n, s.point, s.normal});
      }
      if (segments.empty()) continue;
      visible.assign(segments.size(), 0);
      visibility.visible(segments, visible);
      const double seen = std::accumulate(visible.begin(), visible.end(), 0.0);
      fraction[k] = seen / static_cast<double>(segments.size());
    }
  });
  return fraction;
}

ProbeRegions classifyProbes(const Scene& scene, const Visibility& visibility, std::span<const Probe> probes,
                            const RegionOptions& options) {
  ProbeRegions out;
  out.names = {"penumbra", "concave_edges", "open_lit_floor"};
  out.visibleFraction = emitterVisibleFraction(scene, visibility, probes, options.emitterSamples, options.seed);
  out.mask.assign(probes.size(), 0);
  const auto [lo, hi] = sceneBounds(scene);
  out.edgeBand = scene.positions.empty() ? 0 : options.edgeBandFraction * (hi - lo).norm();
  const auto creases = creaseEdges(scene, out.edgeBand);
  // A probe within the band of a crease lies in the crease's box grown by the band.
  BoxGrid bands = sceneGrid(scene, out.edgeBand);
  for (std::size_t c = 0; c < creases.size(); ++c) {
    const auto& [a, b] = creases[c];
    bands.add(static_cast<std::uint32_t>(c), a.cwiseMin(b) - Vec3::Constant(out.edgeBand),
              a.cwiseMax(b) + Vec3::Constant(out.edgeBand));
  }
  bands.finish();
  const Vec3 up = scene.cameras.empty() ? Vec3(Vec3::UnitY()) : Vec3(scene.cameras.front().up.normalized());
  for (std::size_t k = 0; k < probes.size(); ++k) {
    const double f = out.visibleFraction[k];
    if (f > options.penumbraLow && f < options.penumbraHigh) out.mask[k] |= 1u;
    bands.forEachAt(probes[k].point, [&](std::uint32_t c) {
      if (pointSegmentDistance(probes[k].point, creases[c].first, creases[c].second) > out.edgeBand) return false;
      out.mask[k] |= 2u;
      return true;
    });
    if (scene.patches[probes[k].patch].normal.dot(up) > options.floorCosine && f >= options.penumbraHigh) out.mask[k] |= 4u;
  }
  return out;
}

MeshError triangleMeshError(const RadiosityMesh& mesh, const ExportMesh& triangles,
                            std::span<const std::uint32_t> triangleSurface, std::span<const std::uint32_t> patchSurface,
                            const Reference& reference, const ProbeRegions& regions) {
  if (regions.mask.size() != reference.probes.size())
    throw std::invalid_argument("triangleMeshError: the region classification has " + std::to_string(regions.mask.size()) +
                                " probes, the reference " + std::to_string(reference.probes.size()));
  if (triangleSurface.size() != triangles.faceCount() || patchSurface.size() != mesh.patchCount())
    throw std::invalid_argument("triangleMeshError: " + std::to_string(triangleSurface.size()) + " surface ids for " +
                                std::to_string(triangles.faceCount()) + " triangles, " + std::to_string(patchSurface.size()) +
                                " for " + std::to_string(mesh.patchCount()) + " patches");
  // Each surface's triangles with their planes and boxes, once.
  struct Triangle {
    Vec3 a, b, c, normal, lo, hi;
    double normal2, grow;
  };
  std::vector<Triangle> tris(triangles.faceCount());
  std::uint32_t surfaces = 0;
  for (std::uint32_t s : triangleSurface) surfaces = std::max(surfaces, s + 1);
  for (std::uint32_t s : patchSurface) surfaces = std::max(surfaces, s + 1);
  std::vector<std::vector<std::uint32_t>> bySurface(surfaces);
  for (std::size_t t = 0; t < triangles.faceCount(); ++t) {
    if (triangles.faceStart[t + 1] - triangles.faceStart[t] != 3)
      throw std::invalid_argument("triangleMeshError: face " + std::to_string(t) + " is not a triangle");
    const std::uint32_t* v = triangles.faceVertices.data() + triangles.faceStart[t];
    Triangle& x = tris[t];
    x.a = triangles.positions[v[0]], x.b = triangles.positions[v[1]], x.c = triangles.positions[v[2]];
    x.normal = (x.b - x.a).cross(x.c - x.a);
    x.normal2 = x.normal.squaredNorm();
    x.lo = x.a.cwiseMin(x.b).cwiseMin(x.c), x.hi = x.a.cwiseMax(x.b).cwiseMax(x.c);
    x.grow = 1e-9 * (x.hi - x.lo).norm();
    bySurface[triangleSurface[t]].push_back(static_cast<std::uint32_t>(t));
  }
  // Probe values in parallel (each a pure function of its probe), accumulated in order.
  std::vector<std::pair<Rgb, Rgb>> values(reference.probes.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, reference.probes.size(), 64), [&](const auto& range) {
    for (std::size_t k = range.begin(); k != range.end(); ++k) {
      const Probe& probe = reference.probes[k];
      const Vec3& p = probe.point;
      // The triangle of the probe's surface that holds it: the largest smallest barycentric
      // coordinate (inside: >= 0; on a shared edge either side gives the same Gouraud value),
      // boxes first to skip the far ones.
      double best = -std::numeric_limits<double>::infinity();
      std::uint32_t bestTriangle = std::numeric_limits<std::uint32_t>::max();
      std::array<double, 3> bestWeights{};
      for (std::uint32_t t : bySurface[patchSurface[probe.patch]]) {
        const Triangle& x = tris[t];
        // Outside the box (grown by rounding) the margin is < 0: it cannot beat one >= 0.
        if (best >= 0 && ((p - x.lo).minCoeff() < -x.grow || (x.hi - p).minCoeff() < -x.grow)) continue;
        if (!(x.normal2 > 0)) continue;
        const std::array<double, 3> w{(x.b - p).cross(x.c - p).dot(x.normal) / x.normal2,
                                      (x.c - p).cross(x.a - p).dot(x.normal) / x.normal2,
                                      (x.a - p).cross(x.b - p).dot(x.normal) / x.normal2};
        const double margin = std::min({w[0], w[1], w[2]});
        if (margin > best) best = margin, bestTriangle = t, bestWeights = w;
      }
      if (bestTriangle == std::numeric_limits<std::uint32_t>::max()) continue;  // a surface without triangles: 0
      const std::uint32_t* v = triangles.faceVertices.data() + triangles.faceStart[bestTriangle];
      // Outside every triangle (rounding at the surface's rim): the nearest one's value, its
      // weights clamped to the triangle.
      std::array<double, 3> w = bestWeights;
      double sum = 0;
      for (double& x : w) sum += (x = std::max(x, 0.0));
      Rgb gouraud;
      for (int c = 0; c < 3; ++c) gouraud += triangles.vertexRadiosity[v[c]] * (w[c] / sum);
      values[k] = {triangles.faceRadiosity[bestTriangle], gouraud};
    }
  });
  return accumulateErrors(mesh, reference, &regions, [&](std::size_t k) { return values[k]; });
}

MeshError meshError(const RadiosityMesh& mesh, const ExportMesh& exported, const Reference& reference) {
  return meshErrorImpl(mesh, exported, reference, nullptr);
}

MeshError meshError(const RadiosityMesh& mesh, const ExportMesh& exported, const Reference& reference,
                    const ProbeRegions& regions) {
  if (regions.mask.size() != reference.probes.size())
    throw std::invalid_argument("meshError: the region classification has " + std::to_string(regions.mask.size()) +
                                " probes, the reference " + std::to_string(reference.probes.size()));
  return meshErrorImpl(mesh, exported, reference, &regions);
}

}  // namespace radmesh
