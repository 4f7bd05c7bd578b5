// The sky (Scene::sky) in the path-traced reference, and both solvers against the reference
// per surface on an open scene the sky lights alone.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <sstream>
#include <string>

#include "eval/reference.h"
#include "scene/obj_reader.h"
#include "solver/gathering.h"
#include "solver/hierarchical_mc.h"

namespace radmesh {
namespace {

const char* const kMtl = "newmtl grey\nKd 0.5 0.25 0.75\n";
const Rgb kRho{0.5, 0.25, 0.75};
// The floor y = 0 facing up, and the ceiling y = 1 over it facing down: two directly opposed
// unit squares, open at the sides.
const char* const kFloor = "v 0 0 0\nv 0 0 1\nv 1 0 1\nv 1 0 0\nf 1 2 3 4\n";
const char* const kCeiling = "v 0 1 0\nv 1 1 0\nv 1 1 1\nv 0 1 1\nf -4 -3 -2 -1\n";

Scene skyScene(const std::string& faces, const Rgb& sky) {
  std::istringstream in("mtllib m.mtl\nusemtl grey\n" + faces);
  SceneLighting lighting;
  lighting.sky = sky;
  return parseObj(
      in, "sky.obj",
      [](const std::string&) -> std::unique_ptr<std::istream> { return std::make_unique<std::istringstream>(kMtl); }, lighting);
}

TEST(ReferenceSky, AnIsolatedPlaneIsRhoTimesTheSkyAtEveryProbe) {
  // Every bounce from the plane escapes: each path gives H = B_sky exactly (no variance), so
  // B = ρ·B_sky at every probe, per channel, with a standard error of 0.
  const Scene scene = skyScene(kFloor, {1, 2, 3});
  const Visibility visibility(scene);
  ReferenceOptions o;
  o.probes = 64;
  o.pathsPerProbe = 16;
  const Reference ref = computeReference(scene, visibility, o);
  ASSERT_EQ(ref.probes.size(), 64u);
  for (std::size_t k = 0; k < ref.probes.size(); ++k) {
    EXPECT_EQ(ref.radiosity[k], kRho * Rgb(1, 2, 3)) << "probe " << k;
    EXPECT_EQ(ref.standardError[k], Rgb{}) << "probe " << k;
  }
}

TEST(ReferenceSky, ClosedSceneIsUnaffected) {
  // No path leaves a closed cube, so the sky adds nothing: the same numbers bit for bit.
  const std::string path = std::string(RADMESH_DATA_DIR) + "/scenes/closed_cube_lit.obj";
  SceneLighting lighting;
  lighting.sky = {1, 1, 1};
  const Scene plain = readObj(path), sky = readObj(path, lighting);
  const Visibility plainVisibility(plain), skyVisibility(sky);
  ReferenceOptions o;
  o.probes = 96;
  o.pathsPerProbe = 32;
  const Reference a = computeReference(plain, plainVisibility, o), b = computeReference(sky, skyVisibility, o);
  for (std::size_t k = 0; k < a.probes.size(); ++k) ASSERT_EQ(a.radiosity[k], b.radiosity[k]) << "probe " << k;
}

/// Per patch: the area-weighted mean of the reference and its standard error (probes are
/// independent, so the mean's variance is Σ (a_k/A)² se_k²).
struct PatchReference {
  double mean = 0, standardError = 0;
};
std::vector<PatchReference> perPatch(const Scene& scene, const Reference& ref) {
  std::vector<PatchReference> out(scene.patches.size());
  std::vector<double> variance(scene.patches.size());
  for (std::size_t k = 0; k < ref.probes.size(); ++k) {
    const Probe& p = ref.probes[k];
    const double w = p.area / scene.patches[p.patch].area;
    out[p.patch].mean += w * ref.radiosity[k].r;
    variance[p.patch] += w * w * ref.standardError[k].r * ref.standardError[k].r;
  }
  for (std::size_t p = 0; p < out.size(); ++p) out[p].standardError = std::sqrt(variance[p]);
  return out;
}

TEST(SkySolvers, OpposedSquaresAgreeWithTheReferencePerSurface) {
  // Two opposed unit squares open at the sides, lit by the sky alone, solved with the default
  // refinement (mi) by both solvers; per surface, the area-weighted mean B against the
  // reference's (red channel, ρ = 0.5, B ≈ 0.44). The tolerance is 5 standard deviations of
  // the difference, whose parts are independent:
  // - reference: its own standard error of the mean (from the probes' standard errors), plus
  //   the jittered probe grid's quadrature error: B varies by < 10 % across a patch (its
  //   form factor to the other does, 0.14..0.25), so within one of the 32 × 32 cells by
  //   < 0.1·B·√2/32 and the cell means' error averages to < 0.1·B·√2/32/32 = 1.4e-4·B;
  // - solver, sky term: the leaves' H_sky are independent estimates with standard error
  //   ≤ B_sky/(2√N) each (N = sky rays), so their area-weighted mean's (weights w = a/A) is
  //   ≤ ρ·B_sky/(2√N)·sqrt(Σ w²), amplified by 1/(1 − ρF) through the interreflection;
  // - solver, transport: hmc's received term (ρF·B ≈ 10 % of B) with relative error
  //   ≤ 1/sqrt(F·R/2) at R rays (0.7 % at 2e5), three estimates averaged. gather's form
  //   factors come from 10 kernel samples per link, with no bound as simple; with the sky's
  //   noise made negligible (1e5 sky rays), seeds 1 and 2, 10 and 1024 samples, its patch means
  //   were measured within 0.07 % of B of the reference, so 2 % of the received term (0.2 % of
  //   B) is taken;
  // - discretisation: a patch mean of constant elements differs from the continuous one by
  //   the covariance of F(y → i) and B(y) over the source, ≤ ρ·0.05·0.05·B ≈ 1.3e-3·B.
  const double rho = kRho.r, f = 0.199825;
  const Scene scene = skyScene(std::string(kFloor) + kCeiling, {1, 1, 1});
  const Visibility visibility(scene);
  ReferenceOptions ro;
  ro.probes = 2048;
  ro.pathsPerProbe = 512;
  const std::vector<PatchReference> ref = perPatch(scene, computeReference(scene, visibility, ro));
  for (const bool gather : {false, true}) {
    SolverOptions o;
    o.skyRays = 1024;
    RadiosityMesh mesh(scene);
    const Solution s = gather ? solveGathering(mesh, visibility, o) : solveHierarchicalMonteCarlo(mesh, visibility, o);
    EXPECT_GT(mesh.leafCount(), 2u) << "refined";
    for (std::uint32_t p = 0; p < 2; ++p) {
      double sum = 0, area = 0, squaredWeights = 0;
      for (ElementId e : mesh.leaves())
        if (mesh.patch(e) == p) {
          sum += s.radiosity[e].r * mesh.area(e);
          area += mesh.area(e);
          squaredWeights += mesh.area(e) * mesh.area(e);
        }
      const double b = sum / area;
      squaredWeights /= area * area;
      const double sky = rho / (2 * std::sqrt(static_cast<double>(o.skyRays))) * std::sqrt(squaredWeights) / (1 - rho * f);
      const double transport = gather ? 0.02 * 0.1 * b : 0.1 * b / std::sqrt(f * o.monteCarlo.rays / 2 * 3);
      const double sigma = std::sqrt(ref[p].standardError * ref[p].standardError + sky * sky + transport * transport);
      const double bias = 1.4e-4 * b + 1.3e-3 * b;
      EXPECT_NEAR(b, ref[p].mean, 5 * sigma + bias) << (gather ? "gather" : "hmc") << ", patch " << p;
    }
  }
}

}  // namespace
}  // namespace radmesh
