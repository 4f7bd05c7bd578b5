// Tests of the refinement limits both solvers share: SolverOptions::maxElements bounds the
// element count whatever the other settings ask for, sets the flag, and leaves the result
// independent of the thread count; minArea bounds every child, a trapezoid's smallest too.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

#include "core/error.h"
#include "mesh/radiosity_mesh.h"
#include "scene/obj_reader.h"
#include "solver/gathering.h"
#include "solver/hierarchical_mc.h"
#include "solved.h"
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

// A trapezoid floor (y = 0, sides 3 at z = 0 and 0.1 at z = 1, area 1.55) under a 3 x 1 lamp
// (y = 1, facing down, area 3). Split at its edge midpoints, the floor's children have areas
// (3a + b)h/16 = 0.20625 (the two on the short side) and (a + 3b)h/16 = 0.56875: the smallest
// is 0.53 of the mean area/4 = 0.3875 that the limit used to test.
Scene trapezoidUnderALamp() {
  std::istringstream obj(
      "mtllib m.mtl\nusemtl grey\nv 0 0 0\nv 1.45 0 1\nv 1.55 0 1\nv 3 0 0\nf 1 2 3 4\n"
      "usemtl lamp\nv 0 1 0\nv 3 1 0\nv 3 1 1\nv 0 1 1\nf 5 6 7 8\n");
  return parseObj(obj, "trapezoid.obj", [](const std::string&) -> std::unique_ptr<std::istream> {
    return std::make_unique<std::istringstream>("newmtl grey\nKd 0.5 0.5 0.5\nnewmtl lamp\nKd 0 0 0\nKe 1 1 1\n");
  });
}

class MinimumArea : public ::testing::TestWithParam<test::Solver> {};

TEST_P(MinimumArea, BoundsEveryChildATrapezoidsSmallestToo) {
  const Scene scene = trapezoidUnderALamp();
  ASSERT_NEAR(scene.patches[0].area, 1.55, 1e-12);
  SolverOptions o;
  o.oracle = UniformOracle{};
  o.epsilon = 1e-9;  // the uniform oracle then splits whatever the limits let it
  o.maxDepth = 24;
  o.monteCarlo.rays = 20000;
  o.monteCarlo.averagingIterations = 0;
  for (const double smallest : {0.3, 0.1}) {  // between the smallest child and the mean; then below both
    o.minArea = smallest / scene.totalArea();
    const auto s = test::solve(scene, GetParam(), o);
    std::size_t floorLeaves = 0;
    for (ElementId e : s->mesh->leaves()) {
      if (s->mesh->depth(e) > 0) {
        EXPECT_GE(s->mesh->area(e), smallest * (1 - 1e-12)) << "leaf " << e;
      }
      floorLeaves += s->mesh->patch(e) == 0;
    }
    // At 0.3 the floor stays whole (its smallest child would be 0.206); at 0.1 it is refined
    // (so the limit does not simply stop everything).
    if (smallest == 0.3) {
      EXPECT_EQ(floorLeaves, 1u);
    } else {
      EXPECT_GT(floorLeaves, 4u);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(BothSolvers, MinimumArea, ::testing::Values(test::Solver::Hmc, test::Solver::Gather),
                         [](const auto& run) { return run.param == test::Solver::Hmc ? "hmc" : "gather"; });

TEST(ElementBudget, ZeroIsRefused) {
  SolverOptions o;
  o.maxElements = 0;
  EXPECT_THROW(validate(o), SettingError);
}

}  // namespace
}  // namespace radmesh
