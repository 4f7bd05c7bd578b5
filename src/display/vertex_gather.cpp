// Vertex gather: next-event estimation of the direct light plus one bounce read off the solved
// leaves, at every vertex of the leaf mesh.
#include "display/vertex_gather.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>

#include <tbb/task_arena.h>

#include "core/random.h"
#include "core/sampling.h"
#include "core/threads.h"
#include "formfactor/formfactor.h"
#include "display/parallel_blocks.h"
#include "display/vertex_fit.h"

namespace radmesh {

namespace {

/// A near hit closer than this × √(hit leaf's area) is a closed gap's (PointGather::indirect).
constexpr double kGapHit = 0.02;


constexpr std::uint64_t kNearHitStream = 0x6E656172;  // "near": near-hit gathers' streams, apart from x's own

/// Sum and sum of squares of per-sample luminances, for the variance of their mean.
struct LuminanceMoments {
  double sum = 0, squares = 0;
  void add(double l) {
    sum += l;
    squares += l * l;
  }
  /// Sample variance of the mean of `count` samples (0 for fewer than two).
  double varianceOfMean(int count) const {
    if (count < 2) return 0;
    const double mean = sum / count;
    return std::max(0.0, (squares - mean * mean * count) / (count - 1)) / count;
  }
};

}  // namespace

PointGather::PointGather(const RadiosityMesh& mesh, const Visibility& visibility, const VertexGatherOptions& options)
    : mesh_(mesh), visibility_(visibility), options_(options) {
  const Scene& scene = mesh.scene();
  for (std::uint32_t p = 0; p < scene.patches.size(); ++p) {
    const Patch& patch = scene.patches[p];
    const double power = (scene.materials[patch.material].emission * patch.area).maxComponent();
    if (power <= 0) continue;
    emitters_.patch.push_back(p);
    emitters_.cdf.push_back(emitters_.cdf.back() + power);
    emitters_.corners.push_back(emitters_.cornerPositions.size());
    for (int c = 0; c < patch.cornerCount; ++c) emitters_.cornerPositions.push_back(scene.positions[patch.corners[c]]);
  }
  emitters_.corners.push_back(emitters_.cornerPositions.size());
  const std::vector<ElementId> leaves = mesh.leaves();
  auto solved = std::make_shared<SolvedLeaves>();
  std::vector<Rgb>& solvedMean = solved->mean;
  solvedMean.assign(mesh.elementCount(), Rgb{});
  solved->gradient.assign(mesh.elementCount(), RadiosityGradient{});
  for (ElementId e : leaves) solvedMean[e] = mesh.faceRadiosity(mesh.face(e));
  if (options.linearLeaves) {
    std::vector<RadiosityGradient> g;
    // Limited to the neighbours' range: a point read near a contact shadow must not take an
    // unlimited slope's extrapolation (measured on the Cornell box, default refine, seeds
    // 1-3: the short block's displayed -z face -4.4 % with NonNegative, -0.1 % with this).
    tbb::task_arena(workerThreads(options.threads)).execute(
        [&] { g = radiosityGradients(mesh, leaves, solvedMean, SlopeLimit::WithinNeighbours); });
    for (std::size_t i = 0; i < leaves.size(); ++i) solved->gradient[leaves[i]] = g[i];
  }
  solved_ = std::move(solved);
}

GatherSample PointGather::radiosityAt(const Vec3& x, std::uint32_t patch, std::uint64_t streamA, std::uint64_t streamB,
                                      std::uint64_t& rays) const {
  return radiosityAt(x, patch, streamA, streamB, options_.lightSamples, options_.bounceRays, rays);
}

GatherSample PointGather::radiosityAt(const Vec3& x, std::uint32_t patch, std::uint64_t streamA, std::uint64_t streamB,
                                      int lightSamples, int bounceRays, std::uint64_t& rays, IndirectRecord* record) const {
  const Scene& scene = mesh_.scene();
  const Patch& p = scene.patches[patch];
  const Material& material = scene.materials[p.material];
  Rgb hDirect, hIndirect;
  double vDirect = 0, vIndirect = 0, inverseDistanceSum = 0;
  direct(x, p.normal, material.reflectance, lightSamples, streamA, streamB, hDirect, vDirect, rays);
  indirect(x, p.normal, material.reflectance, bounceRays, streamA, streamB, true, hIndirect, vIndirect, rays,
           record ? &inverseDistanceSum : nullptr);
  if (record) {
    record->irradiance = hIndirect;
    record->luminanceVariance = vIndirect;
    record->normal = p.normal;
    record->measured = true;
    record->harmonicDistance = bounceRays <= 0 ? 0.0
                               : inverseDistanceSum > 0 ? bounceRays / inverseDistanceSum
                                                        : std::numeric_limits<double>::infinity();
  }
  return {material.emission + material.reflectance * (hDirect + hIndirect), vDirect + vIndirect};
}

bool PointGather::reusesIndirectOn(ElementId e) const {
  if (indirectRecords_.empty() || !(reuseRadius_ > 0)) return false;
  const int n = mesh_.cornerCount(e);
  // The face's width: its longest side or diagonal, the farthest any point of it is from a
  // corner.
  double width2 = 0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) width2 = std::max(width2, (mesh_.corner(e, i) - mesh_.corner(e, j)).squaredNorm());
  const double width = std::sqrt(width2);
  for (int k = 0; k < n; ++k) {
    const IndirectRecord& r = indirectRecords_[static_cast<std::size_t>(mesh_.cornerVertex(e, k))];
    if (!(width <= reuseRadius_ * r.harmonicDistance)) return false;  // also a vertex on several planes (0)
  }
  return true;
}

