// Reference solutions independent of any mesh: radiosity at stratified probe points on every
// surface, path traced (diffuse random walk with next-event estimation), with standard errors.
#pragma once

#include <cstdint>
#include <vector>

#include "core/rgb.h"
#include "core/vec.h"
#include "scene/scene.h"
#include "visibility/visibility.h"

namespace radmesh {

/// A point where the reference is evaluated; it stands for `area` of its patch.
struct Probe {
  std::uint32_t patch = 0;
  Vec3 point = Vec3::Zero();
  double area = 0;  ///< world units²; the probes of a patch sum to its area
};

/// The paths an automatic reference (pathsPerProbe 0) shares out over its probes: 2000 probes ×
/// 65536 paths. Why: the reference must be sharper than the errors it judges; at 2000 × 65536
/// the Cornell box's reference noise is 0.0026, under a third of the default mesh's raw error
/// (0.009), in about 3 min on 2 cores (docs/performance.md), where 20000 × 512 had 0.03.
inline constexpr double kReferencePathBudget = 2000.0 * 65536.0;

/// Settings of a reference computation.
struct ReferenceOptions {
  /// Probes in the whole scene, distributed in proportion to patch area...
  int probes = 2000;
  /// ...but at least this many on every patch (so small patches are resolved too), or
  /// total / patches where that is fewer (effectiveMinProbesPerPatch).
  int minProbesPerPatch = 16;
  /// Random walks per probe; the standard error falls as 1/sqrt(paths). 0: automatic
  /// (automaticPathsPerProbe: the same total paths whatever the probe count, so a scene of many
  /// patches costs what the Cornell box does and says its larger noise).
  int pathsPerProbe = 0;
  /// Russian roulette starts after this many bounces (survival = max channel of ρ).
  int rouletteAfter = 3;
  std::uint64_t seed = 1;
  int threads = 0;  ///< 0: all cores; the result does not depend on it
};

/// Paths per probe of an automatic reference of probeCount probes: kReferencePathBudget / probes,
/// within [512, 65536] (512: the old fixed default, below which the noise outgrows any error
/// worth measuring; 65536: beyond it the probes' own placement, not their noise, limits).
int automaticPathsPerProbe(std::size_t probeCount);
/// options.pathsPerProbe, or automaticPathsPerProbe(probeCount) when it is 0.
int resolvedPathsPerProbe(const ReferenceOptions& options, std::size_t probeCount);

/// The reference: per probe radiosity B (linear) and its standard error (per channel).
struct Reference {
  std::vector<Probe> probes;
  std::vector<Rgb> radiosity;
  std::vector<Rgb> standardError;
  int pathsPerProbe = 0;   ///< as traced (resolvedPathsPerProbe)
  std::uint64_t rays = 0;  ///< closest-hit plus shadow rays traced
  double seconds = 0;
};

/// The per-patch floor stratifiedProbes applies: minPerPatch, unless the floor alone would take
/// more than twice the `total` probes asked; then total / patches (at least 4, at most
/// minPerPatch), so that a scene of many patches does not spread its reference's paths over
/// many times `total` probes. Why: the paths are a fixed budget (kReferencePathBudget), so each
/// probe's noise grows with the probe count; at 16 per patch the cube room's 693 patches took
/// 11 k probes and a reference noise of 0.0075, over half the default mesh's raw error.
int effectiveMinProbesPerPatch(const Scene& scene, int total, int minPerPatch);

/// Stratified probes: patch p gets n_p = max(floor, round(total · A_p / A)) probes (floor:
/// effectiveMinProbesPerPatch), on a jittered √n_p × √n_p grid over its parameter domain (quads)
/// or over the triangle's square-to-triangle map, each standing for the area of its cell.
/// Deterministic in seed.
std::vector<Probe> stratifiedProbes(const Scene& scene, int total, int minPerPatch, std::uint64_t seed);

/// Path-traces B = E + ρ·H at every probe: direct light by next-event estimation towards the
/// emitters (sampled by power) and by the cosine-sampled bounce, combined with multiple
/// importance sampling; the bounce recurses with ρ·H at the hit point, and a bounce that leaves
/// the scene gathers the sky (Scene::sky: radiance B_sky/π, so an open plane gets H = B_sky).
/// Cost: probes × paths × (bounces + 1) × 2 rays. Deterministic for any thread count.
Reference computeReference(const Scene& scene, const Visibility& visibility, const ReferenceOptions& options);

/// The same path tracing at given probes (options.probes and minProbesPerPatch unused), e.g.
/// only on the surfaces a test compares. Probe k's paths depend on (seed, k, path) only.
Reference computeReferenceAt(const Scene& scene, const Visibility& visibility, std::vector<Probe> probes,
                             const ReferenceOptions& options);

}  // namespace radmesh
