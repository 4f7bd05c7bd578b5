// Global-line estimate of the continuous and discrete visibility mutual information.
//
// Reading of the paper (sections 2.2, 3.1, whose formulas are garbled in the text we have): the
// visibility mutual informations are those of Feixas et al. 1999 ("ref. 5"):
//   Id = Σ_i Σ_j a_i F_ij log(F_ij / a_j),   a_i = A_i / A_T,
//   Ic = ∫_S ∫_S (1/A_T) F(x,y) log(A_T F(x,y)) dA_x dA_y,  F(x,y) = cosθx cosθy V(x,y) / (π r²),
// logs in base 2, and Δ = (Ic − Id) / Ic (section 2.2). The global-line estimator: the ends of
// uniformly distributed lines on patch i are uniform over i with cosine-distributed directions,
// so the far ends y of the segments leaving x ∈ i are distributed as F(x,y) dA_y (plus the
// remainder escaping an open scene). Hence, per leaf i with N_i lit-side segment ends,
//   F_ij ≈ N_ij / N_i   and   (1/A_i) ∫_i ∫_S F log(A_T F) ≈ (1/N_i) Σ_{segments from i} log(A_T F),
// and both MIs are the a_i-weighted sums over leaves (a_i exact). Within each leaf pair,
// Ic − Id is the Kullback-Leibler divergence of the kernel from the constant kernel, so Ic ≥ Id
// in the limit, with equality exactly when F is constant over every pair (the sphere).
#include "eval/discretisation.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/random.h"

namespace radmesh {

namespace {

constexpr double kPi = 3.14159265358979323846;

/// One segment of a global line: the leaves at its two lit-side ends, or one leaf and -1 when
/// that end's segment escapes the scene or meets a back side. Both ends are counted.
struct SegmentRecord {
  std::int32_t a = -1, b = -1;  ///< leaf indices; b = -1: a's end escapes the scene
  double logKernel = 0;         ///< log2(A_T F(x,y)) for a surface-to-surface segment
};

}  // namespace

DiscretisationEstimate estimateDiscretisation(const RadiosityMesh& mesh, const Visibility& visibility, std::uint64_t lines,
                                              std::uint64_t seed) {
  const Scene& scene = mesh.scene();
  DiscretisationEstimate out;
  out.lines = lines;
  if (scene.positions.empty() || lines == 0) return out;

  const std::vector<ElementId> leaves = mesh.leaves();
  std::vector<std::int32_t> indexOf(mesh.elementCount(), -1);
  for (std::size_t k = 0; k < leaves.size(); ++k) indexOf[leaves[k]] = static_cast<std::int32_t>(k);
  double totalArea = 0;
  for (ElementId e : leaves) totalArea += mesh.area(e);

  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const Vec3& p : scene.positions) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const Vec3 centre = 0.5 * (lo + hi);
  // Slightly larger than the bounding sphere so every line starts outside the scene.
  const double radius = 0.5 * (hi - lo).norm() * 1.01 + 1e-12;
  const std::size_t maxCrossings = 4 * scene.patches.size() + 16;  // guards against looping

