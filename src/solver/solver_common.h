// Pieces both solvers share: refinement threshold, element-pair keys, the
// solver-wide split limits (min area, max depth, element budget). Internal to the solver module.
#pragma once

#include <algorithm>
#include <cstdint>
#include <variant>

#include "core/threads.h"
#include "mesh/radiosity_mesh.h"
#include "oracle/oracle.h"
#include "solver/options.h"
#include "solver/sky.h"

namespace radmesh::solver_detail {

/// ε·Φ_max for the power-valued oracles (power, mi); ε·E_max, the radiosity of that same
/// strongest source, for the classic oracle, whose error is a radiosity; ε·(total scene area)
/// for the uniform baseline, whose error is an element area. The strongest source is the
/// strongest emitting patch, or with a sky the patch the sky lights most (strongestSource in
/// solver/sky.h).
inline double refinementThreshold(const Scene& scene, const SolverOptions& options, const SourceScale& strongest) {
  switch (std::visit([](const auto& o) { return o.errorUnit; }, options.oracle)) {
    case ErrorUnit::Radiosity:
      return options.epsilon * strongest.radiosity;
    case ErrorUnit::Area:
      return options.epsilon * scene.totalArea();
    case ErrorUnit::Power:
      break;
  }
  return options.epsilon * strongest.power;
}

/// Whether the oracle needs kernel samples (shadow rays) per evaluation.
inline bool needsKernelSamples(const SolverOptions& options) {
  return std::visit([](const auto& o) { return o.needsKernelSamples; }, options.oracle);
}

/// Key of an ordered (receiver, source) element pair.
inline std::uint64_t pairKey(ElementId receiver, ElementId source) {
  return (static_cast<std::uint64_t>(receiver) << 32) | source;
}

/// The limits that hold for every oracle and both solvers: an element may be split when it is
/// above the maximum depth, each of its children would be at least the minimum area (relative to the
/// scene area, here made absolute), and the four new elements fit the element budget.
class RefinementLimits {
 public:
  RefinementLimits(const RadiosityMesh& mesh, const SolverOptions& options)
      : minArea_(options.minArea * mesh.scene().totalArea()), maxDepth_(options.maxDepth), maxElements_(options.maxElements) {}

  /// Whether e may be split: false for every element once the budget is reached.
  bool splittable(const RadiosityMesh& mesh, ElementId e) const {
    return !budgetReached_ && mesh.depth(e) < maxDepth_ && mesh.childrenAtLeast(e, minArea_);
  }
  /// The oracle's view of the pair's limits (for decideRefinement).
  SplitLimits splitLimits(const RadiosityMesh& mesh, ElementId receiver, ElementId source) const {
    return {splittable(mesh, receiver), splittable(mesh, source)};
  }
  /// Whether one more split fits the element budget; once one does not, budgetReached() holds
  /// for the rest of the solve. Call serially, in a fixed (element-id) order, right before each
  /// split, so where the budget stops refinement does not depend on the threads.
  bool admitSplit(const RadiosityMesh& mesh) {
    if (mesh.elementCount() + 4 > maxElements_) budgetReached_ = true;
    return !budgetReached_;
  }
  /// SolverOptions::maxElements stopped a split: no more splits.
  bool budgetReached() const { return budgetReached_; }

 private:
  double minArea_;  ///< absolute, world units²
  int maxDepth_;
  std::size_t maxElements_;
  bool budgetReached_ = false;
};

}  // namespace radmesh::solver_detail