GatherSample PointGather::radiosityOnLeaf(const Vec3& x, ElementId e, std::uint64_t streamA, std::uint64_t streamB,
                                          int maxLight, int maxBounce, double adaptiveError, std::uint64_t& rays) const {
  const std::uint32_t patch = mesh_.patch(e);
  if (!reusesIndirectOn(e)) return adaptiveRadiosityAt(x, patch, streamA, streamB, maxLight, maxBounce, adaptiveError, rays);
  // E + ρ·H_direct from half the shadow rays and no bounce rays: without its bounce rays'
  // noise (87 % of a gathered point's variance, docs/performance.md) the point stays less
  // noisy than a full gather at half its direct rays.
  const GatherSample lit = radiosityAt(x, patch, streamA, streamB, std::max(1, maxLight / 2), 0, rays);
  // Linear in the corners' irradiance: the indirect light's first-order change across a face
  // this much smaller than R is kept, its curvature, O((width / R)²), is not.
  const CornerWeights w = cornerWeightsAt(mesh_, e, x);
  Rgb hIndirect;
  double vIndirect = 0;
  for (int k = 0; k < 3; ++k) {
    const IndirectRecord& r = indirectRecords_[static_cast<std::size_t>(mesh_.cornerVertex(e, w.corner[k]))];
    hIndirect += r.irradiance * w.weight[k];
    vIndirect += r.luminanceVariance * w.weight[k] * w.weight[k];
  }
  return {lit.radiosity + mesh_.material(e).reflectance * hIndirect, lit.luminanceVariance + vIndirect};
}

AdaptiveRays adaptiveRays(double directVariancePerRay, double indirectVariancePerRay, double luminance, double relativeError,
                          int minRays, int maxLight, int maxBounce) {
  const double sd = std::sqrt(std::max(0.0, directVariancePerRay)), sb = std::sqrt(std::max(0.0, indirectVariancePerRay));
  const double target = relativeError * luminance;
  auto clampRays = [&](double n, int most) {
    const int least = std::min(minRays, most);
    if (!(n < most)) return most;  // also NaN and +inf (a dark point with noise)
    return std::max(least, static_cast<int>(std::ceil(n)));
  };
  if (!(target > 0)) {
    // No luminance to be relative to: a point that saw nothing gets the least, a noisy one the most.
    return {sd > 0 ? maxLight : std::min(minRays, maxLight), sb > 0 ? maxBounce : std::min(minRays, maxBounce)};
  }
  const double v = target * target;
  return {clampRays(sd * (sd + sb) / v, maxLight), clampRays(sb * (sd + sb) / v, maxBounce)};
}

GatherSample PointGather::adaptiveRadiosityAt(const Vec3& x, std::uint32_t patch, std::uint64_t streamA,
                                              std::uint64_t streamB, int maxLight, int maxBounce, double adaptiveError,
                                              std::uint64_t& rays) const {
  if (!(adaptiveError > 0)) return radiosityAt(x, patch, streamA, streamB, maxLight, maxBounce, rays);
  const Scene& scene = mesh_.scene();
  const Patch& p = scene.patches[patch];
  const Material& material = scene.materials[p.material];
  const int pilot = std::max(2, options_.pilotRays);
  Rgb hDirect, hIndirect;
  double vDirect = 0, vIndirect = 0;
  const int pilotLight = std::min(pilot, maxLight), pilotBounce = std::min(pilot, maxBounce);
  direct(x, p.normal, material.reflectance, pilotLight, streamA, streamB | kPilotStream, hDirect, vDirect, rays);
  indirect(x, p.normal, material.reflectance, pilotBounce, streamA, streamB | kPilotStream, true, hIndirect, vIndirect,
           rays);
  const double luminance = (material.emission + material.reflectance * (hDirect + hIndirect)).luminance();
  const AdaptiveRays n = adaptiveRays(vDirect * pilotLight, vIndirect * pilotBounce, luminance, adaptiveError, pilot,
                                      maxLight, maxBounce);
  return radiosityAt(x, patch, streamA, streamB, n.light, n.bounce, rays);
}

