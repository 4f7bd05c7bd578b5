// Face budget: finds the refinement threshold ε whose mesh has at most N faces, as close to N as
// a bounded number of solves allows. Independent of the solver: it drives a "solve(ε) → faces"
// callable, so any solver (or a fake in tests) plugs in.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <vector>

#include "oracle/oracle.h"

namespace radmesh {

/// Settings of the ε search. Defaults suit the hierarchical Monte Carlo solver.
struct FaceBudgetOptions {
  /// N: the most faces (leaves) allowed. Must be ≥ 1.
  std::size_t target = 0;
  /// First ε tried (e.g. the oracle's default or the user's --eps). Must be in [minEpsilon, maxEpsilon].
  double initialEpsilon = MiOracle::defaultEpsilon;
  /// The search never leaves [minEpsilon, maxEpsilon]; below it the mesh is limited by
  /// min-area/max-depth anyway, above it nothing refines.
  double minEpsilon = 1e-12;
  double maxEpsilon = 1e3;
  /// Most solves (each is a full solve, so this bounds the cost: at most maxTrials solves).
  int maxTrials = 12;
  /// Stop as soon as a trial has between (1 − tolerance)·N and N faces.
  double tolerance = 0.02;
};

/// One solve of the search.
struct FaceBudgetTrial {
  double epsilon = 0;
  std::size_t faces = 0;
};

/// What the search found.
struct FaceBudgetResult {
  /// Every solve in order.
  std::vector<FaceBudgetTrial> trials;
  /// Index into trials of the feasible trial (faces ≤ N) with the most faces (the first such
  /// on ties); empty when no trial was feasible.
  std::optional<std::size_t> best;
};

/// Receives the trial index of a solve that has just become the best feasible trial, so the
/// caller can keep that solve's result (and drop the previous best) instead of solving again.
using FaceBudgetBestCallback = std::function<void(std::size_t trialIndex)>;

/// Searches ε so that solve(ε) returns at most options.target faces, as close to it as it gets.
/// Faces decrease as ε grows, but only roughly (Monte Carlo noise): the search keeps a bracket
/// [ε_lo (too many faces), ε_hi (feasible)] and only samples inside it, so noise can never make
/// the bracket inconsistent; it steps with a power-law fit (faces ≈ c·ε^−α) in log–log space,
/// safeguarded to stay inside the bracket (bisection of log ε when the fit is unusable). The
/// best feasible trial is kept whatever its position. Stops when the best is within tolerance
/// below N, after maxTrials solves, or when the bracket is narrower than 0.1 % (noise floor)
/// or hits [minEpsilon, maxEpsilon].
/// Cost: at most maxTrials calls of solve. Throws std::invalid_argument for bad options;
/// exceptions from solve propagate.
FaceBudgetResult findFaceBudgetEpsilon(const FaceBudgetOptions& options, const std::function<std::size_t(double epsilon)>& solve,
                                       const FaceBudgetBestCallback& onBest = {});

}  // namespace radmesh
