// Tests of the global-line estimates of the visibility mutual informations and of Δ.
#include "eval/discretisation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "scene/obj_reader.h"

namespace radmesh {
namespace {

Scene loadScene(const std::string& name) { return readObj(std::string(RADMESH_DATA_DIR) + "/scenes/" + name + ".obj"); }

void splitAll(RadiosityMesh& mesh) {
  for (ElementId e : mesh.leaves()) mesh.split(e);
}

TEST(Discretisation, CubeFacesMatchTheClosedFormDiscreteMI) {
  const Scene scene = loadScene("furnace_cube");
  const Visibility visibility(scene);
  const RadiosityMesh mesh(scene);
  const DiscretisationEstimate d = estimateDiscretisation(mesh, visibility, 200000, 1);
  // Closed forms (FACTS.md), a_j = 1/6: Id = F_opp log2(6 F_opp) + 4 F_adj log2(6 F_adj).
  const double fOpp = 0.199825, fAdj = 0.200044;
  const double exact = fOpp * std::log2(6 * fOpp) + 4 * fAdj * std::log2(6 * fAdj);
  std::printf("cube faces: Id %.6f (corrected %.6f), exact %.6f, Ic %.6f, segments %llu\n", d.discreteMI,
              d.discreteMICorrected, exact, d.continuousMI, static_cast<unsigned long long>(d.segments));
  // Tolerance: ~62 % of the 200k lines cross the cube (mean projected area A/4 = 1.5 over the
  // disc π·0.875²), giving N_i ≈ 4e4 ends per face. Since Σ_j δF_ij = 0 in a closed scene, the
  // first-order error is Σ_j δF_ij (log2(6F_ij) − mean) with log2 spread 1.6e-3 and
  // δF ≈ sqrt(0.2·0.8/4e4) = 2e-3: ~3e-6. The second-order (plug-in) bias is
  // (K−1)/(2 N_i ln 2) = 4/(2·4e4·0.69) ≈ 7e-5. So 1e-3 is > 10 × the expected error.
  EXPECT_NEAR(d.discreteMI, exact, 1e-3);
  EXPECT_NEAR(d.discreteMICorrected, exact, 1e-3);
  EXPECT_GT(d.segments, 100000u);
  EXPECT_EQ(d.leafPairs, 15u);  // every face sees the other five; a face never sees itself
  // Ic is the least upper bound of Id.
  EXPECT_GT(d.continuousMI, d.discreteMICorrected);
  EXPECT_GT(d.error, 0.0);
  EXPECT_LT(d.error, 1.0);
}

TEST(Discretisation, ErrorFallsAsTheCubeIsRefined) {
  const Scene scene = loadScene("furnace_cube");
  const Visibility visibility(scene);
  RadiosityMesh mesh(scene);
  double previousError = 2, previousIc = 0;
  for (int depth = 0; depth <= 2; ++depth) {
    const DiscretisationEstimate d = estimateDiscretisation(mesh, visibility, 400000, 2);
    std::printf("depth %d, %zu leaves: Ic %.5f Id %.5f (corrected %.5f) delta %.4f (uncorrected %.4f) pairs %llu\n",
                depth, mesh.leafCount(), d.continuousMI, d.discreteMI, d.discreteMICorrected, d.error,
                d.errorUncorrected, static_cast<unsigned long long>(d.leafPairs));
    EXPECT_GE(d.error, 0.0);
    EXPECT_LE(d.error, 1.0);
    EXPECT_LT(d.error, previousError);
    // Ic does not depend on the mesh: same lines, same kernel samples; only the leaf-stratified
    // weights a_i/N_i (vs 1/N) change, by ~1/sqrt(N_i) ≤ 1/sqrt(5e3) ≈ 1.4 % per leaf at depth 2
    // and far less in the area-weighted sum; 2 % bounds it.
    if (depth > 0) {
      EXPECT_NEAR(d.continuousMI, previousIc, 0.02 * previousIc);
    }
    previousError = d.error;
    previousIc = d.continuousMI;
    splitAll(mesh);
  }
}

TEST(Discretisation, DeterministicInSeed) {
  const Scene scene = loadScene("cornell_box");
  const Visibility visibility(scene);
  const RadiosityMesh mesh(scene);
  const auto a = estimateDiscretisation(mesh, visibility, 20000, 5);
  const auto b = estimateDiscretisation(mesh, visibility, 20000, 5);
  const auto c = estimateDiscretisation(mesh, visibility, 20000, 6);
  EXPECT_EQ(a.discreteMI, b.discreteMI);
  EXPECT_EQ(a.continuousMI, b.continuousMI);
  EXPECT_NE(a.continuousMI, c.continuousMI);
  EXPECT_GT(a.segments, 0u);
}

}  // namespace
}  // namespace radmesh
