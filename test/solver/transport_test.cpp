// Transport on refined meshes (maxDepth > 0) for both solvers against closed forms, and the
// scene moved far from the origin (issue 10). Tolerances are derived from ray and sample counts.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "formfactor/formfactor.h"
#include "scene/obj_reader.h"
#include "solver/gathering.h"
#include "solver/hierarchical_mc.h"
#include "solved.h"

namespace radmesh {
namespace {

const std::string kScenes = std::string(RADMESH_DATA_DIR) + "/scenes/";

using test::Solved;
using test::Solver;
using test::solve;

using test::redMean;

/// Every element split to depth 2 (16 leaves per patch): the uniform oracle with a tiny ε, the
/// depth limit stopping it. Links and Monte Carlo rays then run between refined elements.
SolverOptions refinedToDepth2(int kernelSamples, std::uint64_t rays) {
  SolverOptions o;
  o.oracle = UniformOracle{};
  o.epsilon = 1e-9;
  o.maxDepth = 2;
  o.minArea = 1e-8;
  o.kernelSamples = kernelSamples;
  o.monteCarlo.rays = rays;
  o.monteCarlo.averagingIterations = 0;
  return o;
}

class RefinedTransport : public ::testing::TestWithParam<Solver> {};

TEST_P(RefinedTransport, FurnaceIsTwoOnEveryFace) {
  // Closed unit cube, ρ = 0.5, E = 1: B = E/(1−ρ) = 2 everywhere, at any refinement.
  // hmc: a face receives ≈ R·ρ^k/6 of iteration k's rays whichever leaf they land on, so the
  // depth-0 derivation holds for a face's mean (hierarchical_mc_test): σ(B)/B ≤ sqrt(6(1−ρ)/R).
  // gather: leaf l's row sum S_l = Σ_j F̂_lj; each F̂ is the mean of N terms F(x_k → j) ∈ [0, M_j]
  // with mean F_lj, so Var(F̂_lj) ≤ F_lj·M_j/N ≤ F_lj/(2N) (a point's F to a polygon is ≤ 1/2 when
  // it touches the point's edge, less otherwise), Var(S_l) ≤ 1/(2N); a face's 16 leaves are
  // independent: σ(S̄_face) ≤ 1/sqrt(32 N). B = E/(1 − ρS) moves by dB/dS = ρE/(1−ρ)² = 2 per
  // unit of S, so σ(B̄_face) ≤ 2/sqrt(32 N) = 0.0156 (0.8 %) for N = 512. Discretisation: every leaf pair is linked at depth 2 with exact-mean F, B ≡ 2 is in
  // the piecewise-constant space, so the fixed point is exactly 2. 5σ.
  const Solver solver = GetParam();
  const SolverOptions o = refinedToDepth2(512, 400000);
  const auto s = solve(readObj(kScenes + "furnace_cube.obj"), solver, o);
  ASSERT_EQ(s->mesh->leafCount(), 96u);
  const double sigma = solver == Solver::Hmc ? 2.0 * std::sqrt(6.0 * 0.5 / static_cast<double>(o.monteCarlo.rays))
                                             : 2.0 / std::sqrt(32.0 * o.kernelSamples);
  for (std::uint32_t p = 0; p < 6; ++p) EXPECT_NEAR(redMean(*s, p), 2.0, 5 * sigma + 2e-3) << "face " << p;
  // (2e-3: the solvers' stopping rules — hmc leaves ≤ 1e-3 of the power unshot, gather stops
  // when no leaf changes by more than 1e-4 of itself.)
}

TEST_P(RefinedTransport, ParallelSquaresMatchTheClosedForm) {
  // Black emitter E = 1, receiver ρ = 0.5 at distance 1: B̄_r = ρ·E·F, F = 0.199825 (FACTS.md),
  // with both squares refined to depth 2 (256 leaf-to-leaf links for gather).
  // gather: the receiver mean is ρ·(1/16)Σ_l Σ_j F̂_lj; Var(F̂_lj) ≤ F_lj·M/N with M ≤ 0.2394565
  // (the largest point-to-square value, at the centre: FACTS.md), so
  // σ(F̄) ≤ sqrt(F·M/(16 N)) = 0.0030 for N = 512.
  // hmc: R rays leave the emitter, a fraction F reaches the receiver (binomial):
  // σ(F̄) ≤ sqrt(F(1−F)/R) = 0.0009 for R = 2e5 (first iteration only: ρ_emitter = 0).
  const Solver solver = GetParam();
  const SolverOptions o = refinedToDepth2(512, 200000);
  const auto s = solve(readObj(kScenes + "parallel_squares.obj"), solver, o);
  ASSERT_EQ(s->mesh->leafCount(), 32u);
  const double f = 0.199825;
  const double sigmaF = solver == Solver::Gather ? std::sqrt(f * 0.2394565 / (16.0 * o.kernelSamples))
                                                 : std::sqrt(f * (1 - f) / static_cast<double>(o.monteCarlo.rays));
  EXPECT_NEAR(redMean(*s, 0), 0.5 * f, 0.5 * 5 * sigmaF);
}

TEST_P(RefinedTransport, PerpendicularSquaresMatchTheClosedForm) {
  // Floor ← wall sharing an edge, F = 0.200044 (FACTS.md), both refined to depth 2. Leaves along
  // the shared edge are where point-sampled kernels have infinite variance; Lambert's F per
  // receiver point (gather) and rays (hmc) stay bounded. Bounds as for the parallel squares with
  // M = 1/2 (a point on the shared edge sees half its hemisphere's form factor in the wall).
  const Solver solver = GetParam();
  const SolverOptions o = refinedToDepth2(512, 200000);
  const auto s = solve(readObj(kScenes + "perpendicular_squares.obj"), solver, o);
  ASSERT_EQ(s->mesh->leafCount(), 32u);
  const double f = 0.200044;
  const double sigmaF = solver == Solver::Gather ? std::sqrt(f * 0.5 / (16.0 * o.kernelSamples))
                                                 : std::sqrt(f * (1 - f) / static_cast<double>(o.monteCarlo.rays));
  EXPECT_NEAR(redMean(*s, 0), 0.5 * f, 0.5 * 5 * sigmaF);
}

INSTANTIATE_TEST_SUITE_P(BothSolvers, RefinedTransport, ::testing::Values(Solver::Hmc, Solver::Gather),
                         [](const auto& info) { return info.param == Solver::Hmc ? "hmc" : "gather"; });

TEST(GatherFormFactors, IndependentOfTheOraclesDecision) {
  // Perpendicular squares (floor ← black wall emitting E = 1, F = 0.200044, floor ρ = 0.5), mi at
  // its default ε with N = 4 and 10: adaptive links, refined along the shared edge. The floor's
  // mean B is ρ·Σ_links (A_i/A)·F̂_ij exactly (no interreflection: the wall is black), so only the
  // form-factor estimates can move it. Taken from the samples the oracle judged, they came out
  // low (−6.9 % at N = 4, −4.3 % at N = 10, seed 1): mi accepts a link whose samples look smooth,
  // i.e. missed the 1/r² peak at the edge. Fresh samples are unbiased whatever the decision, so
  // the mean over K = 16 seeds (independent samples and meshes) is within 5 standard errors
  // s/√K of ρF, s the seeds' sample deviation (Student t with 15 degrees of freedom: a 5σ miss
  // has probability < 2e-4), plus the Jacobi stopping error (≤ 1e-4 relative).
  constexpr int kSeeds = 16;
  const double expected = 0.5 * 0.200044;
  for (const int n : {4, 10}) {
    double sum = 0, sumSquares = 0;
    for (int seed = 1; seed <= kSeeds; ++seed) {
      SolverOptions o;
      o.kernelSamples = n;
      o.seed = static_cast<std::uint64_t>(seed);
      const auto s = solve(readObj(kScenes + "perpendicular_squares.obj"), Solver::Gather, o);
      ASSERT_GT(s->mesh->leafCount(), 50u) << "N = " << n;  // refined along the edge
      const double b = redMean(*s, 0);
      sum += b;
      sumSquares += b * b;
    }
    const double mean = sum / kSeeds;
    const double deviation = std::sqrt(std::max(0.0, (sumSquares - kSeeds * mean * mean) / (kSeeds - 1)));
    EXPECT_NEAR(mean, expected, 5 * deviation / std::sqrt(kSeeds) + 1e-4 * expected) << "N = " << n << ", s = " << deviation;
  }
}

/// The OBJ text of `name` with every vertex and camera position moved by `offset` in x, y and z.
std::string translatedObj(const std::string& name, double offset) {
  std::ifstream in(kScenes + name + ".obj");
  std::ostringstream out;
  out.precision(17);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("v ", 0) == 0) {
      std::istringstream v(line.substr(2));
      double x, y, z;
      v >> x >> y >> z;
      out << "v " << x + offset << ' ' << y + offset << ' ' << z + offset << '\n';
    } else if (line.rfind("# radmesh camera ", 0) == 0) {
      std::istringstream c(line.substr(17));
      double p[3];
      c >> p[0] >> p[1] >> p[2];
      std::string rest;
      std::getline(c, rest);
      out << "# radmesh camera " << p[0] + offset << ' ' << p[1] + offset << ' ' << p[2] + offset << rest << '\n';
    } else {
      out << line << '\n';
    }
  }
  return out.str();
}

