// Tests of the global-line estimates of the visibility mutual informations and of Δ.
#include "eval/discretisation.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <map>

#include "scene/obj_reader.h"
#include "support/test_scenes.h"

namespace radmesh {
namespace {

using test::loadScene;

/// Unit geodesic sphere (icosahedron, each triangle split in four `levels` times, vertices
/// pushed onto the sphere), faces wound so their normals point inwards.
Scene geodesicSphere(int levels) {
  Scene scene;
  scene.name = "sphere";
  const double t = (1 + std::sqrt(5.0)) / 2;
  for (const auto& v : {Vec3(-1, t, 0), Vec3(1, t, 0), Vec3(-1, -t, 0), Vec3(1, -t, 0), Vec3(0, -1, t), Vec3(0, 1, t),
                        Vec3(0, -1, -t), Vec3(0, 1, -t), Vec3(t, 0, -1), Vec3(t, 0, 1), Vec3(-t, 0, -1), Vec3(-t, 0, 1)})
    scene.positions.push_back(v.normalized());
  std::vector<std::array<std::uint32_t, 3>> faces = {
      {0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
      {3, 9, 4},  {3, 4, 2}, {3, 2, 6}, {3, 6, 8},  {3, 8, 9},   {4, 9, 5}, {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoints;
    auto mid = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      auto [it, fresh] = midpoints.try_emplace(key, static_cast<std::uint32_t>(scene.positions.size()));
      if (fresh) scene.positions.push_back((scene.positions[a] + scene.positions[b]).normalized());
      return it->second;
    };
    std::vector<std::array<std::uint32_t, 3>> next;
    for (const auto& [a, b, c] : faces) {
      const std::uint32_t ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
      next.insert(next.end(), {{a, ab, ca}, {b, bc, ab}, {c, ca, bc}, {ab, bc, ca}});
    }
    faces = std::move(next);
  }
  Material m;
  m.name = "white";
  m.reflectance = Rgb::grey(0.5);
  scene.materials.push_back(m);
  for (const auto& [a, b, c] : faces) {
    Patch p;
    // The icosahedron list is wound outwards; reverse it for inward normals.
    p.corners = {a, c, b, 0};
    p.cornerCount = 3;
    const Vec3 n = (scene.positions[c] - scene.positions[a]).cross(scene.positions[b] - scene.positions[a]);
    p.area = 0.5 * n.norm();
    p.normal = n.normalized();
    scene.patches.push_back(p);
  }
  return scene;
}

TEST(Discretisation, ContinuousMIVanishesInsideASphere) {
  // Inside a sphere F(x,y) = 1/A_T for all x, y (FACTS.md), so every segment's log2(A_T F) is 0
  // and Ic = 0. A geodesic sphere is flat-faceted: its kernel deviates by the facet normals'
  // tilt α from the radius, and Ic (a Kullback-Leibler divergence from the constant kernel) is
  // second order in that deviation, so it falls ~4× per subdivision (α halves). Check both:
  // small against the cube's 1.6 bits, and falling by more than 2.5× from 1280 to 5120 faces.
  // Noise: per-segment log2 values spread ≲ 0.1, ~64k segments (a third of the lines meet the
  // unit sphere inside the box's bounding sphere of radius √3·1.01): σ(Ic) ≈ 4e-4.
  double previous = 0;
  for (int levels = 3; levels <= 4; ++levels) {
    const Scene scene = geodesicSphere(levels);
    ASSERT_EQ(scene.patches.size(), 20u << (2 * levels));
    ASSERT_LT(scene.patches[0].normal.dot(scene.positions[scene.patches[0].corners[0]]), 0);  // inward
    const Visibility visibility(scene);
    const RadiosityMesh mesh(scene);
    const DiscretisationEstimate d = estimateDiscretisation(mesh, visibility, 200000, 3);
    std::printf("sphere, %zu faces: Ic %.6f, segments %llu\n", scene.patches.size(), d.continuousMI,
                static_cast<unsigned long long>(d.segments));
    EXPECT_GT(d.segments, 50000u);
    EXPECT_LT(std::abs(d.continuousMI), 0.03);
    if (levels > 3) {
      EXPECT_LT(d.continuousMI, previous / 2.5);
    }
    previous = d.continuousMI;
  }
}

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
  std::printf("cube faces: Id %.6f (corrected %.6f), exact %.6f, Ic %.6f, segments %llu\n", d.discreteMI, d.discreteMICorrected,
              exact, d.continuousMI, static_cast<unsigned long long>(d.segments));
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
    std::printf("depth %d, %zu leaves: Ic %.5f Id %.5f (corrected %.5f) delta %.4f (uncorrected %.4f) pairs %llu\n", depth,
                mesh.leafCount(), d.continuousMI, d.discreteMI, d.discreteMICorrected, d.error, d.errorUncorrected,
                static_cast<unsigned long long>(d.leafPairs));
    EXPECT_GE(d.error, 0.0);
    EXPECT_LE(d.error, 1.0);
    EXPECT_LT(d.error, previousError);
    // Ic does not depend on the mesh: same lines, same kernel samples, stratified by patch
    // (only the summation order is the same too, so it is equal to rounding).
    if (depth > 0) {
      EXPECT_NEAR(d.continuousMI, previousIc, 1e-12 * previousIc);
    }
    // The leaf pairs stay well sampled here (≥ 50 ends per pair at depth 2), so the bias
    // correction is a small part of Ic − Id.
    EXPECT_LT(d.biasBits, 0.1 * (d.continuousMI - d.discreteMICorrected));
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