// Next-event estimate over the emitters: E·G/p_area per shadow ray, where the emitter is
// chosen by power and the point uniformly on it. The N samples are a Latin hypercube over
// (emitter and first coordinate, second coordinate), which keeps penumbrae smooth at small N.
void PointGather::direct(const Vec3& x, const Vec3& n, const Rgb& reflectance, int count, std::uint64_t a, std::uint64_t b,
                         Rgb& h, double& variance, std::uint64_t& rays) const {
  if (count <= 0 || emitters_.patch.empty()) return;
  const Scene& scene = mesh_.scene();
  RandomStream rng(options_.seed ^ 0x6C69676874ull, a, b);
  // The samples are the first `count` points of one digitally shifted Sobol (0, 2)-sequence,
  // so together they are as stratified as `count` points can be (a net, when count is a power
  // of two), and any prefix is too. Their noise is measured from `blocks` consecutive
  // blocks of them (each a net of count / blocks points): the spread of the blocks'
  // estimates. That overstates the whole set's error (the blocks together form a finer net
  // than independent ones would), but where the light has an edge a net's variance falls as
  // N^-1.5 (Owen 1997), so by about 4^1.5 / 4 = 2×, where the independent-sample s²/N would
  // overstate it by √N (16× at 256 rays): so much that the display refinement, which subtracts
  // the noise, no longer saw a penumbra.
  constexpr int kBlocks = 4;
  const int blocks = std::min(count, kBlocks);
  const auto shift1 = static_cast<std::uint32_t>(rng.nextBits() >> 32);
  const auto shift2 = static_cast<std::uint32_t>(rng.nextBits() >> 32);

  // The ratio estimator (Heitz, Hill & McGuire 2018): H = H_unoccluded · Σ V·c / Σ c, with
  // H_unoccluded in closed form (Lambert's point-to-polygon F per emitter) and c the sampled
  // unoccluded contributions. The sampling only estimates which share of the light is visible,
  // so a fully lit or fully shadowed point has no noise at all, and in a penumbra the kernel's
  // own variation (distance, cosines) cancels between numerator and denominator.
  const bool ratio = options_.ratioEstimator && emitters_.patch.size() <= kAnalyticEmitters;
  Rgb unoccluded;
  if (ratio) {
    for (std::size_t k = 0; k < emitters_.patch.size(); ++k) {
      const double f = pointToPolygonFormFactor(x, n, emitters_.polygon(k));
      if (f > 0) unoccluded += scene.materials[scene.patches[emitters_.patch[k]].material].emission * f;
    }
    if (unoccluded.maxComponent() <= 0) return;  // every emitter behind x or below its horizon
  }

  constexpr int kBatch = 16;
  // After this many shadow rays (a (0, 5, 2)-net over the emitters) a point whose rays all arrived,
  // or all were blocked, stops: it is fully lit (H = H_unoccluded exactly) or fully shadowed.
  // Most of a room is one or the other.
  constexpr int kPilot = 32;
  static_assert(kPilot % kBatch == 0);
  std::array<Segment, kBatch> segments;
  std::array<Rgb, kBatch> contribution;
  std::array<std::uint8_t, kBatch> visible;
  std::array<int, kBatch> blockOf;
  Rgb sumVisible, sumAll;
  // Per block: Σ lum(ρ·V·c), Σ lum(ρ·c) and the samples drawn.
  std::array<double, kBlocks> visiblePart{}, allPart{};
  std::array<int, kBlocks> drawn{};
  int traced = 0, arrived = 0;
  const double total = emitters_.cdf.back();
  for (int first = 0; first < count; first += kBatch) {
    if (ratio && first == kPilot && traced > 0 && (arrived == 0 || arrived == traced)) break;
    int used = 0;
    const int last = std::min(count, first + kBatch);
    for (int s = first; s < last; ++s) {
      const int g = s * blocks / count;
      ++drawn[g];
      const auto [v1, v2] = sobol2D(static_cast<std::uint32_t>(s), shift1, shift2);
      const double target = v1 * total;
      std::size_t k = static_cast<std::size_t>(std::upper_bound(emitters_.cdf.begin() + 1, emitters_.cdf.end(), target) -
                                               emitters_.cdf.begin() - 1);
      k = std::min(k, emitters_.patch.size() - 1);
      const double power = emitters_.cdf[k + 1] - emitters_.cdf[k];
      const double u1 = std::clamp((target - emitters_.cdf[k]) / power, 0.0, 1.0 - 0x1.0p-53);
      const std::uint32_t p = emitters_.patch[k];
      const Patch& emitter = scene.patches[p];
      const Vec3 y = mesh_.samplePoint(mesh_.topElement(p), u1, v2);
      const double kernel = pointKernel(x, n, y, emitter.normal);
      if (!(kernel > 0)) continue;
      const double pdfArea = power / total / emitter.area;
      segments[used] = {x, n, y, emitter.normal};
      contribution[used] = scene.materials[emitter.material].emission * (kernel / pdfArea);
      blockOf[used] = g;
      ++used;
    }
    if (used == 0) continue;
    rays += static_cast<std::uint64_t>(used);
    traced += used;
    visibility_.visible(std::span(segments.data(), used), std::span(visible.data(), used));
    for (int i = 0; i < used; ++i) {
      const double y = (reflectance * contribution[i]).luminance();
      sumAll += contribution[i];
      allPart[blockOf[i]] += y;
      if (visible[i]) {
        ++arrived;
        sumVisible += contribution[i];
        visiblePart[blockOf[i]] += y;
      }
    }
  }
  // The variance of the mean of `blocks` estimates from their spread about `mean`.
  const auto blockVariance = [&](auto estimateOf, double mean) {
    if (blocks < 2) return 0.0;
    double squares = 0;
    for (int g = 0; g < blocks; ++g) squares += (estimateOf(g) - mean) * (estimateOf(g) - mean);
    return squares / (blocks * (blocks - 1.0));
  };
  if (!ratio) {
    h = sumVisible * (1.0 / count);
    double mean = 0;
    for (int g = 0; g < blocks; ++g) mean += visiblePart[g];
    variance = blockVariance([&](int g) { return visiblePart[g] / drawn[g]; }, mean / count);
    return;
  }
  if (arrived == 0) return;  // fully shadowed
  if (arrived == traced) {   // fully lit: exact
    h = unoccluded;
    return;
  }
  const auto share = [](double visibleShare, double all) { return all > 0 ? visibleShare / all : 0.0; };
  h = {unoccluded.r * share(sumVisible.r, sumAll.r), unoccluded.g * share(sumVisible.g, sumAll.g),
       unoccluded.b * share(sumVisible.b, sumAll.b)};
  double visibleSum = 0, allSum = 0;
  for (int g = 0; g < blocks; ++g) {
    visibleSum += visiblePart[g];
    allSum += allPart[g];
  }
  // A block with no sample above the horizon (allPart 0) counts as the overall share.
  const double overall = share(visibleSum, allSum);
  const double lum = (reflectance * unoccluded).luminance();
  variance = lum * lum *
             blockVariance([&](int g) { return allPart[g] > 0 ? visiblePart[g] / allPart[g] : overall; }, overall);
}