  // Lines in fixed chunks; each chunk's records are merged in chunk order (determinism).
  constexpr std::uint64_t kChunk = 4096;
  const std::uint64_t chunks = (lines + kChunk - 1) / kChunk;
  std::vector<std::vector<SegmentRecord>> records(chunks);
  tbb::parallel_for(tbb::blocked_range<std::uint64_t>(0, chunks), [&](const auto& range) {
    struct Crossing {
      std::int32_t leaf;
      Vec3 point, normal;
    };
    std::vector<Crossing> crossings;
    for (std::uint64_t c = range.begin(); c != range.end(); ++c) {
      auto& mine = records[c];
      for (std::uint64_t line = c * kChunk; line < std::min(lines, (c + 1) * kChunk); ++line) {
        RandomStream rng(seed, 0x676C6F62ull, line);
        const double z = 1 - 2 * rng.uniform(), phi = 2 * kPi * rng.uniform();
        const double s = std::sqrt(std::max(0.0, 1 - z * z));
        const Vec3 w(s * std::cos(phi), s * std::sin(phi), z);
        const Vec3 u = (std::abs(w.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(w).normalized();
        const Vec3 v = w.cross(u);
        const double r = radius * std::sqrt(rng.uniform()), psi = 2 * kPi * rng.uniform();
        Vec3 origin = centre + r * (std::cos(psi) * u + std::sin(psi) * v) - radius * w;
        Vec3 originNormal = w;
        crossings.clear();
        for (std::size_t step = 0; step < maxCrossings; ++step) {
          const SurfaceHit hit = visibility.closestHit(origin, originNormal, w);
          if (!hit.valid()) break;
          const Vec3& n = scene.patches[hit.patch].normal;
          crossings.push_back({indexOf[mesh.leafContaining(mesh.topElement(hit.patch), hit.point)], hit.point, n});
          origin = hit.point;
          originNormal = n;
        }
        if (crossings.empty()) continue;
        // The line comes from infinity to the first crossing and leaves from the last one.
        if (crossings.front().normal.dot(w) < 0) mine.push_back({crossings.front().leaf, -1, 0});
        if (crossings.back().normal.dot(w) > 0) mine.push_back({crossings.back().leaf, -1, 0});
        for (std::size_t k = 0; k + 1 < crossings.size(); ++k) {
          const Crossing& x = crossings[k];
          const Crossing& y = crossings[k + 1];
          const Vec3 d = y.point - x.point;
          const double r2 = d.squaredNorm();
          const double cx = x.normal.dot(w), cy = -y.normal.dot(w);
          if (x.leaf < 0 || y.leaf < 0 || !(r2 > 0)) continue;
          // A segment carries light only between two lit sides facing it. A lit side facing
          // the back of a surface (e.g. the floor under a block) still counts the end, with
          // no partner, like an escape: every crossing of a leaf's lit side is one end, so
          // the ends stay uniform in area over the leaf (a_i ≈ N_i / N).
          if (cx > 0 && cy > 0) {
            mine.push_back({x.leaf, y.leaf, std::log2(totalArea * cx * cy / (kPi * r2))});
          } else if (cx > 0) {
            mine.push_back({x.leaf, -1, 0});
          } else if (cy > 0) {
            mine.push_back({y.leaf, -1, 0});
          }
        }
      }
    }
  });

  const std::size_t n = leaves.size();
  std::vector<double> ends(n, 0.0);
  // Ic is stratified by input patch, not by leaf, so it does not depend on the mesh (the
  // same lines give the same Ic for every refinement of a scene).
  const std::size_t patches = scene.patches.size();
  std::vector<double> patchEnds(patches, 0.0), patchLogSum(patches, 0.0);
  std::vector<double> partners(n, 0.0);  // K_i: distinct partner leaves, +1 for the environment
  std::vector<std::uint8_t> escapes(n, 0);
  std::vector<std::uint64_t> pairKeys;
  for (const auto& chunk : records) {
    for (const SegmentRecord& rec : chunk) {
      ends[rec.a] += 1;
      patchEnds[mesh.patch(leaves[rec.a])] += 1;
      if (rec.b < 0) {
        escapes[rec.a] = 1;
        continue;
      }
      ends[rec.b] += 1;
      patchEnds[mesh.patch(leaves[rec.b])] += 1;
      patchLogSum[mesh.patch(leaves[rec.a])] += rec.logKernel;
      patchLogSum[mesh.patch(leaves[rec.b])] += rec.logKernel;
      ++out.segments;
      const auto lo32 = static_cast<std::uint64_t>(std::min(rec.a, rec.b));
      const auto hi32 = static_cast<std::uint64_t>(std::max(rec.a, rec.b));
      pairKeys.push_back(lo32 << 32 | hi32);
    }
  }
  records.clear();
  std::sort(pairKeys.begin(), pairKeys.end());

  std::vector<double> a(n);
  for (std::size_t k = 0; k < n; ++k) a[k] = mesh.area(leaves[k]) / totalArea;
  double ic = 0, id = 0;
  for (std::size_t p = 0; p < patches; ++p)
    if (patchEnds[p] > 0) ic += scene.patches[p].area / totalArea * patchLogSum[p] / patchEnds[p];
  for (std::size_t k = 0; k < pairKeys.size();) {
    std::size_t m = k;
    while (m < pairKeys.size() && pairKeys[m] == pairKeys[k]) ++m;
    const double count = static_cast<double>(m - k);
    const auto i = static_cast<std::size_t>(pairKeys[k] >> 32), j = static_cast<std::size_t>(pairKeys[k] & 0xFFFFFFFFu);
    ++out.leafPairs;
    partners[i] += 1;
    if (j != i) partners[j] += 1;
    // The pair contributes to row i (F_ij = count/N_i) and, if distinct, to row j.
    const double fij = count / ends[i];
    id += a[i] * fij * std::log2(fij / a[j]);
    if (j != i) {
      const double fji = count / ends[j];
      id += a[j] * fji * std::log2(fji / a[i]);
    }
    k = m;
  }
  double bias = 0;
  for (std::size_t k = 0; k < n; ++k)
    if (ends[k] > 0) bias += a[k] * (partners[k] + escapes[k] - 1) / (2 * ends[k] * std::log(2.0));
  out.continuousMI = ic;
  out.discreteMI = id;
  out.discreteMICorrected = id - bias;
  out.biasBits = bias;
  out.error = ic > 0 ? (ic - out.discreteMICorrected) / ic : 0;
  out.errorUncorrected = ic > 0 ? (ic - id) / ic : 0;
  return out;
}

double discretisationError(const RadiosityMesh& mesh, const Visibility& visibility, std::uint64_t lines, std::uint64_t seed) {
  return estimateDiscretisation(mesh, visibility, lines, seed).error;
}

}  // namespace radmesh
