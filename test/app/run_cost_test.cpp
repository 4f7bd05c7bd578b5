// RunCost: every stage's rays and seconds reach the run's totals, from the typed result alone.
#include <gtest/gtest.h>

#include <cstdint>

#include "app/report.h"

namespace radmesh::app {
namespace {

/// A result whose stages each cost a different power of two (rays and seconds), so a total
/// that leaves a stage out, or counts one twice, is a different number.
RefineResult everyStage(bool displayRefine) {
  RefineResult r;
  r.stats.radiosityRays = 1u << 0;  // sky rays are part of these
  r.stats.skyRays = 1u << 0;
  r.stats.oracleShadowRays = 1u << 1;
  r.stats.secondsTotal = 1.0 / (1 << 2);
  FaceBudgetRecord budget;
  budget.trials = {{1e-3, 10, 1u << 2, 1.0 / (1 << 3)}, {1e-4, 20, 1u << 3, 1.0 / (1 << 4)}};
  budget.searchRays = 1u << 2;  // the first trial was not kept
  budget.searchSeconds = 1.0 / (1 << 3);
  r.faceBudget = budget;
  if (displayRefine) {
    DisplayRefineStats d;
    d.vertexRays = 1u << 4;
    d.testPointRays = 1u << 5;
    d.fitPointRays = 1u << 6;
    d.rays = d.vertexRays + d.testPointRays + d.fitPointRays;
    r.displayRefine = d;
  } else {
    VertexGatherStats g;
    g.vertexRays = 1u << 4;
    g.fitPointRays = 1u << 6;
    g.rays = g.vertexRays + g.fitPointRays;
    r.vertexGather = g;
  }
  r.seconds.read = 1.0 / (1 << 5);
  r.seconds.build = 1.0 / (1 << 6);
  r.seconds.display = 1.0 / (1 << 1);
  r.seconds.meshing = 1.0;  // the output stage is what is left: 1 − the others
  return r;
}

TEST(RunCost, EveryStagesRaysAreInTheTotal) {
  const RunCost c = runCost(everyStage(true));
  EXPECT_EQ(c.radiosityRays, 1u);
  EXPECT_EQ(c.oracleRays, 2u);
  EXPECT_EQ(c.searchRays, 4u);
  EXPECT_EQ(c.vertexRays, 16u);
  EXPECT_EQ(c.testPointRays, 32u);
  EXPECT_EQ(c.fitPointRays, 64u);
  EXPECT_EQ(c.gatherRays(), 16u + 32u + 64u);
  // 1 + 2 + 4 + 16 + 32 + 64: each stage once (the sky's rays are inside the radiosity rays).
  EXPECT_EQ(c.totalRays(), 119u);
}

TEST(RunCost, AVertexGatherWithoutDisplayRefinementCountsItsVerticesAndFitPoints) {
  const RunCost c = runCost(everyStage(false));
  EXPECT_EQ(c.testPointRays, 0u);
  EXPECT_EQ(c.gatherRays(), 16u + 64u);
  EXPECT_EQ(c.totalRays(), 1u + 2u + 4u + 16u + 64u);
}

TEST(RunCost, TheStagesSecondsSumToTheRunsWallTime) {
  const RunCost c = runCost(everyStage(true));
  EXPECT_DOUBLE_EQ(c.solveSeconds, 0.25);
  EXPECT_DOUBLE_EQ(c.searchSeconds, 0.125);
  EXPECT_DOUBLE_EQ(c.displaySeconds, 0.5);
  EXPECT_DOUBLE_EQ(c.totalSeconds, 1.0);
  // Powers of two: the sums are exact.
  EXPECT_DOUBLE_EQ(c.readSeconds + c.buildSeconds + c.solveSeconds + c.searchSeconds + c.displaySeconds + c.outputSeconds,
                   c.totalSeconds);
  EXPECT_DOUBLE_EQ(c.outputSeconds, 1.0 - 0.25 - 0.125 - 0.5 - 1.0 / 32 - 1.0 / 64);
}

}  // namespace
}  // namespace radmesh::app