// Reflected radiosity B − E of the leaves hit by stratified cosine rays, and the sky's B_sky
// for the rays that escape; a cosine ray of radiosity B' contributes B' to H (pdf cosθ/π
// against the kernel cosθ/π).
void PointGather::indirect(const Vec3& x, const Vec3& n, const Rgb& reflectance, int count, std::uint64_t a, std::uint64_t b,
                           bool gatherNearHits, Rgb& h, double& variance, std::uint64_t& rays,
                           double* inverseDistanceSum) const {
  if (count <= 0) return;
  RandomStream rng(options_.seed ^ 0x626F756E6365ull, a, b);
  const int m = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(count))));
  const Rgb& sky = mesh_.scene().sky;
  Rgb sum;
  LuminanceMoments moments;
  constexpr int kBatch = 16;  // one Embree packet
  std::array<SurfaceRay, kBatch> batch;
  std::array<SurfaceHit, kBatch> hits;
  const CosineFrame frame(n);
  for (int s = 0; s < count; ++s) {
    if (s % kBatch == 0) {
      // The next batch's directions, drawn in sample order, traced as one packet.
      const int used = std::min(kBatch, count - s);
      for (int k = 0; k < used; ++k) {
        // Jittered m×m strata first, the remainder unstratified.
        double u1 = rng.uniform(), u2 = rng.uniform();
        if (s + k < m * m) {
          u1 = ((s + k) / m + u1) / m;
          u2 = ((s + k) % m + u2) / m;
        }
        batch[k] = {x, n, frame.direction(u1, u2)};
      }
      visibility_.closestHits(std::span(batch.data(), used), std::span(hits.data(), used));
    }
    const SurfaceHit& hit = hits[s % kBatch];
    ++rays;
    if (!hit.valid()) {
      // Escaped: the sky's radiance B_sky/π over the cosine-sampled hemisphere adds B_sky.
      sum += sky;
      moments.add((reflectance * sky).luminance());
      continue;
    }
    if (inverseDistanceSum) *inverseDistanceSum += 1 / std::max(hit.distance, std::numeric_limits<double>::min());
    if (!hit.frontFacing) continue;
    const ElementId current = mesh_.leafContaining(mesh_.topElement(hit.patch), hit.point);
    ElementId leaf = current;
    while (leaf >= solved_->mean.size()) leaf = mesh_.parent(leaf);
    Rgb reflected;
    const double near = options_.nearHitRadius;
    const bool nearHit = gatherNearHits && near > 0 && hit.distance * hit.distance < near * near * mesh_.area(leaf);
    // A hit far closer than the leaf is wide (a closed gap: a bookcase's back 1 mm from its
    // wall) lands where the leaf's corners say nothing: they lie on its outline, where the
    // light comes in. Gather there instead of interpolating them.
    const bool gapHit = nearHit && hit.distance * hit.distance < kGapHit * kGapHit * mesh_.area(leaf);
    if (nearHit && !gapHit && !nearHitVertices_.empty()) {
      const Rgb bCorners = interpolatedAtCorners(current, hit.point);
      const Rgb& e = mesh_.material(current).emission;
      reflected = {std::max(0.0, bCorners.r - e.r), std::max(0.0, bCorners.g - e.g), std::max(0.0, bCorners.b - e.b)};
    } else if (nearHit) {
      // Near hit: the leaf's value is its mean, but these rays land on its part nearest x
      // (at a concave edge, a contact, a shadow's edge), so gather the radiosity there.
      const Material& hitMaterial = mesh_.material(leaf);
      const Vec3& hitNormal = mesh_.normal(leaf);
      const std::uint64_t nearStream = a ^ (kNearHitStream << 40), sample = (b << 16) | static_cast<std::uint64_t>(s);
      Rgb hitDirect, hitIndirect;
      double unusedVariance = 0;  // the outer moments see this estimate's noise through its value
      direct(hit.point, hitNormal, hitMaterial.reflectance, options_.nearHitLightSamples, nearStream, sample, hitDirect,
             unusedVariance, rays);
      indirect(hit.point, hitNormal, hitMaterial.reflectance, options_.nearHitBounceRays, nearStream, sample, false,
               hitIndirect, unusedVariance, rays);
      reflected = hitMaterial.reflectance * (hitDirect + hitIndirect);
    } else {
      const Rgb bHit = solved_->gradient[leaf].at(solved_->mean[leaf], hit.point - mesh_.centroid(leaf));
      const Rgb& e = mesh_.material(leaf).emission;
      reflected = {std::max(0.0, bHit.r - e.r), std::max(0.0, bHit.g - e.g), std::max(0.0, bHit.b - e.b)};
    }
    sum += reflected;
    moments.add((reflectance * reflected).luminance());
  }
  h = sum * (1.0 / count);
  variance = moments.varianceOfMean(count);
}

