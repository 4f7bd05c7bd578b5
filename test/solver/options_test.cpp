// Tests of the solver core: solver names, the limits validate() reads, the one dispatch
// solve(), and cancellation of both solvers.
#include "solver/options.h"

#include <gtest/gtest.h>

#include <string>

#include "core/cancel.h"
#include "core/error.h"
#include "scene/obj_reader.h"
#include "solver/hierarchical_mc.h"
#include "solver/solve.h"

namespace radmesh {
namespace {

TEST(SolverNames, RoundTrip) {
  ASSERT_EQ(solverNames().size(), 2u);
  for (std::string_view name : solverNames()) {
    const std::optional<SolverKind> kind = solverFromName(name);
    ASSERT_TRUE(kind) << name;
    EXPECT_EQ(solverName(*kind), name);
  }
  EXPECT_EQ(solverFromName("hmc"), SolverKind::MonteCarlo);
  EXPECT_EQ(solverFromName("gather"), SolverKind::Gathering);
  EXPECT_FALSE(solverFromName("HMC"));
  EXPECT_FALSE(solverFromName(""));
}

TEST(SolverOptions, DefaultsAreValidAndEpsIsTheMiOracles) {
  const SolverOptions o;
  EXPECT_NO_THROW(validate(o));
  EXPECT_EQ(o.epsilon, defaultEpsilon(o.oracle));
}

// Each bound is accepted, one past it is refused: validate() reads the same constants a
// settings schema shows.
TEST(SolverLimits, ValidateAcceptsTheBoundsAndRefusesBeyond) {
  namespace L = solver_limits;
  const auto accepts = [](auto change) {
    SolverOptions o;
    change(o);
    EXPECT_NO_THROW(validate(o));
  };
  const auto refuses = [](const char* key, auto change) {
    SolverOptions o;
    change(o);
    try {
      validate(o);
      ADD_FAILURE() << key << " accepted";
    } catch (const SettingError& e) {
      EXPECT_EQ(e.key(), key);
    }
  };
  accepts([](SolverOptions& o) { o.kernelSamples = L::kMinKernelSamples; });
  accepts([](SolverOptions& o) { o.kernelSamples = L::kMaxKernelSamples; });
  refuses("samples", [](SolverOptions& o) { o.kernelSamples = L::kMaxKernelSamples + 1; });
  accepts([](SolverOptions& o) { o.monteCarlo.rays = L::kMaxRays; });
  refuses("rays", [](SolverOptions& o) { o.monteCarlo.rays = L::kMaxRays + 1; });
  accepts([](SolverOptions& o) { o.monteCarlo.iterations = L::kMaxIterations; });
  refuses("iterations", [](SolverOptions& o) { o.monteCarlo.iterations = L::kMaxIterations + 1; });
  accepts([](SolverOptions& o) { o.monteCarlo.averagingIterations = L::kMinAveragingIterations; });
  refuses("average", [](SolverOptions& o) { o.monteCarlo.averagingIterations = L::kMaxAveragingIterations + 1; });
  accepts([](SolverOptions& o) { o.monteCarlo.raysPerLeaf = L::kMinRaysPerLeaf; });
  accepts([](SolverOptions& o) { o.monteCarlo.raysPerLeaf = L::kMaxRaysPerLeaf; });
  refuses("rays_per_leaf", [](SolverOptions& o) { o.monteCarlo.raysPerLeaf = L::kMaxRaysPerLeaf + 1; });
  accepts([](SolverOptions& o) { o.minArea = L::kMinMinArea; });
  accepts([](SolverOptions& o) { o.minArea = L::kMaxMinArea; });
  refuses("min_area", [](SolverOptions& o) { o.minArea = L::kMinMinArea / 2; });
  accepts([](SolverOptions& o) { o.maxDepth = L::kMaxMaxDepth; });
  refuses("max_depth", [](SolverOptions& o) { o.maxDepth = L::kMinMaxDepth - 1; });
  accepts([](SolverOptions& o) { o.threads = L::kMaxThreads; });
  refuses("threads", [](SolverOptions& o) { o.threads = L::kMaxThreads + 1; });
  refuses("max_elements", [](SolverOptions& o) { o.maxElements = L::kMaxMaxElements + 1; });
  refuses("unshot_fraction", [](SolverOptions& o) { o.monteCarlo.unshotFraction = 1; });
  refuses("gather_tolerance", [](SolverOptions& o) { o.gathering.tolerance = 0; });
  refuses("gather_iterations", [](SolverOptions& o) { o.gathering.maxIterations = L::kMaxGatherIterations + 1; });
  refuses("gather_passes", [](SolverOptions& o) { o.gathering.passes = L::kMinGatherPasses - 1; });
}

struct Box {
  Scene scene = readObj(std::string(RADMESH_DATA_DIR) + "/scenes/cornell_box.obj");
  RadiosityMesh mesh{scene};
  Visibility visibility{scene};
};

SolverOptions quick() {
  SolverOptions o;
  o.monteCarlo.rays = 5000;
  o.monteCarlo.averagingIterations = 0;
  o.maxDepth = 3;
  return o;
}

TEST(Solve, DispatchesToTheNamedSolver) {
  Box viaSolve, direct;
  const Solution a = solve(SolverKind::MonteCarlo, viaSolve.mesh, viaSolve.visibility, quick());
  const Solution b = solveHierarchicalMonteCarlo(direct.mesh, direct.visibility, quick());
  EXPECT_GT(a.stats.radiosityRays, 0u);
  EXPECT_EQ(a.stats.links, 0u);
  ASSERT_EQ(a.radiosity.size(), b.radiosity.size());
  for (std::size_t e = 0; e < a.radiosity.size(); ++e) ASSERT_TRUE(a.radiosity[e] == b.radiosity[e]) << e;
  Box gathered;
  const Solution g = solve(SolverKind::Gathering, gathered.mesh, gathered.visibility, quick());
  EXPECT_EQ(g.stats.radiosityRays, 0u);
  EXPECT_GT(g.stats.links, 0u);
}

TEST(Solve, BothSolversStopWhenCancelled) {
  for (const SolverKind kind : {SolverKind::MonteCarlo, SolverKind::Gathering}) {
    Box box;
    CancelToken cancel;
    cancel.cancel();
    EXPECT_THROW(solve(kind, box.mesh, box.visibility, quick(), {}, &cancel), Cancelled) << solverName(kind);
  }
  // Cancelled from the first progress report: the solve stops at its next check instead of
  // running its remaining iterations.
  Box box;
  CancelToken cancel;
  int calls = 0;
  const ProgressCallback progress = [&](int, int, std::size_t) {
    ++calls;
    cancel.cancel();
  };
  EXPECT_THROW(solve(SolverKind::MonteCarlo, box.mesh, box.visibility, quick(), progress, &cancel), Cancelled);
  EXPECT_EQ(calls, 1);
}

}  // namespace
}  // namespace radmesh
