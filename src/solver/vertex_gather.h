// Vertex gather: the radiosity at each vertex of a solved mesh, evaluated at the vertex itself
// (a final gather), instead of averaged from the constant leaves around it.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/cancel.h"
#include "core/rgb.h"
#include "mesh/radiosity_mesh.h"
#include "solver/linear_source.h"
#include "visibility/visibility.h"

namespace radmesh {

/// Settings of gatherVertexRadiosity(); the defaults are the ones `refine` uses, except
/// nearHitRadius and fitPointsPerFace (refine: 2 and 4), which are off here.
struct VertexGatherOptions {
  /// Shadow rays per vertex towards the emitters (stratified over the emitters' power and
  /// area): the direct light, which makes shadows and the falloff near lights.
  int lightSamples = 64;
  /// Cosine-distributed rays per vertex that read the solved leaves they hit: the indirect
  /// light, one bounce from the hierarchical solution.
  int bounceRays = 64;
  /// Read a bounce ray's hit as the hit leaf's linear radiosity at the hit point, its slope
  /// limited to its neighbours' range (solver/linear_source.h), rather than the leaf's mean;
  /// false: the mean.
  bool linearLeaves = true;
  /// A bounce ray that hits a leaf closer than nearHitRadius × √(leaf area) takes the
  /// radiosity gathered at the hit point (nearHitLightSamples shadow rays, nearHitBounceRays
  /// bounce rays read off the leaves) instead of the leaf's value. Why: the rays from a point
  /// beside a concave edge or a contact land on the part of the adjacent leaf nearest it, whose
  /// radiosity neither the leaf's mean nor its limited slope gives (measured on the Cornell box,
  /// seeds 1-4, R = 2, with the vertex fit: concave-edge error −21 %, the blocks' displayed
  /// faces within 1 % of the reference in 38 of 40 (face, seed) pairs, for 2× the rays; README).
  /// 0: always read the leaf.
  double nearHitRadius = 0;
  int nearHitLightSamples = 4;
  int nearHitBounceRays = 4;
  /// Gathered points per leaf face for the vertex fit (solver/vertex_fit.h): the vertex values
  /// become the least-squares fit of the radiosity gathered over the faces and at the
  /// vertices. 0: the radiosity at each vertex (the library's default; refine's is 4).
  int fitPointsPerFace = 0;
  /// The precision pass (precisionPassFactors) over the vertices, the fit's points and the
  /// display refinement's test points, each set on its own: a point
  /// whose first estimate's standard error exceeds relativeError × its luminance is gathered
  /// again, afresh, with more rays. Why: the rays follow the light, so a small dark face (the
  /// side of a block facing away from the lamp) gets as many rays as a bright one, for a larger
  /// relative error. 0: one estimate per point.
  double relativeError = 0;
  /// At most this many times the first estimate's rays per point in the pass.
  int maxRayFactor = 16;
  /// The pass's rays, at most, as a multiple of the first estimates' (so the gather costs at
  /// most 1 + precisionBudget times its rays, whatever the scene).
  double precisionBudget = 1;
  std::uint64_t seed = 1;
  int threads = 0;  ///< 0: all cores
};

/// A point on an element's boundary moved 1e-3 of the way towards the element's centroid:
/// inside the element (convex), so rays towards a surface meeting at that boundary hit it
/// instead of slipping past its edge, yet far below any element's size from the point.
inline Vec3 nudgedInside(const Vec3& boundaryPoint, const Vec3& centroid) {
  return boundaryPoint + (centroid - boundaryPoint) * 1e-3;
}

/// One point evaluation: the radiosity and the variance of its luminance (the sample variance
/// of the estimate's mean, an upper bound for the stratified samples).
struct GatherSample {
  Rgb radiosity;
  double luminanceVariance = 0;
};

/// Point evaluation of B = E + ρ·H off a solved mesh (radiosity stored on its faces): direct
/// light by next-event estimation towards the emitters, one bounce read off the leaves. Thread
/// safe; holds references to the mesh, the visibility and the options.
class PointGather {
 public:
  PointGather(const RadiosityMesh& mesh, const Visibility& visibility, const VertexGatherOptions& options);
  /// B at point x on input patch `patch` (x on the patch's plane and inside it: nudge points on
  /// its boundary inwards). The samples are a pure function of (seed, streamA, streamB). Adds
  /// the rays it traced to `rays`. Cost: options.lightSamples + options.bounceRays rays, plus
  /// nearHitLightSamples + nearHitBounceRays for each near hit.
  GatherSample radiosityAt(const Vec3& x, std::uint32_t patch, std::uint64_t streamA, std::uint64_t streamB,
                           std::uint64_t& rays) const;
  /// The same with `lightSamples` shadow and `bounceRays` bounce rays instead of the options'.
  GatherSample radiosityAt(const Vec3& x, std::uint32_t patch, std::uint64_t streamA, std::uint64_t streamB, int lightSamples,
                           int bounceRays, std::uint64_t& rays) const;

