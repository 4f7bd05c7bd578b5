// Vertex gather: the radiosity at each vertex of a solved mesh, evaluated at the vertex itself
// (a final gather), instead of averaged from the constant leaves around it.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <numbers>
#include <span>
#include <vector>

#include "core/cancel.h"
#include "core/rgb.h"
#include "mesh/radiosity_mesh.h"
#include "solver/linear_source.h"
#include "visibility/visibility.h"

namespace radmesh {

/// Settings of gatherVertexRadiosity() and the display pass. `refine` sets its own
/// (app::RefineJob: 256 + 256 rays, nearHitRadius 1, fitPointsPerFace 16, vertexBounceFactor 2);
/// the defaults here are cheaper (64 + 64 rays, no near hits, no fit, factor 1) for tests.
struct VertexGatherOptions {
  // The defaults are `radmesh refine`'s (app::RefineJob reads them from here, and the test
  // Defaults.TheLibrarysDisplayGatherIsRefines checks the pipeline passes them on unchanged):
  // a library caller gets what the tool does.
  /// Shadow rays per vertex towards the emitters, at most (a digitally shifted Sobol sequence
  /// over the emitters' power and area): the direct light, which makes shadows and the falloff
  /// near lights. They estimate only the visible share of the closed-form unoccluded
  /// irradiance (the ratio estimator, up to PointGather::kAnalyticEmitters emitters), and a
  /// point whose first 32 all arrive or all are blocked stops there: most of a room is fully
  /// lit or fully shadowed.
  int lightSamples = 256;
  /// The ratio estimator and the 32-ray stop of lightSamples' description; false: the plain
  /// next-event estimate of every shadow ray (noisy where the light is even, for comparison).
  bool ratioEstimator = true;
  /// Cosine-distributed rays per vertex that read the solved leaves they hit: the indirect
  /// light, one bounce from the hierarchical solution.
  int bounceRays = 256;
  /// Read a bounce ray's hit as the hit leaf's linear radiosity at the hit point, its slope
  /// limited to its neighbours' range (solver/linear_source.h), rather than the leaf's mean;
  /// false: the mean.
  bool linearLeaves = true;
  /// A bounce ray that hits a leaf closer than nearHitRadius × √(leaf area) takes the
  /// radiosity gathered at the hit point (nearHitLightSamples shadow rays, nearHitBounceRays
  /// bounce rays read off the leaves) instead of the leaf's value. Why: the rays from a point
  /// beside a concave edge or a contact land on the part of the adjacent leaf nearest it, whose
  /// radiosity neither the leaf's mean nor its limited slope gives. R = 1, not the 4 it was:
  /// with the ratio estimator of the direct light (direct()), whose 4 shadow rays at a near hit
  /// are exact where the hit point is fully lit, the Cornell box's raw Gouraud error at R = 1
  /// (28f35c0, vertex bounce factor then 4) is 0.0079 / 0.0081 / 0.0088 (seeds 1-3) against
  /// 0.0076 / ... / 0.0088 at R = 4 and 0.0092 / ... / 0.0109 at R = 0, the cube room's
  /// 0.0110 / 0.0111 / 0.0111 against 0.0109 / ... / 0.0109, for 0.61× and 0.66× of R = 4's
  /// rays; 14 of the Cornell box's 16 surfaces within 1 % of the reference at every seed,
  /// against 15 at R = 4.
  /// 0: always read the leaf.
  double nearHitRadius = 1;
  int nearHitLightSamples = 4;
  int nearHitBounceRays = 4;
  /// Gathered points per leaf face for the vertex fit (display/vertex_fit.h): the vertex values
  /// become the least-squares fit of the radiosity gathered over the faces and at the
  /// vertices. 0: the radiosity at each vertex. 16, not 4: the Cornell box's corrected error
  /// −20 % and its blocks' faces within 1 % in every run, for 1.3× the rays of 4 points with
  /// the precision pass.
  int fitPointsPerFace = 16;
  /// Rays per fit point (half shadow, half bounce rays; the most, with adaptiveError); 0: the
  /// vertices' lightSamples + bounceRays.
  int fitRaysPerPoint = 0;
  /// The fit points' near hits read the radiosity interpolated from the hit leaf's gathered
  /// corners instead of gathering where they land (VertexFitOptions::nearHitsFromVertices).
  /// Why: the fit's points are most of the display pass's points, and near hits were 64 % of
  /// its rays (Cornell box, default refine of 6312ffd); read off the vertices, and with the
  /// vertices' then 4× bounce rays (vertexBounceFactor), the Cornell box's default refine took
  /// 0.68× the rays for the same raw Gouraud error (docs/performance.md).
  bool fitNearHitsFromVertices = true;
  /// Mesh vertices (not test or fit points) trace this × bounceRays bounce rays. Why: a
  /// vertex's value is shared by every face around it, is a sample of all of them in the fit,
  /// and is what the fit points' near hits read; its noise costs more than a fit point's.
  /// 2: with the ratio estimator of the direct light and near-hit radius 1 (28f35c0), factor
  /// 4 gave the Cornell box's raw Gouraud 0.0079 / 0.0082 / 0.0089 (seeds 1-3) for 11.3 /
  /// 11.7 / 11.2 M rays, factor 2 0.0080 / 0.0082 / 0.0089 for 9.9 / 10.1 / 9.6 M, factor 1
  /// 0.0088 / 0.0086 / 0.0094; the cube room 0.0109 / 0.0110 / 0.0111 (28.2 M rays), 0.0109 /
  /// 0.0111 / 0.0112 (23.7 M), 0.0110 / 0.0112 / 0.0112.
  int vertexBounceFactor = 2;
  /// Irradiance caching of the indirect light for the fit's points (Ward, Rubinstein & Clear
  /// 1988): on a leaf face no wider than indirectReuse × R at each of its corners, where R is
  /// the harmonic mean distance of the corner's bounce hits (Ward's validity radius: the
  /// indirect light changes on the scale of the surfaces it comes from), a fit point traces
  /// only half its shadow rays and takes its indirect irradiance interpolated from the
  /// corners' gathered ones (PointGather::reuseIndirectFromVertices). A corner where planes
  /// meet (a concave edge) has no such value, so faces beside edges gather in full.
  /// Why: a tessellated surface (a terrain, a CAD model) has faces far smaller than the
  /// distance to what lights them indirectly, and 16 fit points × 256 bounce rays on each was
  /// most of its cost. Measured at 0.25 (binary with the switch, 2 threads, seed 1, against
  /// the default reference): the scale test's 20 000-triangle terrain 278.8 M rays in 22.1 s
  /// → 161.8 M in 12.5 s; WusonOBJ under a sky 155.4 M in 16.3 s → 100.7 M in 10.5 s, raw
  /// Gouraud 0.0230 both; the Cornell box and the cube room −10 % rays, raw Gouraud within
  /// ±1.4 % in seeds 1-3. At 0.5 the Cornell box's error rose 7 %, at 1 13 %
  /// (docs/performance.md). 0: every fit point gathers its bounce rays.
  double indirectReuse = 0.25;
  /// The precision pass (precisionPassFactors) over the vertices, the fit's points and the
  /// display refinement's test points, each set on its own: a point
  /// whose first estimate's standard error exceeds relativeError × its luminance is gathered
  /// again, afresh, with more rays. Why: the rays follow the light, so a small dark face (the
  /// side of a block facing away from the lamp) gets as many rays as a bright one, for a larger
  /// relative error. 0: one estimate per point.
  double relativeError = 0;
  /// At most this many times the first estimate's rays per point in the pass.
  int maxRayFactor = 16;
  /// The stopping rule on each point's own standard error (PointGather::adaptiveRadiosityAt):
  /// a pilot of pilotRays shadow and pilotRays bounce rays measures the point's variances,
  /// then a fresh estimate gets just the rays that bring its standard error to
  /// adaptiveError × its luminance, split between shadow and bounce rays by their spreads,
  /// at least pilotRays and at most lightSamples / bounceRays of each. Why: in smooth,
  /// fully lit or fully shadowed light a point's 512 rays buy nothing a tenth of them do not
  /// (docs/performance.md). 0: every point gets lightSamples +
  /// bounceRays (no pilot).
  double adaptiveError = 0;
  int pilotRays = 16;
  /// The pass's rays, at most, as a multiple of the first estimates' (so the gather costs at
  /// most 1 + precisionBudget times its rays, whatever the scene).
  double precisionBudget = 1;
  std::uint64_t seed = 1;
  int threads = 0;  ///< 0: all cores

