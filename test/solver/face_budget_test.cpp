// Tests of the face-budget ε search: fake monotone, noisy, saturating and impossible "solvers",
// option checks, and one real small hierarchical Monte Carlo solve.
#include "solver/face_budget.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "scene/obj_reader.h"
#include "solver/hierarchical_mc.h"

namespace radmesh {
namespace {

/// faces = c·ε^−α, rounded, clamped to [floor, cap]: the shape of a real solve's leaf count.
struct PowerLaw {
  double c = 20, alpha = 0.7;
  double floor = 6, cap = 1e7;
  double noise = 0;  ///< relative amplitude of a deterministic pseudo-noise
  int calls = 0;
  std::size_t operator()(double eps) {
    ++calls;
    double f = c * std::pow(eps, -alpha);
    if (noise > 0) {
      // A hash of ε's bits in [−1, 1]: deterministic like a seeded solve, but not monotone.
      std::uint64_t bits;
      std::memcpy(&bits, &eps, sizeof bits);
      bits ^= bits >> 33;
      bits *= 0xff51afd7ed558ccdULL;
      bits ^= bits >> 33;
      f *= 1 + noise * (static_cast<double>(bits % 2001) / 1000.0 - 1);
    }
    return static_cast<std::size_t>(std::llround(std::clamp(f, floor, cap)));
  }
};

/// Invariants of every result: best is the feasible trial with the most faces, no more trials
/// than allowed.
void expectConsistent(const FaceBudgetResult& r, const FaceBudgetOptions& o) {
  EXPECT_LE(r.trials.size(), static_cast<std::size_t>(o.maxTrials));
  std::optional<std::size_t> best;
  for (std::size_t i = 0; i < r.trials.size(); ++i) {
    EXPECT_GE(r.trials[i].epsilon, o.minEpsilon);
    EXPECT_LE(r.trials[i].epsilon, o.maxEpsilon);
    if (r.trials[i].faces <= o.target && (!best || r.trials[i].faces > r.trials[*best].faces)) best = i;
  }
  EXPECT_EQ(r.best, best);
}

TEST(FaceBudget, MonotoneSolverLandsWithinTwoPercentBelowTarget) {
  for (double initial : {1e-4, 1e-1, 1e-8}) {
    PowerLaw solver;
    FaceBudgetOptions o;
    o.target = 1000;
    o.initialEpsilon = initial;
    std::optional<std::size_t> reported;
    const FaceBudgetResult r = findFaceBudgetEpsilon(o, std::ref(solver), [&](std::size_t i) { reported = i; });
    expectConsistent(r, o);
    ASSERT_TRUE(r.best) << "from eps " << initial;
    EXPECT_EQ(reported, r.best);  // the callback's last call names the final best
    EXPECT_LE(r.trials[*r.best].faces, 1000u);
    EXPECT_GE(r.trials[*r.best].faces, 980u) << "from eps " << initial << " after " << r.trials.size() << " trials";
    EXPECT_EQ(solver.calls, static_cast<int>(r.trials.size()));
    // A noise-free power law is fitted exactly by the secant: far fewer than 12 solves.
    EXPECT_LE(r.trials.size(), 5u) << "from eps " << initial;
  }
}

TEST(FaceBudget, FirstTrialInsideTheWindowIsTheOnlyOne) {
  PowerLaw solver;
  FaceBudgetOptions o;
  o.target = 1000;
  o.initialEpsilon = std::pow(20.0 / 990.0, 1 / 0.7);  // c·ε^−α = 990
  const FaceBudgetResult r = findFaceBudgetEpsilon(o, std::ref(solver));
  ASSERT_EQ(r.trials.size(), 1u);
  EXPECT_EQ(r.best, 0u);
  EXPECT_EQ(r.trials[0].faces, 990u);
}

TEST(FaceBudget, NoisySolverKeepsTheBestFeasibleTrial) {
  for (double noise : {0.01, 0.05}) {
    PowerLaw solver;
    solver.noise = noise;
    FaceBudgetOptions o;
    o.target = 5000;
    const FaceBudgetResult r = findFaceBudgetEpsilon(o, std::ref(solver));
    expectConsistent(r, o);
    ASSERT_TRUE(r.best);
    EXPECT_LE(r.trials[*r.best].faces, o.target);
    // Once the bracket is as narrow as the noise allows, its feasible end has a noise-free
    // count ≥ N/(1+noise) and so a noisy count ≥ N·(1−noise)/(1+noise): 0.98 N for 1 %, 0.905 N
    // for 5 %. Anything lower means the search wandered.
    EXPECT_GE(static_cast<double>(r.trials[*r.best].faces), o.target * (1 - noise) / (1 + noise) - 1) << "noise " << noise;
  }
}

TEST(FaceBudget, SaturatedMeshStopsEarlyWithTheLargestMesh) {
  // min-area/max-depth cap the mesh at 800 faces: a budget of 5000 cannot be approached, and the
  // search must notice after a tenfold smaller ε gains nothing instead of spending 12 solves.
  PowerLaw solver;
  solver.cap = 800;
  FaceBudgetOptions o;
  o.target = 5000;
  const FaceBudgetResult r = findFaceBudgetEpsilon(o, std::ref(solver));
  expectConsistent(r, o);
  ASSERT_TRUE(r.best);
  EXPECT_EQ(r.trials[*r.best].faces, 800u);
  EXPECT_LT(r.trials.size(), 12u);
}

TEST(FaceBudget, ImpossibleBudgetHasNoBestAndStaysInRange) {
  PowerLaw solver;
  solver.floor = 100;  // the unrefined scene already has 100 patches
  FaceBudgetOptions o;
  o.target = 50;
  o.maxEpsilon = 10;
  const FaceBudgetResult r = findFaceBudgetEpsilon(o, std::ref(solver));
  expectConsistent(r, o);
  EXPECT_FALSE(r.best);
  EXPECT_DOUBLE_EQ(r.trials.back().epsilon, 10.0);  // it went all the way to maxEpsilon, then stopped
}

TEST(FaceBudget, RejectsBadOptions) {
  PowerLaw solver;
  FaceBudgetOptions o;
  o.target = 0;
  EXPECT_THROW(findFaceBudgetEpsilon(o, std::ref(solver)), std::invalid_argument);
  o.target = 10;
  o.initialEpsilon = 1e6;
  EXPECT_THROW(findFaceBudgetEpsilon(o, std::ref(solver)), std::invalid_argument);
  o.initialEpsilon = 1e-4;
  o.maxTrials = 0;
  EXPECT_THROW(findFaceBudgetEpsilon(o, std::ref(solver)), std::invalid_argument);
  EXPECT_EQ(solver.calls, 0);
}

TEST(FaceBudget, RealSolveOfParallelSquares) {
  const Scene scene = readObj(std::string(RADMESH_DATA_DIR) + "/scenes/parallel_squares.obj");
  const Visibility visibility(scene);
  SolverOptions s;
  s.oracle = MiOracle{};
  s.monteCarlo.rays = 20000;
  s.monteCarlo.averagingIterations = 0;
  s.threads = 1;
  auto leavesAt = [&](double eps) {
    RadiosityMesh mesh(scene);
    SolverOptions t = s;
    t.epsilon = eps;
    solveHierarchicalMonteCarlo(mesh, visibility, t);
    return mesh.leafCount();
  };
  FaceBudgetOptions o;
  o.target = 300;
  o.initialEpsilon = defaultEpsilon(s.oracle);
  const FaceBudgetResult r = findFaceBudgetEpsilon(o, leavesAt);
  expectConsistent(r, o);
  ASSERT_TRUE(r.best);
  std::string listing;  // for failure messages
  for (const auto& t : r.trials) listing += " (" + std::to_string(t.epsilon) + ", " + std::to_string(t.faces) + ")";
  const FaceBudgetTrial best = r.trials[*r.best];
  EXPECT_LE(best.faces, 300u);
  // The solver's leaf counts span 2 .. thousands over this ε range, so a search that works
  // gets well into the budget (a bracket of real solves, not the unrefined two patches).
  EXPECT_GE(best.faces, 150u) << "trials (eps, faces):" << listing;
  // Reusing the best trial's mesh is only right if a solve is a pure function of ε: same seed,
  // same leaves.
  EXPECT_EQ(leavesAt(best.epsilon), best.faces);
}

}  // namespace
}  // namespace radmesh
