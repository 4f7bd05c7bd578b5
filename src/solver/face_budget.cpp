// Face budget: safeguarded log–log secant search of ε for at most N faces.
#include "solver/face_budget.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace radmesh {
namespace {

/// Slope α of faces ≈ c·ε^−α through two trials, or 0 when unusable (same ε, or faces that do
/// not fall as ε grows, which noise or saturation can produce).
double powerLawSlope(const FaceBudgetTrial& a, const FaceBudgetTrial& b) {
  const double dx = std::log(b.epsilon) - std::log(a.epsilon);
  if (std::abs(dx) < 1e-12) return 0;
  const double dy =
      std::log(std::max<double>(1, static_cast<double>(b.faces))) - std::log(std::max<double>(1, static_cast<double>(a.faces)));
  const double alpha = -dy / dx;
  // Outside this range the fit is noise (flat) or a jump; bisection/fixed steps are safer.
  return alpha >= 0.05 && alpha <= 5 ? alpha : 0;
}

/// log ε at which the power law through `from` with slope alpha reaches `aim` faces.
double logEpsilonFor(const FaceBudgetTrial& from, double alpha, double aim) {
  return std::log(from.epsilon) - (std::log(aim) - std::log(std::max<double>(1, static_cast<double>(from.faces)))) / alpha;
}

}  // namespace

FaceBudgetResult findFaceBudgetEpsilon(const FaceBudgetOptions& options, const std::function<std::size_t(double epsilon)>& solve,
                                       const FaceBudgetBestCallback& onBest) {
  if (options.target < 1) throw std::invalid_argument("face budget: the most faces must be at least 1");
  if (!(options.minEpsilon > 0) || !(options.maxEpsilon > options.minEpsilon))
    throw std::invalid_argument("face budget: need 0 < minEpsilon < maxEpsilon");
  if (!(options.initialEpsilon >= options.minEpsilon && options.initialEpsilon <= options.maxEpsilon))
    throw std::invalid_argument("face budget: the first eps " + std::to_string(options.initialEpsilon) + " is outside [" +
                                std::to_string(options.minEpsilon) + ", " + std::to_string(options.maxEpsilon) + "]");
  if (options.maxTrials < 1) throw std::invalid_argument("face budget: need at least one trial");
  if (!(options.tolerance >= 0 && options.tolerance < 1)) throw std::invalid_argument("face budget: tolerance must be in [0, 1)");

  const double target = static_cast<double>(options.target);
  // Aim at the middle of the acceptance window [(1 − tol)·N, N]: aiming at N itself would make
  // half of the noisy landings infeasible.
  const double aim = std::max(1.0, target * (1 - options.tolerance / 2));
  const double logMin = std::log(options.minEpsilon), logMax = std::log(options.maxEpsilon);
  // Steps while no bracket exists: at least a factor 2 (progress), at most 100 (a bad fit must
  // not jump to the end of the range); a factor 10 when no fit is available.
  const double minStep = std::log(2.0), maxStep = std::log(100.0), defaultStep = std::log(10.0);

  FaceBudgetResult result;
  std::optional<std::size_t> lo, hi;  // trial indices: lo has too many faces, hi is feasible
  // Which end the last two bracketed trials replaced (−1 lo, +1 hi, 0 none): a fit that keeps
  // moving the same end converges slowly (a staircase-shaped count), so then bisect instead.
  int lastMoved = 0, movedBefore = 0;
  double logEps = std::log(options.initialEpsilon);
  while (static_cast<int>(result.trials.size()) < options.maxTrials) {
    // Clamped: exp(log(x)) can land one ulp outside the range.
    const double epsilon = std::clamp(std::exp(logEps), options.minEpsilon, options.maxEpsilon);
    const std::size_t faces = solve(epsilon);
    const std::size_t index = result.trials.size();
    result.trials.push_back({epsilon, faces});
    const bool bracketed = lo && hi;
    movedBefore = lastMoved;
    lastMoved = bracketed ? (faces <= options.target ? 1 : -1) : 0;
    if (faces <= options.target) {
      hi = index;
      if (!result.best || faces > result.trials[*result.best].faces) {
        result.best = index;
        if (onBest) onBest(index);
      }
    } else {
      lo = index;
    }
    if (result.best && static_cast<double>(result.trials[*result.best].faces) >= (1 - options.tolerance) * target) break;

    const FaceBudgetTrial& last = result.trials.back();
    const FaceBudgetTrial* previous = index > 0 ? &result.trials[index - 1] : nullptr;
    if (!hi) {
      // Only too many faces so far: grow ε.
      const double here = std::log(last.epsilon);
      if (here >= logMax) break;
      const double alpha = previous ? powerLawSlope(*previous, last) : 0;
      const double step = alpha > 0 ? std::clamp(logEpsilonFor(last, alpha, aim) - here, minStep, maxStep) : defaultStep;
      logEps = std::min(here + step, logMax);
    } else if (!lo) {
      // Only feasible so far: shrink ε, unless the mesh no longer grows (min-area or
      // max-depth bound it): a tenfold smaller ε adding under tolerance/4 of the faces.
      const double here = std::log(last.epsilon);
      if (here <= logMin) break;
      if (previous && std::log(previous->epsilon) - here >= std::log(10.0) - 1e-9 &&
          static_cast<double>(last.faces) <= static_cast<double>(previous->faces) * (1 + options.tolerance / 4))
        break;
      const double alpha = previous ? powerLawSlope(*previous, last) : 0;
      const double step = alpha > 0 ? std::clamp(here - logEpsilonFor(last, alpha, aim), minStep, maxStep) : defaultStep;
      logEps = std::max(here - step, logMin);
    } else {
      // Bracketed: only sample strictly inside (lo, hi), so a noisy answer can only narrow it.
      const FaceBudgetTrial& a = result.trials[*lo];
      const FaceBudgetTrial& b = result.trials[*hi];
      const double la = std::log(a.epsilon), lb = std::log(b.epsilon);
      if (lb - la < 1e-3) break;  // the bracket is below the noise: more solves only repeat it
      const double alpha = powerLawSlope(a, b);
      double t = 0.5;  // bisection of log ε
      const bool stalled = lastMoved != 0 && lastMoved == movedBefore;
      if (alpha > 0 && !stalled) t = std::clamp((logEpsilonFor(a, alpha, aim) - la) / (lb - la), 0.1, 0.9);
      logEps = la + t * (lb - la);
    }
  }
  return result;
}

}  // namespace radmesh