  bool operator==(const VertexGatherOptions&) const = default;
};

/// Normals within 5° of each other are one plane: a tessellated curved surface (a terrain, a
/// CAD model's fillet) is gathered once per vertex, not once per facet, for an error of at
/// most 1 − cos 5° = 0.4 % in the cosine; the built-in scenes' planes meet at 90° or more.
/// Measured: docs/performance.md (tools/scale_test.sh, WusonOBJ). The display refinement's
/// test points use the same tolerance for a neighbour's value to stand for theirs.
inline const double kSamePlaneCosine = std::cos(5.0 * std::numbers::pi / 180.0);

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

/// Vertices and the display refinement's test points reuse indirect light only within this
/// share of the fit's radius (VertexGatherOptions::indirectReuse): a vertex's value is shown on
/// every face around it and read by the fit points' near hits, and a test point decides a split.
/// Measured on the Cornell box (the default reference): vertices at the full radius raised the
/// raw Gouraud error 8 % (seed 1, 0.00755 → 0.00818), test points 5.6 % (seed 3, 0.00863 →
/// 0.00911); at 0.4 neither moved it (seeds 1-3), for 16 % fewer rays on the scale test's
/// 20 000-triangle terrain and, with the test points, 7 % fewer on WusonOBJ under a sky.
inline constexpr double kNearbyReuseShare = 0.4;

/// A mesh vertex's indirect light, for reuse nearby (VertexGatherOptions::indirectReuse): the
/// irradiance H_indirect, the luminance variance of ρ·H_indirect's estimate, and the harmonic
/// mean distance of its bounce rays' hits (an escaped ray counts as infinitely far: +inf when
/// all escape); `measured` when its own bounce rays gave them, else they were interpolated
/// from measured neighbours (gatherVertices). A vertex on several planes has
/// harmonicDistance 0: nothing to reuse.
struct IndirectRecord {
  Rgb irradiance;
  double luminanceVariance = 0;
  double harmonicDistance = 0;
  Vec3 normal = Vec3::Zero();  ///< the vertex's plane
  bool measured = false;
};

/// Where p lies in leaf e's corner fan (0, k, k + 1): its three corners (corner indices,
/// 0 ≤ corner < cornerCount) and their barycentric weights (≥ 0, summing to 1; the
/// triangle that holds p best, i.e. with the largest smallest weight, negatives clamped).
struct CornerWeights {
  std::array<int, 3> corner{0, 0, 0};
  std::array<double, 3> weight{1, 0, 0};
};
CornerWeights cornerWeightsAt(const RadiosityMesh& mesh, ElementId e, const Vec3& p);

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
                           int bounceRays, std::uint64_t& rays, IndirectRecord* record = nullptr) const;
  /// From now on a near hit on a leaf takes the radiosity interpolated from the gathered
  /// values of that leaf's corners (`vertexValues`, by OpenMesh vertex; held by reference, so
  /// it must outlive the gathers) instead of gathering at the hit point: no rays. Why: the
  /// fit's points are most of the display pass's point gathers, and their near hits most of
  /// their rays; by the fit every vertex has been gathered, near hits included, and a leaf's
  /// corners say how its radiosity runs towards a contact. Not thread safe: call it before
  /// the gathers.
  void readNearHitsFromVertices(std::span<const GatherSample> vertexValues) { nearHitVertices_ = vertexValues; }
  /// From now on radiosityOnLeaf() reuses the vertices' indirect light (`records`, by OpenMesh
  /// vertex; held by reference) on leaves no wider than `radius` × each corner's
  /// harmonicDistance (VertexGatherOptions::indirectReuse). Not thread safe: call it before
  /// the gathers.
  void reuseIndirectFromVertices(std::span<const IndirectRecord> records, double radius) {
    indirectRecords_ = records;
    reuseRadius_ = radius;
  }
  /// Whether radiosityOnLeaf() reuses the corners' indirect light on leaf e.
  bool reusesIndirectOn(ElementId e) const;
  /// B at point x inside leaf e: where reusesIndirectOn(e), the direct light by maxLight / 2
  /// shadow rays and the indirect irradiance interpolated from e's corners' records (linear
  /// over its corner fan; the records' variances enter the sample's); else
  /// adaptiveRadiosityAt(x, patch of e, ...).
  GatherSample radiosityOnLeaf(const Vec3& x, ElementId e, std::uint64_t streamA, std::uint64_t streamB, int maxLight,
                               int maxBounce, double adaptiveError, std::uint64_t& rays) const;

  /// B at x with the stopping rule (VertexGatherOptions::adaptiveError > 0; else as
  /// radiosityAt with maxLight / maxBounce rays): a pilot of options.pilotRays shadow and
  /// bounce rays on streams apart from the estimate's gives each kind's per-ray variance
  /// s²_d, s²_b and the luminance L; the estimate is then gathered afresh with
  ///   n_d = s_d (s_d + s_b) / V,  n_b = s_b (s_d + s_b) / V,   V = (adaptiveError · L)²
  /// rays (the fewest rays whose variance s²_d/n_d + s²_b/n_b is V), each clamped to
  /// [pilotRays, maxLight] and [pilotRays, maxBounce]. Only the fresh estimate is kept, so its
  /// value does not depend on the choice of its ray count (unbiased given the leaves, as with
  /// fixed counts); the pilot's rays are counted in `rays` too. Pure function of
  /// (seed, streamA, streamB).
  GatherSample adaptiveRadiosityAt(const Vec3& x, std::uint32_t patch, std::uint64_t streamA, std::uint64_t streamB,
                                   int maxLight, int maxBounce, double adaptiveError, std::uint64_t& rays) const;

 private:
  /// Up to this many emitters the direct light is the ratio estimator over their closed-form
  /// unoccluded irradiance (one Lambert sum per emitter per point, about a shadow ray's cost
  /// each); beyond, the plain next-event estimate.
  static constexpr std::size_t kAnalyticEmitters = 64;
  struct Emitters {
    std::vector<std::uint32_t> patch;
    std::vector<double> cdf{0.0};  ///< cdf[k+1] − cdf[k]: power (max channel of E·A) of emitter k
    std::vector<Vec3> cornerPositions;  ///< emitter k's polygon: [corners[k], corners[k+1])
    std::vector<std::size_t> corners;
    std::span<const Vec3> polygon(std::size_t k) const {
      return std::span(cornerPositions).subspan(corners[k], corners[k + 1] - corners[k]);
    }
  };
  /// B at p on leaf e from its corners' values in nearHitVertices_ (piecewise linear over
  /// the corner fan).
  Rgb interpolatedAtCorners(ElementId e, const Vec3& p) const;
  /// H_direct and its luminance variance (of the mean), weighted by the receiver's ρ.
  void direct(const Vec3& x, const Vec3& n, const Rgb& reflectance, int count, std::uint64_t a, std::uint64_t b, Rgb& h,
              double& variance, std::uint64_t& rays) const;
  /// H_indirect over `count` cosine rays; gatherNearHits: near hits gather at the hit point
  /// (one level: the gathers there read the leaves).
  void indirect(const Vec3& x, const Vec3& n, const Rgb& reflectance, int count, std::uint64_t a, std::uint64_t b,
                bool gatherNearHits, Rgb& h, double& variance, std::uint64_t& rays, double* inverseDistanceSum = nullptr) const;

  const RadiosityMesh& mesh_;
  const Visibility& visibility_;
  VertexGatherOptions options_;
  Emitters emitters_;
  /// The leaves' solved radiosity and its slope, by element id, as they were at construction:
  /// a leaf split later (display refinement) is read through the solved leaf above it.
  struct SolvedLeaves {
    std::vector<Rgb> mean;
    std::vector<RadiosityGradient> gradient;
  };
  /// Shared, so a copy (the fit's, reading near hits off the vertices) costs no O(elements)
  /// memory.
  std::shared_ptr<const SolvedLeaves> solved_;
  /// readNearHitsFromVertices(); empty: near hits gather.
  std::span<const GatherSample> nearHitVertices_;
  /// reuseIndirectFromVertices(); empty: every point gathers its bounce rays.
  std::span<const IndirectRecord> indirectRecords_;
  double reuseRadius_ = 0;
};

