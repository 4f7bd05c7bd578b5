// Pieces both solvers share: thread count, refinement threshold, element-pair keys, the
// solver-wide split limits. Internal to the solver module.
#pragma once

#include <algorithm>
#include <cstdint>
#include <thread>
#include <variant>

#include "mesh/radiosity_mesh.h"
#include "solver/hierarchical_mc.h"

namespace radmesh::solver_detail {

/// Threads actually used: the request, bounded by the cores (more would only add overhead;
/// the result is the same either way). 0 means all cores.
inline int workerThreads(int requested) {
  const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  return requested <= 0 ? cores : std::min(requested, cores);
}

/// ε·Φ_max for the power-valued oracles (power, mi); ε·E_max, the radiosity of that same
/// strongest emitter, for the classic oracle, whose error is a radiosity.
inline double refinementThreshold(const Scene& scene, const SolverOptions& options) {
  const bool errorIsRadiosity = std::visit([](const auto& o) { return o.errorIsRadiosity; }, options.oracle);
  return options.epsilon * (errorIsRadiosity ? scene.strongestEmitterRadiosity() : scene.strongestEmitterPower());
}

/// Whether the oracle needs kernel samples (shadow rays) per evaluation.
inline bool needsKernelSamples(const SolverOptions& options) {
  return std::visit([](const auto& o) { return o.needsKernelSamples; }, options.oracle);
}

/// Key of an ordered (receiver, source) element pair.
inline std::uint64_t pairKey(ElementId receiver, ElementId source) {
  return (static_cast<std::uint64_t>(receiver) << 32) | source;
}

/// Solver-wide limit: an element may be split when it is above the maximum depth and its
/// children would be at least minArea (absolute, world units²).
inline bool withinSplitLimits(const RadiosityMesh& mesh, ElementId e, int maxDepth, double minArea) {
  return mesh.depth(e) < maxDepth && mesh.area(e) * 0.25 >= minArea;
}

}  // namespace radmesh::solver_detail
