// Every oracle (N = 4 and 10) in both solvers against the path-traced reference, per planar
// surface of the Cornell box without its blocks (issue 10): transport without a bias.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <ostream>
#include <string>

#include "eval/reference.h"
#include "eval/surface_means.h"
#include "scene/obj_reader.h"
#include "solver/gathering.h"
#include "solver/hierarchical_mc.h"

namespace radmesh {
namespace {

enum class Solver { Hmc, Gather };

struct Case {
  Solver solver;
  Oracle oracle;
  int samples;
  std::string name;
  double epsilon = 0;  ///< the oracle's ε; 0: its default (defaultEpsilon)
};
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

/// The empty box and its reference, computed once for the suite: 6000 probes (64 at least per
/// patch) × 256 paths give each surface a luminance standard error of 0.1–0.2 % of its mean
/// (at 20 000 × 512 the ceiling's is 0.06 %, and it grows as 1/√(probes · paths)).
class EmptyCornellBox : public ::testing::TestWithParam<Case> {
 protected:
  static void SetUpTestSuite() {
    scene_ = std::make_unique<Scene>(readObj(std::string(RADMESH_DATA_DIR) + "/scenes/cornell_empty.obj"));
    const Visibility visibility(*scene_);
    ReferenceOptions ro;
    ro.probes = 6000;
    ro.minProbesPerPatch = 64;
    ro.pathsPerProbe = 256;
    reference_ = std::make_unique<Reference>(computeReference(*scene_, visibility, ro));
  }
  static void TearDownTestSuite() {
    reference_.reset();
    scene_.reset();
  }
  static std::unique_ptr<Scene> scene_;
  static std::unique_ptr<Reference> reference_;
};
std::unique_ptr<Scene> EmptyCornellBox::scene_;
std::unique_ptr<Reference> EmptyCornellBox::reference_;

TEST_P(EmptyCornellBox, EverySurfaceMatchesTheReference) {
  // Each surface's mean luminance within 1 % of the reference, or 3 standard errors of the
  // two estimates combined, whichever is larger (the criterion), at the case's ε
  // (the oracle's default but for GatherUniform). The solver's standard error, per surface S of area A_S:
  //  - hmc: S receives ≈ (A_S/A)·R of each iteration's R rays (more with the later ones),
  //    so σ/B ≤ 1/sqrt((A_S/A)·R) (as in surface_means_test).
  //  - gather: its noise is the links' form factors, from N stratified samples each. A bound
  //    built from their sample variances (GatherLink::formFactorVariance), with an allowance
  //    for the noise other surfaces pass on, came out several times the seeds' own spread:
  //    too loose to see the 2–3 % bias. So the estimate used is empirical: the mean
  //    over K = 3 seeds, with standard error = the seeds' sample deviation / √K. (With mi and
  //    power the surfaces move by ~0.3 % from seed to seed. Three seeds give that deviation
  //    only 2 degrees of freedom, so it is rough; the seeds are fixed, so the test is
  //    deterministic, and for mi and power the 1 % floor is what applies.)
  // Before the fixes of issue 10 the gather's ceiling was 2–3 % dark with mi and power at
  // σ ≈ 0.2 %; the uniform oracle in gather made 58 016 leaves instead of hmc's 1 712.
  const Case& c = GetParam();
  const Visibility visibility(*scene_);
  SolverOptions o;
  o.oracle = c.oracle;
  o.epsilon = c.epsilon > 0 ? c.epsilon : defaultEpsilon(c.oracle);
  o.kernelSamples = c.samples;
  const int seeds = c.solver == Solver::Hmc ? 1 : 3;
  std::map<std::string, std::vector<double>> solved;  // surface → its mean luminance per seed
  std::vector<SurfaceMean> means;
  for (int seed = 1; seed <= seeds; ++seed) {
    o.seed = static_cast<std::uint64_t>(seed);
    RadiosityMesh mesh(*scene_);
    if (c.solver == Solver::Hmc)
      solveHierarchicalMonteCarlo(mesh, visibility, o);
    else
      solveGathering(mesh, visibility, o);
    means = surfaceMeans(mesh, *reference_);
    ASSERT_EQ(means.size(), 6u);
    for (const SurfaceMean& m : means) solved[m.name].push_back(m.solution.luminance());
  }
  for (const SurfaceMean& m : means) {
    const double b = m.reference.luminance();
    const std::vector<double>& x = solved[m.name];
    double mean = 0, squares = 0;
    for (const double v : x) mean += v / seeds;
    for (const double v : x) squares += (v - mean) * (v - mean);
    const double solverSe = c.solver == Solver::Hmc
                                ? b / std::sqrt(m.area / scene_->totalArea() * static_cast<double>(o.monteCarlo.rays))
                                : std::sqrt(squares / (seeds - 1) / seeds);
    const double tolerance = std::max(0.01 * b, 3 * std::hypot(m.referenceLuminanceStandardError, solverSe));
    EXPECT_NEAR(mean, b, tolerance) << c.name << ", " << m.name << ": solver σ " << solverSe / b * 100 << " %";
  }
}

INSTANTIATE_TEST_SUITE_P(
    EveryOracle, EmptyCornellBox,
    ::testing::Values(Case{Solver::Hmc, MiOracle{}, 4, "HmcMi4"}, Case{Solver::Hmc, MiOracle{}, 10, "HmcMi10"},
                      Case{Solver::Hmc, SmoothOracle{}, 4, "HmcSmooth4"}, Case{Solver::Hmc, SmoothOracle{}, 10, "HmcSmooth10"},
                      Case{Solver::Hmc, PowerOracle{}, 10, "HmcPower"}, Case{Solver::Hmc, UniformOracle{}, 10, "HmcUniform"},
                      Case{Solver::Gather, MiOracle{}, 4, "GatherMi4"}, Case{Solver::Gather, MiOracle{}, 10, "GatherMi10"},
                      Case{Solver::Gather, SmoothOracle{}, 4, "GatherSmooth4"},
                      Case{Solver::Gather, SmoothOracle{}, 10, "GatherSmooth10"},
                      Case{Solver::Gather, PowerOracle{}, 10, "GatherPower"},
                      // The uniform oracle at 4× its default leaf area (ε = 4e-3: ~500 leaves, not
                      // ~2000): the gather links every pair of leaves that see each other, so at
                      // the default it made ~16× the links, took 22 s in Release and 314 s under
                      // ASan (the sanitizer run's longest test), for the same question — is the
                      // transport between uniform leaves unbiased — which no leaf size changes.
                      // The tolerance is the same.
                      Case{Solver::Gather, UniformOracle{}, 10, "GatherUniform", 4e-3}),
    [](const ::testing::TestParamInfo<Case>& param) { return param.param.name; });

}  // namespace
}  // namespace radmesh