/// Added to a point's second stream id for its estimate in the precision pass (fresh samples).
inline constexpr std::uint64_t kPrecisionStream = 1ull << 40;
/// Added to a point's second stream id for the stopping rule's pilot (apart from the estimate).
inline constexpr std::uint64_t kPilotStream = 1ull << 41;

/// The stopping rule's ray counts (PointGather::adaptiveRadiosityAt) from a pilot's per-ray
/// luminance variances of the direct and indirect parts and its luminance: the fewest rays
/// whose estimate has variance (relativeError · luminance)², split by the parts' standard
/// deviations, each clamped to [minRays, maxLight] / [minRays, maxBounce]. A pure function.
struct AdaptiveRays {
  int light = 0, bounce = 0;
};
AdaptiveRays adaptiveRays(double directVariancePerRay, double indirectVariancePerRay, double luminance, double relativeError,
                          int minRays, int maxLight, int maxBounce);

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
  std::uint64_t rays = 0;          ///< shadow rays + bounce rays: vertexRays + fitPointRays
  std::uint64_t vertexRays = 0;    ///< at the vertices (near hits included)
  std::uint64_t fitPointRays = 0;  ///< at the vertex fit's points
  std::size_t verticesInterpolated = 0;  ///< vertices that took their neighbours' indirect light
  std::size_t fitFacesReusing = 0;       ///< leaves whose fit points took their corners' indirect light
  double seconds = 0;
};

