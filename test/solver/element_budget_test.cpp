// Tests of SolverOptions::maxElements: the budget bounds the element count whatever the other
// settings ask for, sets the flag, and leaves the result independent of the thread count, for
// both solvers.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/error.h"
#include "mesh/radiosity_mesh.h"
#include "scene/obj_reader.h"
#include "solver/gathering.h"
#include "solver/hierarchical_mc.h"
#include "visibility/visibility.h"

namespace radmesh {
namespace {

struct BudgetRun {
  std::size_t elements = 0, leaves = 0;
  bool reached = false;
  std::vector<Rgb> radiosity;
};

// The most refining settings allowed, with few rays so an unbounded run stays small too.
BudgetRun solveCornell(std::size_t maxElements, int threads) {
  const Scene scene = readObj(std::string(RADMESH_DATA_DIR) + "/scenes/cornell_box.obj");
  RadiosityMesh mesh(scene);
  const Visibility visibility(scene);
  SolverOptions o;
  o.epsilon = 1e-12;
  o.minArea = 1e-8;
  o.maxDepth = 24;
  o.monteCarlo.rays = 5000;
  o.monteCarlo.iterations = 3;
  o.monteCarlo.averagingIterations = 0;
  o.threads = threads;
  o.maxElements = maxElements;
  const Solution s = solveHierarchicalMonteCarlo(mesh, visibility, o);
  return {mesh.elementCount(), s.stats.leaves, s.stats.elementBudgetReached, s.radiosity};
}

// A run of `solve` bounded by `budget` against an unbounded one that wants at least twice as many.
template <typename SolveFn>
void expectBounded(SolveFn solve, std::size_t budget) {
  const BudgetRun unbounded = solve(20'000'000, 2);
  ASSERT_FALSE(unbounded.reached);
  ASSERT_GT(unbounded.elements, 2 * budget) << "the settings must want more than the budget, or this tests nothing";
  const BudgetRun bounded = solve(budget, 2);
  EXPECT_TRUE(bounded.reached);
  EXPECT_LE(bounded.elements, budget);
  // A split adds 4; the budget stops only a split that would not fit, so at most 3 are unused.
  EXPECT_GT(bounded.elements, budget - 4u);
  for (const Rgb& b : bounded.radiosity) EXPECT_TRUE(std::isfinite(b.r) && b.r >= 0 && std::isfinite(b.g) && std::isfinite(b.b));
}

TEST(ElementBudget, BoundsTheElementCountAndSaysSo) { expectBounded(solveCornell, 2000); }

TEST(ElementBudget, SameResultForAnyThreadCount) {
  const BudgetRun one = solveCornell(2000, 1), two = solveCornell(2000, 2);
  ASSERT_EQ(one.elements, two.elements);
  ASSERT_EQ(one.radiosity.size(), two.radiosity.size());
  for (std::size_t e = 0; e < one.radiosity.size(); ++e) ASSERT_TRUE(one.radiosity[e] == two.radiosity[e]) << e;
}

// The gathering solver honours the same budget: the smooth oracle refines along the shared
// edges down to the limits, so the budget below stops it.
BudgetRun gatherCornell(std::size_t maxElements, int threads) {
  const Scene scene = readObj(std::string(RADMESH_DATA_DIR) + "/scenes/cornell_box.obj");
  RadiosityMesh mesh(scene);
  const Visibility visibility(scene);
  SolverOptions o;
  o.oracle = SmoothOracle{};
  o.epsilon = 1e-4;
  o.kernelSamples = 8;
  o.maxDepth = 3;
  o.minArea = 1e-3;
  o.threads = threads;
  o.maxElements = maxElements;
  const Solution s = solveGathering(mesh, visibility, o);
  EXPECT_GT(s.stats.links, 0u);
  return {mesh.elementCount(), s.stats.leaves, s.stats.elementBudgetReached, s.radiosity};
}

TEST(ElementBudget, GatheringBoundsTheElementCountAndSaysSo) { expectBounded(gatherCornell, 200); }

TEST(ElementBudget, GatheringSameResultForAnyThreadCount) {
  const BudgetRun one = gatherCornell(200, 1), two = gatherCornell(200, 2);
  ASSERT_EQ(one.elements, two.elements);
  for (std::size_t e = 0; e < one.radiosity.size(); ++e) ASSERT_TRUE(one.radiosity[e] == two.radiosity[e]) << e;
}

TEST(ElementBudget, ZeroIsRefused) {
  SolverOptions o;
  o.maxElements = 0;
  EXPECT_THROW(validate(o), SettingError);
}

}  // namespace
}  // namespace radmesh
