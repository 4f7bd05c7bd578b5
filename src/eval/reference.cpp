// Path-traced reference radiosity at stratified probes (diffuse random walk + next-event
// estimation), independent of the radiosity mesh.
#include "eval/reference.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <thread>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "core/random.h"
#include "core/sampling.h"
#include "core/threads.h"
#include "formfactor/formfactor.h"

namespace radmesh {

namespace {

Vec3 bilinear(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, double u, double v) {
  return a * ((1 - u) * (1 - v)) + b * (u * (1 - v)) + c * (u * v) + d * ((1 - u) * v);
}

/// Area-preserving map of the unit square onto triangle abc.
Vec3 onTriangle(const Vec3& a, const Vec3& b, const Vec3& c, double u, double v) {
  const double s = std::sqrt(u);
  return a * (1 - s) + b * (s * (1 - v)) + c * (s * v);
}

double quadArea(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return 0.5 * ((b - a).cross(c - a).norm() + (c - a).cross(d - a).norm());
}

/// Uniform point on a patch by area from two uniform numbers.
Vec3 samplePatch(const Scene& scene, const Patch& p, double u1, double u2) {
  const Vec3& a = scene.corner(p, 0);
  const Vec3& b = scene.corner(p, 1);
  const Vec3& c = scene.corner(p, 2);
  if (p.cornerCount == 3) return onTriangle(a, b, c, u1, u2);
  const Vec3& d = scene.corner(p, 3);
  const double a1 = (b - a).cross(c - a).norm(), a2 = (c - a).cross(d - a).norm();
  const double split = a1 / (a1 + a2);
  if (u1 < split) return onTriangle(a, b, c, std::min(u1 / split, 1.0), u2);
  return onTriangle(a, c, d, std::min((u1 - split) / (1 - split), 1.0), u2);
}

/// Emitting patches with a CDF over their power (max channel of E·A).
struct Emitters {
  std::vector<std::uint32_t> patch;
  std::vector<double> cdf;  // cdf[k+1] - cdf[k] = power of emitter k
  double total = 0;
};

Emitters collectEmitters(const Scene& scene) {
  Emitters e;
  e.cdf.push_back(0);
  for (std::uint32_t p = 0; p < scene.patches.size(); ++p) {
    const Patch& patch = scene.patches[p];
    const double power = (scene.materials[patch.material].emission * patch.area).maxComponent();
    if (power <= 0) continue;
    e.patch.push_back(p);
    e.cdf.push_back(e.cdf.back() + power);
  }
  e.total = e.cdf.back();
  return e;
}

class PathTracer {
 public:
  PathTracer(const Scene& scene, const Visibility& visibility, const ReferenceOptions& options)
      : scene_(scene), visibility_(visibility), options_(options), emitters_(collectEmitters(scene)) {}

  /// Irradiance H at x (normal n) along one random walk; a bounce that escapes the scene adds
  /// the sky (Scene::sky) times the path's throughput. Direct light is estimated twice and
  /// combined with multiple importance sampling (power heuristic, Veach 1997): next-event
  /// estimation towards an emitter point chosen by power, and the cosine-sampled bounce when it
  /// hits an emitter. Near a shared edge the point-sampled kernel has infinite variance (FACTS.md),
  /// and NEE alone is then heavy-tailed and typically low; MIS bounds every weight.
  Rgb irradiance(Vec3 x, Vec3 n, RandomStream& rng, std::uint64_t& rays) const {
    Rgb total, throughput = Rgb::grey(1);
    for (int bounce = 0;; ++bounce) {
      total += throughput * directByLightSampling(x, n, rng, rays);
      // The bounce: cosine-sampled, pdf cosθ/π, so a hit of radiosity B' contributes
      // π·(B'/π) = B' to H; its emitted part is MIS-weighted, its reflected part ρH recurses.
      const double u1 = rng.uniform(), u2 = rng.uniform();
      const Vec3 dir = cosineDirection(n, u1, u2);
      ++rays;
      const SurfaceHit hit = visibility_.closestHit(x, n, dir);
      if (!hit.valid()) {
        // Escaped: it sees the sky's radiance B_sky/π, which over the cosine pdf is B_sky.
        // Only this bounce samples the sky (next-event estimation does not), so it needs no
        // MIS weight.
        total += throughput * scene_.sky;
        break;
      }
      if (!hit.frontFacing) break;
      const Patch& patch = scene_.patches[hit.patch];
      const Material& material = scene_.materials[patch.material];
      if (material.isEmitter()) {
        const double cosY = -dir.dot(patch.normal);
        const double pdfBounce = n.dot(dir) / std::numbers::pi;
        const double pdfLight = lightPdfArea(hit.patch) * hit.distance * hit.distance / std::max(cosY, 1e-300);
        total += throughput * material.emission * powerHeuristic(pdfBounce, pdfLight);
      }
      throughput = throughput * material.reflectance;
      if (bounce + 1 >= options_.rouletteAfter) {
        const double survive = std::min(1.0, throughput.maxComponent());
        if (!(survive > 0) || rng.uniform() >= survive) break;
        throughput *= 1.0 / survive;
      }
      x = hit.point;
      n = patch.normal;
    }
    return total;
  }

