// Deterministic hierarchical radiosity (Hanrahan, Salzman, Aupperle 1991): links refined by
// the same oracles as the Monte Carlo solver, Jacobi gathering over the links, push-pull.
#pragma once

#include <cstdint>
#include <vector>

#include "core/cancel.h"
#include "mesh/radiosity_mesh.h"
#include "solver/options.h"
#include "visibility/visibility.h"

namespace radmesh {

/// One accepted link: the receiver gathers F · B_source (RGB) per unit area.
struct GatherLink {
  ElementId receiver = kNoElement;
  ElementId source = kNoElement;
  /// F_ij from N fresh samples drawn after the oracle accepted the link, independent of its
  /// decision (InteractionSampler::sampleFormFactor: Lambert's F per receiver point times the
  /// visibility of a paired source point). Dimensionless.
  double formFactor = 0;
  /// The variance of formFactor from its samples' spread (s²/N). The part links that one
  /// accepted link was spread over (SolverStats::linksSpreadOverSourceParts; same receiver and
  /// sampledSource) share its samples, and their errors sum to its error: each carries the
  /// accepted link's variance times (its share of F)², so their σ add up to the accepted
  /// link's σ (errors taken as proportional to the shares).
  double formFactorVariance = 0;
  /// The source of the accepted link whose samples gave formFactor: `source` itself, or the
  /// element it is a part of.
  ElementId sampledSource = kNoElement;
  /// The oracle's error for B_j = 1 (all three oracles are linear in B_j, eq. 1, 2, 15), so
  /// a refinement pass re-checks the link against a new B_j without new shadow rays.
  double errorPerRadiosity = 0;
};

/// Most input patches the initial all-pairs linking accepts: P² candidate pairs cost P²
/// facing tests and about P²·N shadow rays, so 20 000 patches (4e8 pairs) is already hours.
inline constexpr std::size_t kMaxGatheringPatches = 20000;

/// Solves mesh's scene by hierarchical radiosity with gathering, refining mesh in place.
///
/// Links start between every pair of input patches that face each other (a corner or the
/// centroid of each in front of the other's plane). A new link (i, j) draws N stratified point
/// pairs with one shadow ray each (the interaction sampler both solvers share, one sample
/// stream per pair for the whole solve): the kernel samples G_k give the oracle's query and
/// the form factor F_ij = A_j·Ḡ. The power
/// oracle judges with the unoccluded disc estimate F̃ instead, and the samples are drawn only
/// for links it accepts (they still carry the transport). When the oracle's error exceeds the
/// threshold (ε·Φ_max; ε·E_max for the smooth oracle), the larger splittable element is split
/// (same limits as solveHierarchicalMonteCarlo: min area relative to the scene area, max depth,
/// the element budget maxElements) and the link is replaced by four links to or from its
/// children, recursively. Once a split would exceed maxElements no element is split any more,
/// the links are accepted as they are and stats.elementBudgetReached is set.
/// Then Jacobi gathering: H_i = Σ_links F_ij B_j, pushed down (added along the path), leaf
/// B = E + ρ·(H_sky + H), area-weighted pull; until max |ΔB| / max B over the leaves (max channel) is at
/// most options.gathering.tolerance, or options.gathering.maxIterations iterations. Refinement
/// passes (every link re-checked with the current B_j, "BF refinement") and solves alternate, at
/// most options.gathering.passes times, until a pass refines no link. Then every link whose
/// source was split meanwhile, and whose B varies over it by more than 1 %, is spread over the
/// source's parts (its form factor split by Lambert's F from the same receiver points; the
/// total is unchanged) and Jacobi runs once more: a coarse link no longer gathers the source's
/// area-mean B where the receiver sees some parts more than others.
/// With a sky (Scene::sky), H_sky is each element's sky irradiance (solver/sky.h: skyRays
/// escaping rays per element, the patches' before the first links, each new child's when it is
/// made): a constant source term, like E.
///
/// Options used: oracle, epsilon, kernelSamples, minArea, maxDepth, maxElements, seed, threads,
/// skyRays and options.gathering; options.monteCarlo is ignored (but validated).
/// Stats: oracleEvaluations counts fresh link evaluations (a re-check of a stored link's error
/// against a new B_j costs no ray and is not counted); oracleShadowRays all shadow rays cast
/// for kernel samples (they also give the form factors: the transport costs no other ray);
/// radiosityRays the sky rays (0 without a sky; also in skyRays); iterations the Jacobi iterations of all passes; links the
/// accepted links at the end; secondsOracle the kernel sampling (shadow rays); secondsRefine link bookkeeping, splits, gathering
/// and push-pull; unshotPowerLeft the last iteration's max |ΔB| times the scene area (a bound on the power still changing). The
/// progress callback is called after each pass: (pass, gathering.passes, leaves). If cancel is not null, it is checked between
/// refinement rounds and Jacobi iterations (throws Cancelled).
///
/// Deterministic: a pure function of the options (seed included) for any thread count. Link
/// evaluations run in parallel in rounds over a fixed list, splits are applied serially in
/// element-id order, and each receiver gathers its links in a fixed order.
/// Throws SettingError for settings out of range, std::runtime_error for a scene of
/// more than kMaxGatheringPatches patches. If links is not null it receives the final links,
/// sorted by (receiver, source).
Solution solveGathering(RadiosityMesh& mesh, const Visibility& visibility, const SolverOptions& options,
                        const ProgressCallback& progress = {}, const CancelToken* cancel = nullptr,
                        std::vector<GatherLink>* links = nullptr);

}  // namespace radmesh
