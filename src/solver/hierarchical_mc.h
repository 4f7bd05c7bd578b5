// Hierarchical Monte Carlo radiosity (Bekaert et al. 1998): stochastic Jacobi shooting with
// per-ray hierarchical refinement driven by a pluggable oracle, and push-pull.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/rgb.h"
#include "mesh/radiosity_mesh.h"
#include "oracle/oracle.h"
#include "visibility/visibility.h"

namespace radmesh {

/// Settings of one solve. Defaults are the command line's defaults.
struct SolverOptions {
  Oracle oracle = MiOracle{};
  /// ε: refine when an interaction's error exceeds ε · Φ_max (Φ_max: power of the strongest
  /// emitting input patch, max RGB channel). Dimensionless. RenderPark's default is 5e-4.
  double epsilon = 5e-4;
  /// N: kernel samples (one shadow ray each) per oracle evaluation (smooth and mi).
  int kernelSamples = 10;
  /// Radiosity rays of the first iteration (shooting the emitted power). Each later
  /// incremental iteration shoots rays in proportion to the unshot power that remains.
  std::uint64_t rays = 200000;
  /// Maximum incremental (unshot-power) iterations; they stop earlier once the unshot power
  /// is below unshotFraction of the emitted power.
  int iterations = 30;
  double unshotFraction = 1e-3;
  /// Regular Jacobi iterations after the incremental phase: each re-propagates the total
  /// radiosity with `rays` rays; their results are averaged in, which lowers the noise.
  int averagingIterations = 2;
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
  /// Gathering solver only (solver/gathering.h): Jacobi stops when max |ΔB| / max B over the
  /// leaves (max channel) is at most this, or after gatherMaxIterations iterations per pass;
  /// at most gatherPasses refinement + solve passes (fewer once a pass refines no link).
  double gatherTolerance = 1e-4;
  int gatherMaxIterations = 500;
  int gatherPasses = 8;
};

/// Counters and timings of a solve, for the summary and the JSON report.
struct SolverStats {
  std::uint64_t radiosityRays = 0;
  std::uint64_t oracleEvaluations = 0;
  std::uint64_t oracleShadowRays = 0;
  std::uint64_t splits = 0;
  std::uint64_t leaves = 0;
  double bytesPerLeaf = 0;    ///< mesh + solver arrays per leaf element (excludes transient buffers)
  int iterations = 0;
  double threshold = 0;       ///< ε · Φ_max (a power), or ε · E_max for the radiosity-valued smooth oracle
  int threads = 0;            ///< worker threads used
  double secondsTrace = 0;    ///< radiosity rays (Embree closest hits)
  double secondsOracle = 0;   ///< oracle evaluations (kernel samples, shadow rays)
  double secondsRefine = 0;   ///< descent, splits, deposits, push-pull
  double secondsTotal = 0;
  double emittedPower = 0;    ///< Σ A·E (max channel)
  double unshotPowerLeft = 0; ///< unshot power left at the end of the incremental phase
  bool elementBudgetReached = false;  ///< refinement stopped at SolverOptions::maxElements
  std::uint64_t links = 0;    ///< gathering solver: accepted links at the end (0 for Monte Carlo)
};

/// Progress report: (iteration done, iterations planned at most, leaves so far).
using ProgressCallback = std::function<void(int iteration, int maxIterations, std::size_t leaves)>;

/// The solution: per-element radiosity B (linear, all levels, leaves are what is displayed).
struct Solution {
  std::vector<Rgb> radiosity;
  SolverStats stats;
};

/// Solves the radiosity of mesh's scene, refining mesh in place. Deterministic: the same
/// options (seed included) give the same mesh and radiosity for any thread count.
/// Throws std::invalid_argument for settings out of range.
Solution solveHierarchicalMonteCarlo(RadiosityMesh& mesh, const Visibility& visibility,
                                     const SolverOptions& options, const ProgressCallback& progress = {});

/// Default ε of each oracle: their errors differ in scale (the MI bracket is smaller than
/// the power oracle's form factor, the classic error is a radiosity), so one ε would give very
/// different meshes. These give the Cornell box 750–900 leaves with the default rays:
/// power 5e-4 (RenderPark's default), mi 1e-4, smooth 1e-3.
double defaultEpsilon(const Oracle& oracle);

/// Checks options and throws std::invalid_argument with a message naming the bad setting.
void validate(const SolverOptions& options);

}  // namespace radmesh