 private:
  struct Emitters {
    std::vector<std::uint32_t> patch;
    std::vector<double> cdf{0.0};  ///< cdf[k+1] − cdf[k]: power (max channel of E·A) of emitter k
  };
  /// H_direct and its luminance variance (of the mean), weighted by the receiver's ρ.
  void direct(const Vec3& x, const Vec3& n, const Rgb& reflectance, int count, std::uint64_t a, std::uint64_t b, Rgb& h,
              double& variance, std::uint64_t& rays) const;
  /// H_indirect over `count` cosine rays; gatherNearHits: near hits gather at the hit point
  /// (one level: the gathers there read the leaves).
  void indirect(const Vec3& x, const Vec3& n, const Rgb& reflectance, int count, std::uint64_t a, std::uint64_t b,
                bool gatherNearHits, Rgb& h, double& variance, std::uint64_t& rays) const;

  const RadiosityMesh& mesh_;
  const Visibility& visibility_;
  VertexGatherOptions options_;
  Emitters emitters_;
  /// The leaves' solved radiosity and its slope, by element id, as they were at construction:
  /// a leaf split later (display refinement) is read through the solved leaf above it.
  std::vector<Rgb> solvedMean_;
  std::vector<RadiosityGradient> solvedGradient_;
};

/// Added to a point's second stream id for its estimate in the precision pass (fresh samples).
inline constexpr std::uint64_t kPrecisionStream = 1ull << 40;

/// Ray multipliers of the precision pass over points whose first estimates are `first`: for
/// each point 0 (keep the first estimate) or k >= 2 (gather it again afresh with k × its rays
/// and keep only that estimate). A point wants k = ⌈σ² / (relativeError·L)²⌉ (σ² the first
/// estimate's luminanceVariance, L its luminance; maxRayFactor where L = 0 < σ²), capped at
/// maxRayFactor; the noisiest relative to that target go first (ties by index) while the
/// multipliers sum to at most budget × the point count. Keeping only the fresh estimate keeps
/// the value independent of the choice (keeping the first too would bias: a low first estimate
/// has the larger relative error, so it is the one replaced). A pure function; all 0 when
/// relativeError <= 0 or maxRayFactor < 2. Cost O(n log n).
std::vector<int> precisionPassFactors(std::span<const GatherSample> first, double relativeError, int maxRayFactor,
                                      double budget);

/// What the gather cost.
struct VertexGatherStats {
  std::uint64_t rays = 0;  ///< shadow rays + bounce rays
  double seconds = 0;
};

/// Gathers the OpenMesh vertices listed in `vertices` into out[v] (out has one entry per
/// OpenMesh vertex; others are left alone), as gatherVertexRadiosity() does for all of them,
/// in parallel (options.threads), then the precision pass over them (options.relativeError).
/// Adds the rays traced to `rays`. Throws Cancelled when `cancel` is set.
void gatherVertices(const RadiosityMesh& mesh, const PointGather& gather, const VertexGatherOptions& options,
                    std::span<const std::uint32_t> vertices, std::span<GatherSample> out, std::uint64_t& rays,
                    const CancelToken* cancel = nullptr);

/// Radiosity at every OpenMesh vertex of `mesh` (indexed by vertex index, linear RGB):
///   B(x) = E + ρ·H(x),   H(x) = H_direct(x) + H_indirect(x),
/// evaluated at the vertex on each surface that meets there. H_direct is next-event
/// estimation towards the emitters with real visibility; H_indirect is the mean over cosine
/// rays of the reflected radiosity (B − E) of the leaf each ray hits, or the sky's B_sky
/// (Scene::sky) for a ray that escapes, so emitted light is counted once. The two sampled domains are disjoint (emitters' E by shadow rays, everyone's
/// reflected light by bounce rays), so the sum is unbiased given the leaves.
///
/// Why: a leaf's radiosity is the mean over its area, so the area-weighted average of the
/// leaves around a vertex is the value of points half a leaf away, not of the vertex: at a
/// concave corner, a shadow edge or next to one large leaf it is a blur of the wrong places.
/// The gathered value is the vertex's own, up to noise, and where the solution needs the
/// detail most (direct light and shadows) it does not depend on the leaf sizes at all.
///
/// A vertex where surfaces of different planes meet (a tessellated curved surface) is
/// evaluated once per plane and the results averaged by the area of the faces on each; the
/// evaluation point is nudged 1e-3 of the way into the largest such face, so that rays towards
/// a surface meeting at the vertex hit it instead of slipping past its edge. Randomness is a
/// pure function of (seed, vertex, sample), so the result does not depend on the threads.
/// With options.fitPointsPerFace > 0 the values are then fitted (solver/vertex_fit.h).
/// Checks `cancel` between blocks of vertices. Cost: V × (lightSamples + bounceRays) rays, plus
/// (nearHitLightSamples + nearHitBounceRays) per near hit (VertexGatherOptions::nearHitRadius).
std::vector<Rgb> gatherVertexRadiosity(const RadiosityMesh& mesh, const Visibility& visibility,
                                       const VertexGatherOptions& options, VertexGatherStats* stats = nullptr,
                                       const CancelToken* cancel = nullptr);

}  // namespace radmesh