/// Gathers the OpenMesh vertices listed in `vertices` into out[v] (out has one entry per
/// OpenMesh vertex; others are left alone), as gatherVertexRadiosity() does for all of them,
/// in parallel (options.threads), then the precision pass over them (options.relativeError).
/// Adds the rays traced to `rays`. Throws Cancelled when `cancel` is set.
/// With `records` (one per OpenMesh vertex, or empty) each listed vertex's IndirectRecord too,
/// and with options.indirectReuse > 0 irradiance caching at the vertices themselves: the
/// listed vertices are taken in order, and one with a neighbour that is (or will be) gathered
/// in full is interpolated instead where it can be: on one plane, with at least two such
/// neighbours, every one of them on its plane, on one plane itself and within 0.4 ×
/// indirectReuse × its harmonic distance. Such a vertex traces its shadow rays only and takes the neighbours'
/// indirect irradiance weighted by Ward's 1 / ε, ε = distance / R + √(1 − n·n'); the others
/// are gathered in full. Deterministic: the choice depends on the order and on no ray. Returns
/// how many of them were interpolated.
std::size_t gatherVertices(const RadiosityMesh& mesh, const PointGather& gather, const VertexGatherOptions& options,
                    std::span<const std::uint32_t> vertices, std::span<GatherSample> out, std::uint64_t& rays,
                    const CancelToken* cancel = nullptr, std::span<IndirectRecord> records = {});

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
/// A vertex where surfaces of different planes meet (normals more than 5° apart: a box's
/// edge, not the facets of a tessellated curved surface) is evaluated once per plane and the
/// results averaged by the area of the faces on each; the
/// evaluation point is nudged 1e-3 of the way into the largest such face, so that rays towards
/// a surface meeting at the vertex hit it instead of slipping past its edge. Randomness is a
/// pure function of (seed, vertex, sample), so the result does not depend on the threads.
/// With options.fitPointsPerFace > 0 the values are then fitted (display/vertex_fit.h).
/// Checks `cancel` between blocks of vertices. Cost: V × (lightSamples + bounceRays) rays, plus
/// (nearHitLightSamples + nearHitBounceRays) per near hit (VertexGatherOptions::nearHitRadius).
std::vector<Rgb> gatherVertexRadiosity(const RadiosityMesh& mesh, const Visibility& visibility,
                                       const VertexGatherOptions& options, VertexGatherStats* stats = nullptr,
                                       const CancelToken* cancel = nullptr);

}  // namespace radmesh
