// Tests of the hierarchical Monte Carlo solver: furnace, energy balance, closed-form form
// factors, determinism across thread counts, option validation.
#include "solver/hierarchical_mc.h"

#include "core/error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <ostream>
#include <string>
#include <variant>

#include "scene/obj_reader.h"
#include "solved.h"

namespace radmesh {
namespace {

using test::loadScene;
using test::Solved;
using test::Solver;

std::unique_ptr<Solved> solve(const std::string& name, const SolverOptions& options) {
  return test::solve(name, Solver::Hmc, options);
}

using test::redMean;

TEST(HierarchicalMonteCarlo, FurnaceGivesEOverOneMinusRhoOnEveryPatch) {
  // Closed unit cube, ρ = 0.5, E = 1 on every face: B = E/(1−ρ) = 2 everywhere.
  SolverOptions o;
  o.oracle = PowerOracle{};
  o.maxDepth = 0;  // six patches, no refinement: each patch's noise is easy to bound
  o.monteCarlo.averagingIterations = 0;
  o.monteCarlo.rays = 200000;
  const auto s = solve("furnace_cube", o);
  ASSERT_EQ(s->mesh->leafCount(), 6u);
  // Noise: iteration k shoots R·ρ^k rays, of which a face receives n_k ≈ R·ρ^k/6; its share
  // of ρ^k·E has relative standard deviation at most 1/sqrt(n_k) (binomial; stratifying the
  // sources only lowers it). Var(B) ≤ Σ_k (ρ^k E)² · 6/(R ρ^k) = 6E²/(R(1−ρ)), so
  // σ(B)/B ≤ sqrt(6(1−ρ)/R) = 0.0039 for R = 2e5. Truncation: the incremental phase stops
  // with at most 1e-3 of the emitted power unshot, a bias below 1e-3·ρ/(1−ρ)·... < 0.1 %.
  const double sigma = std::sqrt(6.0 * 0.5 / static_cast<double>(o.monteCarlo.rays));
  for (std::uint32_t p = 0; p < 6; ++p) EXPECT_NEAR(redMean(*s, p) / 2.0, 1.0, 5 * sigma + 1e-3) << "patch " << p;
}

TEST(HierarchicalMonteCarlo, ClosedSceneConservesPowerExactly) {
  // Closed cube, grey ρ = 0.5, only the ceiling emits. Every ray hits a front face and a grey
  // scene gives every ray of an iteration the same power, so the power bookkeeping is exact:
  // emitted = absorbed + reflected-but-unshot, i.e. Φ_E = Σ A (B − E)(1 − ρ)/ρ + U, up to
  // double rounding (≈ 1e-12 relative for ~1e6 additions). A leak or a lost ray breaks it.
  SolverOptions o;
  o.oracle = MiOracle{};
  o.monteCarlo.averagingIterations = 0;
  o.monteCarlo.rays = 100000;
  const auto s = solve("closed_cube_lit", o);
  EXPECT_GT(s->mesh->leafCount(), 6u);  // the MI oracle refined something
  double absorbed = 0, total = 0;
  for (ElementId e : s->mesh->leaves()) {
    const double rho = s->mesh->material(e).reflectance.r;
    const double excess = s->solution.radiosity[e].r - s->mesh->material(e).emission.r;
    absorbed += s->mesh->area(e) * excess * (1 - rho) / rho;
    total += s->mesh->area(e) * s->solution.radiosity[e].r;
  }
  const double emitted = s->solution.stats.emittedPower;
  EXPECT_NEAR(emitted, 1.0, 1e-12);
  EXPECT_NEAR(absorbed + s->solution.stats.unshotPowerLeft, emitted, 1e-9);
  // Σ A B = Φ_E/(1−ρ) = 2, short by the unshot remainder's future: ≤ U ρ/(1−ρ) ≤ 1e-3.
  EXPECT_NEAR(total, 2.0, 1e-3 * emitted * 0.5 / 0.5 + 1e-9);
}

TEST(HierarchicalMonteCarlo, ParallelSquaresReceiveRhoTimesFormFactor) {
  // Black emitter E = 1 above a ρ = 0.5 receiver at distance 1: B = ρ·F·E with
  // F = 0.199825 (FACTS.md). Hits on the receiver n ~ Binomial(R, F) at most, so the relative
  // standard deviation is ≤ sqrt((1 − F)/(R F)) = 0.0045 for R = 2e5; accept 5σ.
  SolverOptions o;
  o.oracle = PowerOracle{};
  o.maxDepth = 0;
  o.monteCarlo.averagingIterations = 0;
  const auto s = solve("parallel_squares", o);
  std::uint32_t receiver = s->scene.materials[s->scene.patches[0].material].isEmitter() ? 1 : 0;
  const double f = 0.199825, sigma = std::sqrt((1 - f) / (static_cast<double>(o.monteCarlo.rays) * f));
  EXPECT_NEAR(redMean(*s, receiver) / (0.5 * f), 1.0, 5 * sigma);
}

TEST(HierarchicalMonteCarlo, PerpendicularSquaresReceiveRhoTimesFormFactor) {
  // Same with a shared edge: F(floor ← wall) = 0.200044; the edge must not leak power.
  SolverOptions o;
  o.oracle = PowerOracle{};
  o.maxDepth = 0;
  o.monteCarlo.averagingIterations = 0;
  const auto s = solve("perpendicular_squares", o);
  std::uint32_t receiver = s->scene.materials[s->scene.patches[0].material].isEmitter() ? 1 : 0;
  const double f = 0.200044, sigma = std::sqrt((1 - f) / (static_cast<double>(o.monteCarlo.rays) * f));
  EXPECT_NEAR(redMean(*s, receiver) / (0.5 * f), 1.0, 5 * sigma);
}

/// A built-in scene and an oracle: each pair is a test of its own, so CTest runs them side by side.
struct SameSeedCase {
  std::string scene;
  Oracle oracle;
  std::string name;
};
void PrintTo(const SameSeedCase& c, std::ostream* os) { *os << c.name; }

class SameSeed : public ::testing::TestWithParam<SameSeedCase> {};

TEST_P(SameSeed, SameResultForAnyThreadCount) {
  const SameSeedCase& c = GetParam();
  SolverOptions o;
  o.oracle = c.oracle;
  o.monteCarlo.rays = 50000;
  // 64 rays per leaf in the averaged iterations, not 256: the refinement, the parallel
  // shooting and the averaging all run as at the defaults, on fewer rays (12 solves of the
  // cube room took 230 s under the sanitizers with 256).
  o.monteCarlo.raysPerLeaf = 64;
  o.threads = 1;
  const auto one = solve(c.scene, o);
  o.threads = 2;
  const auto two = solve(c.scene, o);
  ASSERT_EQ(one->mesh->elementCount(), two->mesh->elementCount());
  for (ElementId e = 0; e < one->mesh->elementCount(); ++e)
    ASSERT_EQ(one->solution.radiosity[e], two->solution.radiosity[e]) << "element " << e;
  EXPECT_EQ(one->solution.stats.oracleEvaluations, two->solution.stats.oracleEvaluations);
  EXPECT_EQ(one->solution.stats.splits, two->solution.stats.splits);
  // More threads than cores (bounded to the cores) and another seed ask nothing of the oracle,
  // so they run with one oracle per scene, the default.
  if (!std::holds_alternative<MiOracle>(c.oracle)) return;
  o.threads = 7;
  const auto seven = solve(c.scene, o);
  ASSERT_EQ(one->mesh->elementCount(), seven->mesh->elementCount());
  for (ElementId e = 0; e < one->mesh->elementCount(); ++e)
    ASSERT_EQ(one->solution.radiosity[e], seven->solution.radiosity[e]) << "element " << e;
  EXPECT_EQ(one->solution.stats.splits, seven->solution.stats.splits);
  o.seed = 2;
  const auto other = solve(c.scene, o);
  bool differs = other->mesh->elementCount() != one->mesh->elementCount();
  for (ElementId e = 0; !differs && e < one->mesh->elementCount(); ++e)
    differs = other->solution.radiosity[e] != one->solution.radiosity[e];
  EXPECT_TRUE(differs) << "another seed must give other random numbers";
}

INSTANTIATE_TEST_SUITE_P(BuiltinScenes, SameSeed,
                         ::testing::Values(SameSeedCase{"cornell_box", MiOracle{}, "CornellBoxMi"},
                                           SameSeedCase{"cornell_box", PowerOracle{}, "CornellBoxPower"},
                                           SameSeedCase{"cornell_box", SmoothOracle{}, "CornellBoxSmooth"},
                                           SameSeedCase{"cube_room", MiOracle{}, "CubeRoomMi"},
                                           SameSeedCase{"cube_room", PowerOracle{}, "CubeRoomPower"},
                                           SameSeedCase{"cube_room", SmoothOracle{}, "CubeRoomSmooth"}),
                         [](const ::testing::TestParamInfo<SameSeedCase>& param) { return param.param.name; });

TEST(HierarchicalMonteCarlo, LimitsBoundTheRefinement) {
  SolverOptions o;
  o.oracle = PowerOracle{};
  o.epsilon = 1e-9;  // asks for refinement everywhere
  o.monteCarlo.rays = 20000;
  o.maxDepth = 2;
  const auto s = solve("cornell_box", o);
  for (ElementId e = 0; e < s->mesh->elementCount(); ++e) EXPECT_LE(s->mesh->depth(e), 2);
  o.maxDepth = 24;
  o.minArea = 1e-3;
  const auto t = solve("cornell_box", o);
  const double minArea = 1e-3 * t->scene.totalArea();
  for (ElementId e : t->mesh->leaves()) {
    if (t->mesh->depth(e) > 0) {
      EXPECT_GE(t->mesh->area(e), minArea * (1 - 1e-12));
    }
  }
  EXPECT_LE(t->mesh->leafCount(), static_cast<std::size_t>(1.0 / 1e-3) + t->scene.patches.size());
}

TEST(HierarchicalMonteCarlo, UniformOracleSplitsEveryLitPatchToOneSize) {
  // The uniform baseline splits every element a ray reaches while it is larger than ε of the
  // scene area: each leaf is then at most ε·A and its parent was above it, so the leaves lie in
  // (ε/4, ε]·A, the quadtree's factor of 4 (exactly ¼ of the parent for a parallelogram). Only
  // the floor has area no ray reaches (under the blocks), where elements stay coarse; the walls,
  // ceiling, light and blocks are reached by ~100 rays per target-sized element and iteration.
  SolverOptions o;
  o.oracle = UniformOracle{};
  o.epsilon = 1e-3;
  o.monteCarlo.rays = 100000;
  o.monteCarlo.averagingIterations = 0;
  const auto s = solve("cornell_box", o);
  const double target = o.epsilon * s->scene.totalArea();
  // The floor: facing up (+y) at the lowest height (y = 0; the block tops face up higher).
  const auto isFloor = [&](std::uint32_t p) {
    const ElementId top = s->mesh->topElement(p);
    return s->mesh->normal(top).y() > 0.99 && s->mesh->centroid(top).y() < 1;
  };
  std::size_t checked = 0;
  double smallest = target, largest = 0;
  for (ElementId e : s->mesh->leaves()) {
    if (isFloor(s->mesh->patch(e))) continue;
    EXPECT_LE(s->mesh->area(e), target * (1 + 1e-12)) << "leaf " << e;
    if (s->mesh->depth(e) > 0) {
      EXPECT_GT(s->mesh->area(s->mesh->parent(e)), target) << "leaf " << e;
    }
    smallest = std::min(smallest, s->mesh->area(e));
    largest = std::max(largest, s->mesh->area(e));
    ++checked;
  }
  EXPECT_GT(checked, 1000u);  // ~1 scene area / ε leaves off the floor
  // Every leaf in (ε/4, ε]: the largest is at most 4× the smallest (1 % for the quads' small
  // departures from parallelograms: the Cornell box's walls are off square by ≤ 3.2 mm in 556).
  EXPECT_LE(largest, 4 * 1.01 * smallest);
}

TEST(HierarchicalMonteCarlo, LeavesDoNotGrowWithTheAveragingIterations) {
  // One oracle decision per element pair for the whole solve: the mesh is a function of the
  // scene, oracle, ε, N and seed, not of how often a pair was asked. Redrawn decisions split a
  // pair as soon as one of K noisy draws exceeded ε (issue 9: mi, 810 leaves at --average 1,
  // 1161 at 16). What may still differ: pairs that only the extra iterations' rays reach.
  SolverOptions o;
  o.oracle = MiOracle{};
  o.monteCarlo.rays = 100000;
  o.monteCarlo.averagingIterations = 1;
  const auto one = solve("cornell_box", o);
  o.monteCarlo.averagingIterations = 16;
  const auto sixteen = solve("cornell_box", o);
  const double a = static_cast<double>(one->mesh->leafCount()), b = static_cast<double>(sixteen->mesh->leafCount());
  EXPECT_GT(a, 300);  // the oracle refined (24 patches)
  EXPECT_LE(std::abs(b - a), 0.02 * a) << a << " leaves at 1 averaged iteration, " << b << " at 16";
}

TEST(AveragingRays, AreTheRaysOrRaysPerLeafTimesTheLeavesWhicheverIsMore) {
  MonteCarloOptions mc;
  mc.rays = 200000;
  mc.raysPerLeaf = 128;
  EXPECT_EQ(averagingRays(mc, 1000), 200000u);  // 128 000 < 200 000
  EXPECT_EQ(averagingRays(mc, 10000), 1280000u);
  mc.raysPerLeaf = 0;  // a fixed budget
  EXPECT_EQ(averagingRays(mc, 10000), 200000u);
  mc.raysPerLeaf = solver_limits::kMaxRaysPerLeaf;
  EXPECT_EQ(averagingRays(mc, 0xFFFFFFF0u), solver_limits::kMaxRays);  // capped, no overflow
}

// The furnace (B = 2 on every leaf) refined to depth 3 (6 · 64 = 384 leaves) with few rays: the
// averaged iterations then shoot raysPerLeaf per leaf, and the leaves' noise falls with them.
TEST(HierarchicalMonteCarlo, AveragedIterationsShootRaysPerLeafAndLowerTheLeavesNoise) {
  SolverOptions o;
  o.oracle = PowerOracle{};
  o.epsilon = 1e-12;  // split everything the depth allows
  o.maxDepth = 3;
  o.minArea = 1e-8;
  o.monteCarlo.rays = 20000;
  o.monteCarlo.raysPerLeaf = 2000;
  o.monteCarlo.averagingIterations = 0;
  const auto incremental = solve("furnace_cube", o);
  ASSERT_EQ(incremental->mesh->leafCount(), 384u);
  o.monteCarlo.averagingIterations = 1;
  const auto averagedOnce = solve("furnace_cube", o);
  // The same seed shoots the same incremental phase; the one averaged iteration adds
  // max(20 000, 2000 · 384) rays, exactly.
  EXPECT_EQ(averagedOnce->solution.stats.radiosityRays - incremental->solution.stats.radiosityRays, 2000u * 384u);

  const auto leafNoise = [](const Solved& s) {  // RMS of B/2 − 1 over the leaves, and the mean
    double squares = 0, sum = 0;
    for (ElementId e : s.mesh->leaves()) {
      const double d = s.solution.radiosity[e].r / 2.0 - 1.0;
      squares += d * d;
      sum += d;
    }
    const double n = static_cast<double>(s.mesh->leafCount());
    return std::pair{std::sqrt(squares / n), sum / n};
  };
  o.monteCarlo.averagingIterations = 2;
  o.monteCarlo.raysPerLeaf = 0;  // three estimates of ~20 000 rays: ~156 per leaf in all
  const auto [fixedNoise, fixedBias] = leafNoise(*solve("furnace_cube", o));
  o.monteCarlo.raysPerLeaf = 2000;  // 20 000 + 2 · 768 000 rays, each estimate weighted by its rays
  const auto [perLeafNoise, perLeafBias] = leafNoise(*solve("furnace_cube", o));
  // A leaf's variance falls as 1/rays: the expected ratio is sqrt(60 000 / 1 556 000) = 0.20
  // (the averaged iterations also carry the earlier estimates' noise, but transported, i.e.
  // averaged over the other leaves, so it adds little). The RMS over 384 leaves is itself
  // known to about 1/sqrt(2·384) = 4 %, so 0.3 leaves room for the transported part only
  // (measured: 0.198). Averaging the three estimates with equal weights instead would leave the
  // first one's noise at a third: a ratio near 0.58.
  EXPECT_LT(perLeafNoise, 0.3 * fixedNoise) << fixedNoise << " at a fixed budget, " << perLeafNoise << " per leaf";
  // Weighting by rays keeps the estimate unbiased: the mean over 384 leaves of the per-leaf
  // error is within 4 of its standard errors (the RMS / sqrt(384)) of 0, plus the ≤ 1e-3
  // truncation of the incremental phase.
  EXPECT_NEAR(perLeafBias, 0, 4 * perLeafNoise / std::sqrt(384.0) + 1e-3);
  EXPECT_NEAR(fixedBias, 0, 4 * fixedNoise / std::sqrt(384.0) + 1e-3);
}

TEST(HierarchicalMonteCarlo, RejectsSettingsOutOfRangeNamingTheKey) {
  const auto bad = [](const char* key, const std::string& problem, auto change) {
    SolverOptions o;
    change(o);
    try {
      validate(o);
      ADD_FAILURE() << key << " accepted";
    } catch (const SettingError& e) {
      EXPECT_EQ(e.key(), key);
      EXPECT_EQ(e.problem(), problem);
      EXPECT_EQ(std::string(e.what()), std::string(key) + " " + problem);
    }
  };
  bad("eps", "must be a positive number (got 0); the defaults are 1e-4 (mi), 5e-4 (power), 1e-3 (smooth), 1e-3 (uniform)",
      [](SolverOptions& o) { o.epsilon = 0; });
  bad("eps", "must be a positive number (got nan); the defaults are 1e-4 (mi), 5e-4 (power), 1e-3 (smooth), 1e-3 (uniform)",
      [](SolverOptions& o) { o.epsilon = std::nan(""); });
  bad("samples", "must be between 2 and 1024 (got 1)", [](SolverOptions& o) { o.kernelSamples = 1; });
  bad("rays", "must be between 1 and 1e10 (got 0)", [](SolverOptions& o) { o.monteCarlo.rays = 0; });
  bad("iterations", "must be between 1 and 1000 (got 0)", [](SolverOptions& o) { o.monteCarlo.iterations = 0; });
  bad("average", "must be between 0 and 1000 (got -1)", [](SolverOptions& o) { o.monteCarlo.averagingIterations = -1; });
  bad("min_area", "must be between 1e-8 and 1 (relative to the total scene area; got 0)",
      [](SolverOptions& o) { o.minArea = 0; });
  bad("max_depth", "must be between 0 and 24 (got 1000)", [](SolverOptions& o) { o.maxDepth = 1000; });
  bad("threads", "must be between 0 (all cores) and 1024", [](SolverOptions& o) { o.threads = -1; });
  SolverOptions ok;
  EXPECT_NO_THROW(validate(ok));
}

}  // namespace
}  // namespace radmesh