CornerWeights cornerWeightsAt(const RadiosityMesh& mesh, ElementId e, const Vec3& p) {
  const int n = mesh.cornerCount(e);
  const Vec3& normal = mesh.normal(e);
  const Vec3 c0 = mesh.corner(e, 0);
  double best = -std::numeric_limits<double>::infinity();
  CornerWeights out;
  for (int k = 1; k + 1 < n; ++k) {
    const Vec3 a = mesh.corner(e, k) - c0, b = mesh.corner(e, k + 1) - c0, d = p - c0;
    const double area = a.cross(b).dot(normal);
    if (!(std::abs(area) > 0)) continue;
    const double wb = a.cross(d).dot(normal) / area, wa = d.cross(b).dot(normal) / area;
    const std::array<double, 3> w{1 - wa - wb, wa, wb};
    const double smallest = std::min({w[0], w[1], w[2]});
    if (smallest > best) best = smallest, out.weight = w, out.corner = {0, k, k + 1};
  }
  double sum = 0;
  for (double& w : out.weight) sum += (w = std::max(0.0, w));
  if (!(sum > 0)) return CornerWeights{};
  for (double& w : out.weight) w /= sum;
  return out;
}

Rgb PointGather::interpolatedAtCorners(ElementId e, const Vec3& p) const {
  const CornerWeights w = cornerWeightsAt(mesh_, e, p);
  Rgb b;
  for (int k = 0; k < 3; ++k)
    b += nearHitVertices_[static_cast<std::size_t>(mesh_.cornerVertex(e, w.corner[k]))].radiosity * w.weight[k];
  return b;
}