Scene readTranslated(const std::string& name, double offset) {
  std::istringstream obj(translatedObj(name, offset));
  return parseObj(obj, name + ".obj", [](const std::string& mtl) {
    return std::unique_ptr<std::istream>(new std::ifstream(kScenes + mtl));
  });
}

TEST(FarFromOrigin, SceneIsMovedToItsCentreAndKeepsItsFileCoordinates) {
  // The Cornell box 1e6 mm (1 km) from the origin in every coordinate: float steps there are
  // 0.06 mm, above the 0.0095 mm ray offset, unless the scene is moved back to the origin.
  const Scene near = readObj(kScenes + "cornell_box.obj");
  const Scene far = readTranslated("cornell_box", 1e6);
  EXPECT_EQ(near.origin, Vec3::Zero());  // around the origin already: untouched, bit for bit
  ASSERT_EQ(far.positions.size(), near.positions.size());
  for (std::size_t i = 0; i < far.positions.size(); ++i) {
    // file position = position + origin, to double rounding of 1e6 (≈ 1e-10).
    EXPECT_LT((far.positions[i] + far.origin - near.positions[i] - Vec3::Constant(1e6)).norm(), 1e-8);
    EXPECT_LT(far.positions[i].cwiseAbs().maxCoeff(), 1000.0);
  }
  ASSERT_EQ(far.cameras.size(), 1u);
  EXPECT_LT((far.cameras[0].position + far.origin - near.cameras[0].position - Vec3::Constant(1e6)).norm(), 1e-8);
}

