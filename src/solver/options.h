// Settings, limits and results shared by both solvers (hierarchical Monte Carlo, gathering):
// one options struct with a part per solver, the ranges validate() enforces, the statistics.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "core/rgb.h"
#include "oracle/oracle.h"

namespace radmesh {

/// The solvers: hierarchical Monte Carlo (solver/hierarchical_mc.h) and deterministic
/// gathering over links (solver/gathering.h). solve() in solver/solve.h dispatches on it.
enum class SolverKind { MonteCarlo, Gathering };

/// "hmc" or "gather": the name solverFromName accepts.
std::string_view solverName(SolverKind kind);
/// The solver called `name` ("hmc" or "gather", case-sensitive); empty for any other.
std::optional<SolverKind> solverFromName(std::string_view name);
/// Every name solverFromName accepts, in enum order.
std::span<const std::string_view> solverNames();

/// Hierarchical Monte Carlo only (solveHierarchicalMonteCarlo).
struct MonteCarloOptions {
  /// Radiosity rays of the first iteration (shooting the emitted power). Each later
  /// incremental iteration shoots rays in proportion to the unshot power that remains.
  std::uint64_t rays = 200000;
  /// Maximum incremental (unshot-power) iterations; they stop earlier once the unshot power
  /// is below unshotFraction of the emitted power.
  int iterations = 30;
  double unshotFraction = 1e-3;
  /// Regular Jacobi iterations after the incremental phase: each re-propagates the total
  /// radiosity with averagingRays() rays; their results are averaged in, weighted by their
  /// rays (the incremental phase's estimate by `rays`), which lowers the noise.
  int averagingIterations = 2;
  /// Rays per leaf element in each averaging iteration, at least: a mesh twice as fine gets
  /// twice the rays, so its leaves' noise does not grow with their number. 0: every averaging
  /// iteration shoots `rays` (a fixed budget). At the default, the Cornell box's default mesh
  /// (609 solver leaves) still shoots `rays`; the cube room's (1254) 321 000 rays.
  std::uint64_t raysPerLeaf = 256;
  /// Shoot each leaf's radiosity as a linear function (solver/linear_source.h; its slope scaled
  /// down only to stay non-negative) instead of its constant mean: a floor leaf that reaches
  /// into a shadow shoots less from its dark side, so what it lights beside that side (a
  /// block's unlit face) is not over-lit. The mean
  /// is kept exactly, so the shot power is unchanged in expectation. false: constant leaves.
  bool linearSources = true;
};

/// The rays of one averaging iteration on a mesh of `leaves` leaves: max(rays, raysPerLeaf ·
/// leaves), at most solver_limits::kMaxRays.
std::uint64_t averagingRays(const MonteCarloOptions& mc, std::size_t leaves);

/// Gathering solver only (solveGathering).
struct GatheringOptions {
  /// Jacobi stops when max over the leaves of |ΔB| / B (max channels) is at most this, or after
  /// maxIterations iterations per pass.
  double tolerance = 1e-4;
  int maxIterations = 500;
  /// At most this many refinement + solve passes (fewer once a pass refines no link).
  int passes = 8;
};

/// Settings of one solve. Defaults are the command line's defaults.
struct SolverOptions {
  Oracle oracle = MiOracle{};
  /// ε: refine when an interaction's error exceeds ε · Φ_max (Φ_max: power of the strongest
  /// emitting input patch, max RGB channel). Dimensionless. Each oracle has its own default
  /// (its defaultEpsilon member, oracle/oracle.h).
  double epsilon = MiOracle::defaultEpsilon;
  /// N: kernel samples (one shadow ray each) per oracle evaluation (smooth and mi).
  int kernelSamples = 10;
  /// Minimum element area relative to the total scene area: an element is split only if its
  /// children are at least this large.
  double minArea = 1e-5;
  /// Maximum depth of the quadtree below an input patch.
  int maxDepth = 12;
  std::uint64_t seed = 1;
  /// Worker threads (0: all cores; more than the cores are bounded to the cores).
  /// Results do not depend on it.
  int threads = 0;
  /// Element budget (all quadtree levels, input patches included) that bounds memory whatever
  /// ε, min-area, max-depth and rays say: once a split would exceed it, refinement stops (the
  /// solve goes on with the mesh it has) and SolverStats::elementBudgetReached is set. At the
  /// Cornell box's ~330 bytes per leaf, 20 million elements are at most ~7 GB.
  std::size_t maxElements = 20'000'000;
  /// With a sky (Scene::sky): cosine-distributed rays per element, from uniform points on it,
  /// whose escaping fraction estimates the element's sky irradiance H_sky (solver/sky.h). The
  /// estimate's standard error is at most B_sky / (2·sqrt(skyRays)).
  int skyRays = 256;
  MonteCarloOptions monteCarlo;
  GatheringOptions gathering;
};

/// The ranges validate() accepts, inclusive, for a settings schema to read rather than repeat.
/// kMin<Field> and kMax<Field> bound SolverOptions::<field> (or its solver part's field).
namespace solver_limits {
inline constexpr int kMinKernelSamples = 2;
inline constexpr int kMaxKernelSamples = 1024;
inline constexpr std::uint64_t kMinRays = 1;
inline constexpr std::uint64_t kMaxRays = 10'000'000'000ull;
inline constexpr int kMinIterations = 1;
inline constexpr int kMaxIterations = 1000;
inline constexpr int kMinAveragingIterations = 0;
inline constexpr int kMaxAveragingIterations = 1000;
/// MonteCarloOptions::raysPerLeaf: 0 is a fixed budget; 1e6 per leaf is far past any use.
inline constexpr std::uint64_t kMinRaysPerLeaf = 0;
inline constexpr std::uint64_t kMaxRaysPerLeaf = 1'000'000;
/// Relative to the total scene area. It bounds the element count: at most 1/minArea leaves,
/// so 1e-8 means at most 1e8 leaves (≈ 20 GB).
inline constexpr double kMinMinArea = 1e-8;
inline constexpr double kMaxMinArea = 1;
inline constexpr int kMinMaxDepth = 0;
inline constexpr int kMaxMaxDepth = 24;
/// 0 means all cores.
inline constexpr int kMinThreads = 0;
inline constexpr int kMaxThreads = 1024;
/// Element ids are 32-bit; the children of a split are 4 consecutive ids.
inline constexpr std::size_t kMinMaxElements = 1;
inline constexpr std::size_t kMaxMaxElements = 0xFFFFFFF0ull;
/// Sky rays per element: at 1e6 a leaf's estimate is exact to 5e-4 of B_sky, far below any
/// other noise, and 4 children of a split already cost 4e6 rays.
inline constexpr int kMinSkyRays = 1;
inline constexpr int kMaxSkyRays = 1'000'000;
/// GatheringOptions::maxIterations and ::passes (tolerance and unshotFraction are in (0, 1)).
inline constexpr int kMinGatherIterations = 1;
inline constexpr int kMaxGatherIterations = 100000;
inline constexpr int kMinGatherPasses = 1;
inline constexpr int kMaxGatherPasses = 1000;
/// Rays per vertex of the vertex gather (display/vertex_gather.h); 0 turns it off (vertex
/// values are then area-weighted averages of the leaves around them). The direct-light half
/// is bounded by its stratum table (1024).
inline constexpr int kMinVertexRays = 0;
inline constexpr int kMaxVertexRays = 2048;
}  // namespace solver_limits

/// Checks options against solver_limits (ε must be positive and finite) and throws
/// SettingError (core/error.h) naming the setting by its schema key: eps, samples, rays,
/// iterations, average, rays_per_leaf, min_area, max_depth, threads, max_elements, sky_rays, unshot_fraction,
/// gather_tolerance, gather_iterations, gather_passes. Both solvers call it first.
void validate(const SolverOptions& options);

/// Counters and timings of a solve, for the summary and the JSON report.
struct SolverStats {
  std::uint64_t radiosityRays = 0;
  std::uint64_t oracleEvaluations = 0;
  std::uint64_t oracleShadowRays = 0;
  std::uint64_t splits = 0;
  std::uint64_t leaves = 0;
  double bytesPerLeaf = 0;  ///< mesh + solver arrays per leaf element (excludes transient buffers)
  int iterations = 0;
  double threshold = 0;      ///< ε · Φ_max (a power), or ε · E_max for the radiosity-valued smooth oracle
  int threads = 0;           ///< worker threads used
  double secondsTrace = 0;   ///< radiosity rays (Embree closest hits)
  double secondsOracle = 0;  ///< oracle evaluations (kernel samples, shadow rays)
  double secondsRefine = 0;  ///< descent, splits, deposits, push-pull
  double secondsTotal = 0;
  double emittedPower = 0;            ///< Σ A·E (max channel)
  double unshotPowerLeft = 0;         ///< unshot power left at the end of the incremental phase
  bool elementBudgetReached = false;  ///< refinement stopped at SolverOptions::maxElements
  std::uint64_t links = 0;            ///< gathering solver: links at the end (0 for Monte Carlo)
  /// Gathering solver: links the oracle accepted, and how many of them were then spread over
  /// the parts of their (since split) source, each re-casting its N form-factor rays; so
  /// links = linksAccepted − linksSpreadOverSourceParts + the part links.
  std::uint64_t linksAccepted = 0;
  std::uint64_t linksSpreadOverSourceParts = 0;
  /// With a sky: rays traced to estimate the elements' sky irradiance (also counted in
  /// radiosityRays), and the first-bounce power the sky brings, Σ A·ρ·H_sky over the leaves
  /// as they were first lit (max channel); 0 when no sky ray escaped (a closed scene).
  std::uint64_t skyRays = 0;
  double skyPower = 0;
};

/// Progress report: (iteration done, iterations planned at most, leaves so far).
using ProgressCallback = std::function<void(int iteration, int maxIterations, std::size_t leaves)>;

/// The solution: per-element radiosity B (linear, all levels, leaves are what is displayed).
struct Solution {
  std::vector<Rgb> radiosity;
  SolverStats stats;
};

}  // namespace radmesh
