// Tests of the sky (Scene::sky) in both solvers: the per-element sky irradiance against closed
// forms (open patches, form factors to an occluder, the children of a split), solved radiosity
// of open scenes, a closed scene left bit for bit as it was, determinism across threads.
#include "solver/sky.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>

#include "core/error.h"
#include "formfactor/formfactor.h"
#include "scene/obj_reader.h"
#include "solver/gathering.h"
#include "solver/hierarchical_mc.h"
#include "solved.h"

namespace radmesh {
namespace {

using solver_detail::SkyLight;

// Unit squares of one grey material (ρ = 0.5, 0.25, 0.75 per channel, so a channel mix-up
// shows), no emitter: only the sky lights them.
const char* const kMtl = "newmtl grey\nKd 0.5 0.25 0.75\n";
const Rgb kRho{0.5, 0.25, 0.75};
// The floor y = 0, facing up.
const char* const kFloor = "v 0 0 0\nv 0 0 1\nv 1 0 1\nv 1 0 0\nf 1 2 3 4\n";
// The ceiling y = 1 over it, facing down: two directly opposed squares, open at the sides.
const char* const kCeiling = "v 0 1 0\nv 1 1 0\nv 1 1 1\nv 0 1 1\nf -4 -3 -2 -1\n";
// A wall x = 0 facing +x, sharing the floor's edge x = 0.
const char* const kWall = "v 0 0 0\nv 0 1 0\nv 0 1 1\nv 0 0 1\nf -4 -3 -2 -1\n";

Scene skyScene(const std::string& faces, const Rgb& sky) {
  std::istringstream in("mtllib m.mtl\nusemtl grey\n" + faces);
  SceneLighting lighting;
  lighting.sky = sky;
  return parseObj(
      in, "sky.obj",
      [](const std::string&) -> std::unique_ptr<std::istream> { return std::make_unique<std::istringstream>(kMtl); }, lighting);
}

using test::patchMean;
using test::Solved;
using Which = test::Solver;

std::unique_ptr<Solved> solve(Scene scene, const SolverOptions& options, Which which) {
  return test::solve(std::move(scene), which, options);
}

/// H_sky of every element of mesh, with `rays` rays each.
std::vector<Rgb> skyIrradiance(const RadiosityMesh& mesh, const Visibility& visibility, int rays) {
  SolverOptions o;
  o.skyRays = rays;
  SkyLight sky(mesh, visibility, o);
  std::vector<ElementId> all(mesh.elementCount());
  for (ElementId e = 0; e < all.size(); ++e) all[e] = e;
  std::vector<Rgb> h;
  sky.estimate(all, h);
  EXPECT_EQ(sky.rays(), all.size() * static_cast<std::uint64_t>(rays));
  return h;
}

// The estimate is B_sky · k/N with k ~ Binomial(N, p), p the patch's mean escaping fraction
// (cosine-weighted): standard error B_sky·sqrt(p(1 − p)/N). A 5σ bound fails with probability
// < 1e-6 per check for a correct estimator. For p = 0 or 1 the variance is 0: exact.
double sigma(double p, int rays) { return std::sqrt(p * (1 - p) / rays); }

TEST(SkyIrradiance, AnOpenPatchSeesAllOfTheSkyAndAClosedSceneNone) {
  const Scene floor = skyScene(kFloor, {1, 2, 3});
  const RadiosityMesh floorMesh(floor);
  const Visibility floorVisibility(floor);
  EXPECT_EQ(skyIrradiance(floorMesh, floorVisibility, 64)[0], Rgb(1, 2, 3)) << "p = 1: every ray escapes";

  // Inside a closed cube every ray hits a wall: H_sky = 0 exactly.
  SceneLighting lighting;
  lighting.sky = {1, 1, 1};
  const Scene cube = readObj(std::string(RADMESH_DATA_DIR) + "/scenes/closed_cube_lit.obj", lighting);
  const RadiosityMesh cubeMesh(cube);
  const Visibility cubeVisibility(cube);
  for (const Rgb& h : skyIrradiance(cubeMesh, cubeVisibility, 64)) EXPECT_EQ(h, Rgb{});
}

TEST(SkyIrradiance, IsTheSkyTimesOneMinusTheFormFactorToTheOccluder) {
  // The escaping fraction of cosine rays from uniform points on patch i is 1 − Σ_j F_ij: the
  // form factor is exactly the probability that such a ray hits j.
  constexpr int kRays = 100000;
  const double fParallel = parallelRectanglesFormFactor(1, 1, 1);  // 0.199825
  const Scene parallel = skyScene(std::string(kFloor) + kCeiling, {2, 2, 2});
  const RadiosityMesh parallelMesh(parallel);
  const Visibility parallelVisibility(parallel);
  const std::vector<Rgb> hp = skyIrradiance(parallelMesh, parallelVisibility, kRays);
  for (ElementId e = 0; e < 2; ++e) EXPECT_NEAR(hp[e].r / 2, 1 - fParallel, 5 * sigma(1 - fParallel, kRays)) << "patch " << e;

  const double fFloorToWall = perpendicularRectanglesFormFactor(1, 1, 1);  // 0.200044
  const Scene corner = skyScene(std::string(kFloor) + kWall, {1, 1, 1});
  const RadiosityMesh cornerMesh(corner);
  const Visibility cornerVisibility(corner);
  const std::vector<Rgb> hc = skyIrradiance(cornerMesh, cornerVisibility, kRays);
  EXPECT_NEAR(hc[0].r, 1 - fFloorToWall, 5 * sigma(1 - fFloorToWall, kRays));
  EXPECT_NEAR(hc[1].r, 1 - fFloorToWall, 5 * sigma(1 - fFloorToWall, kRays)) << "reciprocity: equal areas";
}

TEST(SkyIrradiance, ChildrenOfASplitGetTheirOwnClosedFormNotTheParents) {
  // A child of a split is re-estimated, not given its parent's H_sky: the sky's direct light
  // is darker next to the wall. Closed forms: the half of the floor next to the wall (x < 0.5)
  // is a 0.5 × 1 strip sharing the wall's whole edge, F_near = F⊥(w 0.5, h 1, l 1); both of its
  // children see the wall alike (mirror symmetry in z), so each has F_near. The far half then
  // has F_far = (A_floor·F_floor − A_near·F_near) / A_far = 2·F⊥(1, 1, 1) − F_near.
  constexpr int kRays = 100000;
  const Scene corner = skyScene(std::string(kFloor) + kWall, {1, 1, 1});
  RadiosityMesh mesh(corner);
  const Visibility visibility(corner);
  const ElementId first = mesh.split(mesh.topElement(0));
  const std::vector<Rgb> h = skyIrradiance(mesh, visibility, kRays);
  const double fNear = perpendicularRectanglesFormFactor(0.5, 1, 1);
  const double fFar = 2 * perpendicularRectanglesFormFactor(1, 1, 1) - fNear;
  int near = 0;
  double mean = 0;
  for (ElementId c = first; c < first + 4; ++c) {
    const bool isNear = mesh.centroid(c).x() < 0.5;
    near += isNear;
    const double f = isNear ? fNear : fFar;
    EXPECT_NEAR(h[c].r, 1 - f, 5 * sigma(1 - f, kRays)) << "child " << c << (isNear ? " (near the wall)" : " (far)");
    mean += 0.25 * h[c].r;
  }
  EXPECT_EQ(near, 2);
  EXPECT_GT(1 - fFar - (1 - fNear), 0.1) << "the two halves differ by more than 0.1 B_sky";
  // The children's mean is the parent's expectation. The parent was estimated independently:
  // the difference has variance σ_p² + Σσ_c²/16 ≤ σ²(1 + 1/4), σ² = p(1 − p)/N ≤ 1/(4N).
  EXPECT_NEAR(mean, h[0].r, 5 * sigma(0.5, kRays) * std::sqrt(1.25));
}

TEST(SkySolvers, AnOpenFloorIsRhoTimesTheSky) {
  // Nothing but the floor: every sky ray escapes (p = 1, no variance), every radiosity ray
  // escapes, so both solvers give B = ρ·B_sky per channel exactly, up to rounding.
  for (const Which which : {Which::Hmc, Which::Gather}) {
    SolverOptions o;
    o.monteCarlo.rays = 20000;
    const auto s = solve(skyScene(kFloor, {1, 2, 3}), o, which);
    const Rgb expected = kRho * Rgb(1, 2, 3);
    for (ElementId e : s->mesh->leaves()) {
      EXPECT_NEAR(s->solution.radiosity[e].r, expected.r, 1e-12);
      EXPECT_NEAR(s->solution.radiosity[e].g, expected.g, 1e-12);
      EXPECT_NEAR(s->solution.radiosity[e].b, expected.b, 1e-12);
    }
    EXPECT_EQ(s->solution.stats.skyRays, s->mesh->elementCount() * 256u);
    EXPECT_GE(s->solution.stats.radiosityRays, s->solution.stats.skyRays) << "sky rays count as radiosity rays";
    EXPECT_NEAR(s->solution.stats.skyPower, (kRho * Rgb(1, 2, 3)).maxComponent(), 1e-12);
    EXPECT_EQ(s->solution.stats.emittedPower, 0.0);
  }
}

TEST(SkySolvers, OpposedSquaresMatchTheConstantElementClosedForm) {
  // Two opposed unit squares, ρ on both, lit by the sky alone, no refinement (max depth 0):
  // both solvers then solve the constant-element system B = ρ·(H_sky + F·B), by symmetry
  // B = ρ·B_sky·(1 − F)/(1 − ρF) per channel, F = 0.199825.
  const double f = parallelRectanglesFormFactor(1, 1, 1);
  const double rho = kRho.r;
  const double exact = rho * (1 - f) / (1 - rho * f);
  constexpr int kSkyRays = 20000;
  // Monte Carlo. Sky term: B = ρH/(1 − ρF) with H/B_sky ~ Binomial/N, p = 1 − F:
  // σ_B/B = sqrt(F(1 − F)/N)/(1 − F) = 0.0035 at N = 2e4 (the other patch's estimate adds its
  // own through ρF: × sqrt(1 + (ρF)²) ≈ 1.005). Transport: of the R/2 rays a patch shoots, a
  // fraction F lands on the other, so the received term ρF·B (10 % of B) has a relative
  // error ≤ sqrt((1 − F)/(F·R/2)) = 0.63 % at R = 2e5, 0.06 % of B; later iterations shoot
  // ρF as much. Truncation: the unshot power left is ≤ 1e-3 of the first, a bias ≤ 1e-3·B.
  {
    SolverOptions o;
    o.maxDepth = 0;
    o.skyRays = kSkyRays;
    o.monteCarlo.rays = 200000;
    o.monteCarlo.averagingIterations = 0;
    const auto s = solve(skyScene(std::string(kFloor) + kCeiling, {1, 1, 1}), o, Which::Hmc);
    const double sigmaB = exact * (sigma(1 - f, kSkyRays) / (1 - f) * 1.005 + 0.0006);
    for (std::uint32_t p = 0; p < 2; ++p) EXPECT_NEAR(patchMean(*s, p).r, exact, 5 * sigmaB + 1e-3 * exact) << "patch " << p;
  }
  // Gathering: the same sky term, and F from N = 1024 Latin-hypercube kernel samples. The
  // kernel lies in [G_min, G_max] = [cos²θ/(π·3), 1/π] (3 = the squared diagonal distance,
  // cos²θ = 1/3), so its standard deviation is at most half the range (Popoviciu), 0.142, and
  // the sampled F's at most A·0.142·sqrt(1/(N − 1)) = 0.0044 (Latin hypercube sampling's
  // variance is at most N/(N − 1) times that of independent samples, Owen 1997). B depends on
  // F̂ through 1/(1 − ρF̂): σ_B/B = ρσ_F/(1 − ρF) = 0.0025. Jacobi stops within 1e-4 of max B.
  {
    SolverOptions o;
    o.maxDepth = 0;
    o.skyRays = kSkyRays;
    o.kernelSamples = 1024;
    const auto s = solve(skyScene(std::string(kFloor) + kCeiling, {1, 1, 1}), o, Which::Gather);
    const double gRange = 1 / std::numbers::pi - 1 / (9 * std::numbers::pi);
    const double sigmaF = 0.5 * gRange / std::sqrt(1024.0 - 1);
    const double sigmaB = exact * std::hypot(sigma(1 - f, kSkyRays) / (1 - f) * 1.005, rho * sigmaF / (1 - rho * f));
    for (std::uint32_t p = 0; p < 2; ++p) EXPECT_NEAR(patchMean(*s, p).r, exact, 5 * sigmaB + 1e-4) << "patch " << p;
  }
}

TEST(SkySolvers, AClosedSceneIsBitForBitAsWithoutTheSky) {
  // Every sky ray from inside the closed cube hits a wall, so H_sky = 0 exactly, the sources,
  // the threshold and every random number of the radiosity rays are those of the run without
  // a sky: the same mesh and the same radiosity, bit for bit.
  const std::string path = std::string(RADMESH_DATA_DIR) + "/scenes/closed_cube_lit.obj";
  SceneLighting withSky;
  withSky.sky = {1, 1, 1};
  for (const Which which : {Which::Hmc, Which::Gather}) {
    SolverOptions o;
    o.monteCarlo.rays = 30000;
    o.maxDepth = 4;
    const auto plain = solve(readObj(path), o, which);
    const auto sky = solve(readObj(path, withSky), o, which);
    ASSERT_EQ(plain->mesh->elementCount(), sky->mesh->elementCount());
    EXPECT_GT(plain->mesh->leafCount(), 6u) << "refined";
    for (ElementId e = 0; e < plain->mesh->elementCount(); ++e)
      ASSERT_EQ(plain->solution.radiosity[e], sky->solution.radiosity[e]) << "element " << e;
    EXPECT_EQ(sky->solution.stats.skyPower, 0.0);
    EXPECT_EQ(sky->solution.stats.skyRays, sky->mesh->elementCount() * 256u) << "every element's sky was estimated";
    EXPECT_EQ(plain->solution.stats.threshold, sky->solution.stats.threshold);
  }
}

TEST(SkySolvers, SameResultForAnyThreadCount) {
  for (const Which which : {Which::Hmc, Which::Gather}) {
    SolverOptions o;
    o.monteCarlo.rays = 30000;
    o.maxDepth = 4;
    o.threads = 1;
    const auto one = solve(skyScene(std::string(kFloor) + kWall, {1, 1, 1}), o, which);
    o.threads = 2;
    const auto two = solve(skyScene(std::string(kFloor) + kWall, {1, 1, 1}), o, which);
    ASSERT_EQ(one->mesh->elementCount(), two->mesh->elementCount());
    EXPECT_GT(one->mesh->leafCount(), 2u) << "the corner is refined";
    for (ElementId e = 0; e < one->mesh->elementCount(); ++e)
      ASSERT_EQ(one->solution.radiosity[e], two->solution.radiosity[e]) << "element " << e;
  }
}

TEST(SkySolvers, SkyRaysOutOfRangeAreRefusedNamingTheKey) {
  for (const int bad : {0, 1'000'001}) {
    SolverOptions o;
    o.skyRays = bad;
    try {
      validate(o);
      ADD_FAILURE() << "accepted sky_rays " << bad;
    } catch (const SettingError& e) {
      EXPECT_EQ(e.key(), "sky_rays");
    }
  }
}

}  // namespace
}  // namespace radmesh