namespace {

/// One plane meeting at a vertex: where to evaluate, on which patch, and the area of the
/// vertex's faces on it (the weight of its value).
struct VertexSide {
  Vec3 point, normal;
  std::uint32_t patch;
  double area;
};

constexpr int kMaxSides = 8;             // more planes at one vertex than this share the last one

/// The planes that meet at vertex v, with their evaluation points (at most kMaxSides).
int sidesOf(const RadiosityMesh& mesh, SurfaceMesh::VertexHandle v, std::array<VertexSide, kMaxSides>& sides) {
  const SurfaceMesh& surface = mesh.surface();
  const auto& q = surface.point(v);
  const Vec3 position{q[0], q[1], q[2]};
  std::array<double, kMaxSides> largest{};
  int count = 0;
  for (auto f : surface.vf_range(v)) {
    const ElementId e = mesh.elementOfFace(f);
    const Vec3& normal = mesh.normal(e);
    int s = 0;
    while (s < count && sides[s].normal.dot(normal) < kSamePlaneCosine) ++s;
    if (s == count) {
      if (count == kMaxSides)
        s = count - 1;
      else
        sides[count++] = {position, normal, mesh.patch(e), 0.0};
    }
    sides[s].area += mesh.area(e);
    if (mesh.area(e) > largest[s]) {
      largest[s] = mesh.area(e);
      sides[s].point = nudgedInside(position, mesh.centroid(e));
      sides[s].patch = mesh.patch(e);
    }
  }
  return count;
}

}  // namespace

std::vector<int> precisionPassFactors(std::span<const GatherSample> first, double relativeError, int maxRayFactor,
                                      double budget) {
  std::vector<int> factor(first.size(), 0);
  if (!(relativeError > 0) || maxRayFactor < 2) return factor;
  std::vector<double> wanted(first.size(), 0);
  std::vector<std::size_t> noisy;
  for (std::size_t i = 0; i < first.size(); ++i) {
    const double target = relativeError * first[i].radiosity.luminance();
    if (!(first[i].luminanceVariance > target * target)) continue;
    wanted[i] = target > 0 ? first[i].luminanceVariance / (target * target) : std::numeric_limits<double>::infinity();
    noisy.push_back(i);
  }
  std::sort(noisy.begin(), noisy.end(),
            [&](std::size_t a, std::size_t b) { return wanted[a] != wanted[b] ? wanted[a] > wanted[b] : a < b; });
  double left = budget * static_cast<double>(first.size());
  for (std::size_t i : noisy) {
    const int k = static_cast<int>(std::min<double>({static_cast<double>(maxRayFactor), std::ceil(wanted[i]), std::floor(left)}));
    if (k < 2) break;
    factor[i] = k;
    left -= k;
  }
  return factor;
}