TEST(FarFromOrigin, SameLeavesAndRadiosityAsAtTheOrigin) {
  // Same seed, same settings: the far copy differs from the near one only by the rounding of
  // the translation (~1e-13 relative), so refinement must find the same leaves (±1 %) and every
  // patch the same mean B up to the solver's noise: hmc with R = 1e5 first-iteration rays gives
  // a Cornell patch of area fraction a about a·R rays per iteration; 3 % covers 5σ for the
  // smallest patches compared (≥ 2 % of the area; 1/sqrt(0.02·1e5·(1+ρ+…)) ≈ 1.5 %) and the
  // issue's failure (blocks 3–6 % bright, 2 % fewer leaves) is outside it. Two runs: 2σ apart.
  SolverOptions o;
  o.monteCarlo.rays = 100000;
  const auto near = solve(readObj(kScenes + "cornell_box.obj"), Solver::Hmc, o);
  const auto far = solve(readTranslated("cornell_box", 1e6), Solver::Hmc, o);
  const double nearLeaves = static_cast<double>(near->mesh->leafCount());
  EXPECT_NEAR(static_cast<double>(far->mesh->leafCount()) / nearLeaves, 1.0, 0.01);
  const double total = near->scene.totalArea();
  for (std::uint32_t p = 0; p < near->scene.patches.size(); ++p) {
    if (near->scene.patches[p].area < 0.02 * total) continue;
    const double a = redMean(*near, p), b = redMean(*far, p);
    EXPECT_NEAR(b / a, 1.0, 0.03) << "patch " << p;
  }
}

}  // namespace
}  // namespace radmesh