 private:
  static double powerHeuristic(double a, double b) { return a * a / (a * a + b * b); }

  /// Area pdf of next-event estimation choosing a point on `patch`: P(emitter) / area.
  double lightPdfArea(std::uint32_t patch) const {
    const Patch& p = scene_.patches[patch];
    const double power = (scene_.materials[p.material].emission * p.area).maxComponent();
    return power / emitters_.total / p.area;
  }

  /// Next-event estimate of the direct irradiance, MIS-weighted against the cosine bounce.
  Rgb directByLightSampling(const Vec3& x, const Vec3& n, RandomStream& rng, std::uint64_t& rays) const {
    if (emitters_.total <= 0) return {};
    const double target = rng.uniform() * emitters_.total;
    const std::size_t k =
        std::min<std::size_t>(static_cast<std::size_t>(std::upper_bound(emitters_.cdf.begin() + 1, emitters_.cdf.end(), target) -
                                                       emitters_.cdf.begin() - 1),
                              emitters_.patch.size() - 1);
    const Patch& emitter = scene_.patches[emitters_.patch[k]];
    const Vec3 y = samplePatch(scene_, emitter, rng.uniform(), rng.uniform());
    const double g = pointKernel(x, n, y, emitter.normal);
    if (g <= 0) return {};
    const Segment segment{x, n, y, emitter.normal};
    std::uint8_t visible = 0;
    ++rays;
    visibility_.visible(std::span(&segment, 1), std::span(&visible, 1));
    if (!visible) return {};
    const Vec3 d = y - x;
    const double r2 = d.squaredNorm(), r = std::sqrt(r2);
    const double cosX = n.dot(d) / r, cosY = -emitter.normal.dot(d) / r;
    const double pdfArea = lightPdfArea(emitters_.patch[k]);
    const double pdfLight = pdfArea * r2 / cosY;       // solid-angle measure
    const double pdfBounce = cosX / std::numbers::pi;  // cosine sampling, solid-angle measure
    // H = ∫ E·G dA estimated as E·G/pdf_area, weighted.
    return scene_.materials[emitter.material].emission * (g / pdfArea * powerHeuristic(pdfLight, pdfBounce));
  }