namespace {

/// B at OpenMesh vertex v: the area-weighted mean over the planes meeting there, each
/// gathered with `factor` × the options' rays on streams (v, side | streamTag).
GatherSample gatherVertex(const RadiosityMesh& mesh, const PointGather& gather, const VertexGatherOptions& options,
                          std::uint32_t v, int factor, std::uint64_t streamTag, std::uint64_t& rays, IndirectRecord* record) {
  std::array<VertexSide, kMaxSides> sides;
  const int count = sidesOf(mesh, mesh.surface().vertex_handle(v), sides);
  Rgb weighted;
  double weight = 0, variance = 0;
  const int light = options.lightSamples * factor;
  const int bounce = options.bounceRays * factor * std::max(1, options.vertexBounceFactor);
  if (record) *record = IndirectRecord{};
  for (int s = 0; s < count; ++s) {
    const std::uint64_t side = static_cast<std::uint64_t>(s) | streamTag;
    // A vertex on one plane records its indirect light for reuse (the stopping rule's
    // estimate does not: its ray count varies); on several planes it has none to give.
    const GatherSample b = record && count == 1 && !(options.adaptiveError > 0)
                               ? gather.radiosityAt(sides[s].point, sides[s].patch, v, side, light, bounce, rays, record)
                               : gather.adaptiveRadiosityAt(sides[s].point, sides[s].patch, v, side, light, bounce,
                                                            options.adaptiveError, rays);
    weighted += b.radiosity * sides[s].area;
    variance += b.luminanceVariance * sides[s].area * sides[s].area;
    weight += sides[s].area;
  }
  return weight > 0 ? GatherSample{weighted * (1.0 / weight), variance / (weight * weight)} : GatherSample{};
}

/// Which of `vertices` to interpolate (gatherVertices): in order, a vertex beside one gathered
/// in full before this call (its record measured) or chosen for that earlier in the list is
/// interpolated, any other is chosen. So no two chosen vertices are neighbours, and every
/// interpolated one has a measured neighbour (a maximal independent set, greedy by order).
std::vector<std::uint8_t> verticesToInterpolate(const RadiosityMesh& mesh, std::span<const std::uint32_t> vertices,
                                                std::span<const IndirectRecord> records) {
  const SurfaceMesh& surface = mesh.surface();
  enum : std::uint8_t { kUnlisted, kListed, kChosen };
  std::vector<std::uint8_t> role(surface.n_vertices(), kUnlisted), interpolate(vertices.size(), 0);
  for (std::uint32_t v : vertices) role[v] = kListed;
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    bool beside = false;
    for (auto u : surface.vv_range(surface.vertex_handle(vertices[i]))) {
      const auto k = static_cast<std::size_t>(u.idx());
      if (role[k] == kChosen || (role[k] == kUnlisted && records[k].measured)) {
        beside = true;
        break;
      }
    }
    interpolate[i] = beside;
    if (!beside) role[vertices[i]] = kChosen;
  }
  return interpolate;
}

/// Vertex v from its measured neighbours' indirect light and its own shadow rays, as
/// gatherVertices() describes; false (nothing traced, nothing written) where the rule does not
/// allow it.
bool interpolateVertex(const RadiosityMesh& mesh, const PointGather& gather, const VertexGatherOptions& options,
                       std::uint32_t v, std::span<const IndirectRecord> records, IndirectRecord& record, GatherSample& out,
                       std::uint64_t& rays) {
  const SurfaceMesh& surface = mesh.surface();
  const auto handle = surface.vertex_handle(v);
  std::array<VertexSide, kMaxSides> sides;
  if (sidesOf(mesh, handle, sides) != 1) return false;
  const auto& q = surface.point(handle);
  const Vec3 position{q[0], q[1], q[2]}, normal = sides[0].normal;
  Rgb weighted;
  double weight = 0, weightedVariance = 0, nearest = std::numeric_limits<double>::infinity();
  int sources = 0;
  for (auto u : surface.vv_range(handle)) {
    const IndirectRecord& r = records[static_cast<std::size_t>(u.idx())];
    if (!r.measured) continue;
    const double cosine = r.normal.dot(normal);
    if (!(r.harmonicDistance > 0) || cosine < kSamePlaneCosine) return false;  // beside an edge or a fold
    const auto& p = surface.point(u);
    const double d = (Vec3(p[0], p[1], p[2]) - position).norm();
    if (!(d <= kNearbyReuseShare * options.indirectReuse * r.harmonicDistance)) return false;  // the light changes nearer
    const double epsilon = d / r.harmonicDistance + std::sqrt(std::max(0.0, 1 - cosine));
    const double w = 1 / std::max(epsilon, 1e-12);
    weighted += r.irradiance * w;
    weightedVariance += r.luminanceVariance * w * w;
    weight += w;
    nearest = std::min(nearest, r.harmonicDistance);
    ++sources;
  }
  if (sources < 2) return false;
  const Scene& scene = mesh.scene();
  const Rgb& reflectance = scene.materials[scene.patches[sides[0].patch].material].reflectance;
  const GatherSample lit = gather.radiosityAt(sides[0].point, sides[0].patch, v, 0, options.lightSamples, 0, rays);
  record.irradiance = weighted * (1 / weight);
  record.luminanceVariance = weightedVariance / (weight * weight);
  record.harmonicDistance = nearest;
  record.normal = normal;
  record.measured = false;
  out = {lit.radiosity + reflectance * record.irradiance, lit.luminanceVariance + record.luminanceVariance};
  return true;
}

}  // namespace

std::size_t gatherVertices(const RadiosityMesh& mesh, const PointGather& gather, const VertexGatherOptions& options,
                           std::span<const std::uint32_t> vertices, std::span<GatherSample> out, std::uint64_t& rays,
                           const CancelToken* cancel, std::span<IndirectRecord> records) {
  std::size_t interpolatedCount = 0;
  std::vector<std::uint64_t> traced(vertices.size(), 0);
  std::vector<int> factor(vertices.size(), 1);
  tbb::task_arena arena(workerThreads(options.threads));
  const bool reuse = !records.empty() && options.indirectReuse > 0 && !(options.adaptiveError > 0);
  const std::vector<std::uint8_t> interpolate =
      reuse ? verticesToInterpolate(mesh, vertices, records) : std::vector<std::uint8_t>(vertices.size(), 0);
  // One pass over the vertices with factor[i] > 0 (the first with every factor 1), the ones
  // to interpolate left for the next.
  auto pass = [&](std::uint64_t streamTag) {
    parallelBlocks(arena, vertices.size(), 64, cancel, [&](std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i != end; ++i)
        if (factor[i] > 0 && !(streamTag == 0 && interpolate[i]))
          out[vertices[i]] = gatherVertex(mesh, gather, options, vertices[i], factor[i], streamTag, traced[i],
                                          records.empty() ? nullptr : &records[vertices[i]]);
    });
  };
  pass(0);
  if (reuse) {
    // After every full gather, reading only the records those left (the interpolated ones
    // are written after), so the result does not depend on the threads; then the vertices
    // the rule refused are gathered in full.
    std::vector<IndirectRecord> interpolated(vertices.size());
    std::vector<std::uint8_t> refused(vertices.size(), 0);
    parallelBlocks(arena, vertices.size(), 64, cancel, [&](std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i != end; ++i)
        if (interpolate[i])
          refused[i] = !interpolateVertex(mesh, gather, options, vertices[i], records, interpolated[i], out[vertices[i]],
                                          traced[i]);
    });
    for (std::size_t i = 0; i < vertices.size(); ++i)
      if (interpolate[i] && !refused[i]) {
        records[vertices[i]] = interpolated[i];
        ++interpolatedCount;
      }
    parallelBlocks(arena, vertices.size(), 64, cancel, [&](std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i != end; ++i)
        if (refused[i]) out[vertices[i]] = gatherVertex(mesh, gather, options, vertices[i], 1, 0, traced[i], &records[vertices[i]]);
    });
  }
  if (options.relativeError > 0) {
    std::vector<GatherSample> first(vertices.size());
    for (std::size_t i = 0; i < vertices.size(); ++i) first[i] = out[vertices[i]];
    factor = precisionPassFactors(first, options.relativeError, options.maxRayFactor, options.precisionBudget);
    pass(kPrecisionStream);
  }
  rays += std::accumulate(traced.begin(), traced.end(), std::uint64_t{0});
  return interpolatedCount;
}

std::vector<Rgb> gatherVertexRadiosity(const RadiosityMesh& mesh, const Visibility& visibility,
                                       const VertexGatherOptions& options, VertexGatherStats* stats, const CancelToken* cancel) {
  const auto start = std::chrono::steady_clock::now();
  const std::size_t vertexCount = mesh.surface().n_vertices();
  std::vector<std::uint32_t> all(vertexCount);
  std::iota(all.begin(), all.end(), 0u);
  std::vector<GatherSample> samples(vertexCount);
  std::uint64_t vertexRays = 0, fitPointRays = 0;
  const PointGather gather(mesh, visibility, options);
  std::vector<IndirectRecord> records(options.indirectReuse > 0 ? vertexCount : 0);
  const std::size_t interpolated = gatherVertices(mesh, gather, options, all, samples, vertexRays, cancel, records);
  std::size_t reusing = 0;
  if (options.fitPointsPerFace > 0)
    reusing = fitVertexValuesByGather(mesh, gather, fitOptions(options), samples, fitPointRays, cancel, records);
  std::vector<Rgb> radiosity(vertexCount);
  for (std::size_t v = 0; v < vertexCount; ++v) radiosity[v] = samples[v].radiosity;
  if (stats) {
    stats->rays = vertexRays + fitPointRays;
    stats->vertexRays = vertexRays;
    stats->fitPointRays = fitPointRays;
    stats->verticesInterpolated = interpolated;
    stats->fitFacesReusing = reusing;
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return radiosity;
}

}  // namespace radmesh