  const Scene& scene_;
  const Visibility& visibility_;
  const ReferenceOptions& options_;
  Emitters emitters_;
};

}  // namespace

int effectiveMinProbesPerPatch(const Scene& scene, int total, int minPerPatch) {
  const std::size_t patches = std::max<std::size_t>(1, scene.patches.size());
  const std::size_t asked = static_cast<std::size_t>(std::max(0, total));
  if (patches * static_cast<std::size_t>(std::max(0, minPerPatch)) <= 2 * asked) return minPerPatch;
  const auto share = static_cast<int>(std::min<std::size_t>(asked / patches, 1 << 20));
  return std::min(minPerPatch, std::max(4, share));
}

std::vector<Probe> stratifiedProbes(const Scene& scene, int total, int minPerPatch, std::uint64_t seed) {
  std::vector<Probe> probes;
  const double sceneArea = scene.totalArea();
  minPerPatch = effectiveMinProbesPerPatch(scene, total, minPerPatch);
  for (std::uint32_t p = 0; p < scene.patches.size(); ++p) {
    const Patch& patch = scene.patches[p];
    const double wanted = std::max<double>(minPerPatch, std::round(total * patch.area / sceneArea));
    const int m = std::max(1, static_cast<int>(std::ceil(std::sqrt(wanted))));
    RandomStream rng(seed ^ 0x70726F6265ull, p);
    const Vec3& a = scene.corner(patch, 0);
    const Vec3& b = scene.corner(patch, 1);
    const Vec3& c = scene.corner(patch, 2);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < m; ++j) {
        const double u = (i + rng.uniform()) / m, v = (j + rng.uniform()) / m;
        Probe probe;
        probe.patch = p;
        if (patch.cornerCount == 3) {
          probe.point = onTriangle(a, b, c, u, v);
          probe.area = patch.area / (m * m);
        } else {
          const Vec3& d = scene.corner(patch, 3);
          probe.point = bilinear(a, b, c, d, u, v);
          const double u0 = static_cast<double>(i) / m, u1 = static_cast<double>(i + 1) / m;
          const double v0 = static_cast<double>(j) / m, v1 = static_cast<double>(j + 1) / m;
          probe.area = quadArea(bilinear(a, b, c, d, u0, v0), bilinear(a, b, c, d, u1, v0), bilinear(a, b, c, d, u1, v1),
                                bilinear(a, b, c, d, u0, v1));
        }
        probes.push_back(probe);
      }
  }
  return probes;
}

Reference computeReference(const Scene& scene, const Visibility& visibility, const ReferenceOptions& options) {
  return computeReferenceAt(scene, visibility,
                            stratifiedProbes(scene, options.probes, options.minProbesPerPatch, options.seed), options);
}

int automaticPathsPerProbe(std::size_t probeCount) {
  const double share = kReferencePathBudget / static_cast<double>(std::max<std::size_t>(1, probeCount));
  return static_cast<int>(std::clamp(std::floor(share), 512.0, 65536.0));
}

int resolvedPathsPerProbe(const ReferenceOptions& options, std::size_t probeCount) {
  return options.pathsPerProbe > 0 ? options.pathsPerProbe : automaticPathsPerProbe(probeCount);
}

Reference computeReferenceAt(const Scene& scene, const Visibility& visibility, std::vector<Probe> probes,
                             const ReferenceOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  Reference ref;
  ref.probes = std::move(probes);
  const std::size_t n = ref.probes.size();
  ref.radiosity.resize(n);
  ref.standardError.resize(n);
  std::vector<std::uint64_t> rays(n, 0);
  const int pathsPerProbe = resolvedPathsPerProbe(options, n);
  ref.pathsPerProbe = pathsPerProbe;
  const PathTracer tracer(scene, visibility, options);
  tbb::task_arena arena(workerThreads(options.threads));
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 16), [&](const auto& range) {
      for (std::size_t k = range.begin(); k != range.end(); ++k) {
        const Probe& probe = ref.probes[k];
        const Patch& patch = scene.patches[probe.patch];
        const Material& material = scene.materials[patch.material];
        Rgb sum, sumSquares;
        for (int s = 0; s < pathsPerProbe; ++s) {
          RandomStream rng(options.seed, k, static_cast<std::uint64_t>(s));
          const Rgb h = tracer.irradiance(probe.point, patch.normal, rng, rays[k]);
          sum += h;
          sumSquares += h * h;
        }
        const double paths = pathsPerProbe;
        const Rgb mean = sum * (1.0 / paths);
        // Standard error of the mean from the sample variance (unbiased, paths − 1).
        const Rgb variance = (sumSquares - mean * mean * paths) * (1.0 / std::max(1.0, paths - 1));
        const Rgb se{std::sqrt(std::max(0.0, variance.r) / paths), std::sqrt(std::max(0.0, variance.g) / paths),
                     std::sqrt(std::max(0.0, variance.b) / paths)};
        ref.radiosity[k] = material.emission + material.reflectance * mean;
        ref.standardError[k] = material.reflectance * se;
      }
    });
  });
  for (auto r : rays) ref.rays += r;
  ref.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return ref;
}

}  // namespace radmesh
