// Tests of the probe classification into error regions and of the per-region error metrics.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <sstream>

#include "eval/error.h"
#include "scene/obj_reader.h"
#include "support/test_scenes.h"

namespace radmesh {
namespace {

using test::loadScene;

constexpr std::uint8_t kPenumbra = 1, kConcave = 2, kLitFloor = 4;

TEST(ProbeRegions, CornellPointsLandInTheRightRegions) {
  const Scene scene = loadScene("cornell_box");
  const Visibility visibility(scene);
  // Patch 0 is the floor (+y), patch 19 the tall block's top (y = 330), see cornell_box.obj.
  ASSERT_GT(scene.patches[0].normal.y(), 0.99);
  ASSERT_GT(scene.patches[19].normal.y(), 0.99);
  ASSERT_NEAR(scene.corner(scene.patches[19], 0).y(), 330, 1e-9);
  const std::vector<Probe> probes = {
      {0, Vec3(500, 0, 60), 1},          // open floor: the segments to the light pass beside both blocks
      {0, Vec3(180, 0, 170), 1},         // under the short block: umbra
      {0, Vec3(400, 0, 554), 1},         // 5 mm from the back wall: concave crease
      {0, Vec3(211.5, 0, 84.7), 1},      // 5 mm in front of a short-block side, on the floor
      {19, Vec3(345.5, 330, 276.3), 1},  // 5 mm inside a convex edge of the tall block's top
  };
  const ProbeRegions r = classifyProbes(scene, visibility, probes);
  ASSERT_EQ(r.mask.size(), probes.size());
  ASSERT_EQ(r.names, (std::vector<std::string>{"penumbra", "concave_edges", "open_lit_floor"}));
  // Band = 2 % of the box's diagonal (≈ 963 mm): ≈ 19 mm, so the 5 mm points are inside.
  EXPECT_NEAR(r.edgeBand, 0.02 * std::sqrt(556.0 * 556 + 548.8 * 548.8 + 559.2 * 559.2), 1e-9);
  EXPECT_EQ(r.visibleFraction[0], 1.0);
  EXPECT_EQ(r.mask[0], kLitFloor);
  EXPECT_EQ(r.visibleFraction[1], 0.0);
  EXPECT_EQ(r.mask[1], 0);
  EXPECT_TRUE(r.mask[2] & kConcave);
  EXPECT_TRUE(r.mask[3] & kConcave);
  // The block top is lit from straight above and its edge is convex: no band. It faces up,
  // so it is "open lit floor" too (the rule is about orientation and light, not height).
  EXPECT_EQ(r.visibleFraction[4], 1.0);
  EXPECT_EQ(r.mask[4], kLitFloor);
}

TEST(ProbeRegions, TheConcaveBandFollowsATessellatedCreaseAlongItsWholeLength) {
  // A 4 × 4 m floor (y = 0) of 40 × 40 quads meeting a 4 × 2 m wall (z = 4, facing −z) of
  // 40 × 20 quads. Band d = 2 % of the diagonal √(4² + 2² + 4²) = 6: 0.12 m, more than a
  // quad's 0.1 m, so the crease search's and the band's grids (cells ≥ d) hold each patch and
  // segment in several cells. A crease edge is an edge within d of a non-coplanar patch it
  // faces: the floor's edges at z = 4 and z = 3.9 (0.1 m from the wall) and the wall's at
  // y = 0 and y = 0.1. So a floor point δ from the wall is in the band exactly when
  // δ ≤ 0.1 + 0.12 = 0.22 (its distance to the z = 3.9 line, δ − 0.1, at most d; the wall's
  // edges add nothing nearer), wherever along the crease it lies.
  std::ostringstream obj;
  constexpr int kSteps = 40;
  constexpr double kStep = 0.1;
  int vertices = 0;
  auto quad = [&](const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    for (const Vec3& p : {a, b, c, d}) obj << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    obj << "f " << vertices + 1 << ' ' << vertices + 2 << ' ' << vertices + 3 << ' ' << vertices + 4 << '\n';
    vertices += 4;
  };
  for (int i = 0; i < kSteps; ++i)
    for (int j = 0; j < kSteps; ++j) {  // floor, counter-clockwise seen from +y
      const double x = i * kStep, z = j * kStep;
      quad({x, 0, z}, {x, 0, z + kStep}, {x + kStep, 0, z + kStep}, {x + kStep, 0, z});
    }
  for (int i = 0; i < kSteps; ++i)
    for (int j = 0; j < kSteps / 2; ++j) {  // wall, counter-clockwise seen from −z
      const double x = i * kStep, y = j * kStep;
      quad({x, y, 4}, {x, y + kStep, 4}, {x + kStep, y + kStep, 4}, {x + kStep, y, 4});
    }
  std::istringstream in(obj.str());
  SceneLighting sky;  // no emitter: lit by a sky (the classification needs no light here)
  sky.sky = Rgb{1, 1, 1};
  const Scene scene =
      parseObj(in, "crease.obj", [](const std::string&) { return std::unique_ptr<std::istream>(); }, sky);
  ASSERT_EQ(scene.patches.size(), static_cast<std::size_t>(kSteps * kSteps + kSteps * kSteps / 2));
  ASSERT_GT(scene.patches[0].normal.y(), 0.99);
  ASSERT_LT(scene.patches.back().normal.z(), -0.99);
  const Visibility visibility(scene);
  std::vector<Probe> probes;
  std::vector<bool> inBand;
  for (double x : {0.05, 1.37, 2.91, 3.95})
    for (double delta : {0.01, 0.06, 0.11, 0.13, 0.21, 0.23, 0.5, 2.0}) {
      probes.push_back({0, Vec3(x, 0, 4 - delta), 1});
      inBand.push_back(delta <= 0.22);
    }
  const ProbeRegions r = classifyProbes(scene, visibility, probes);
  EXPECT_NEAR(r.edgeBand, 0.12, 1e-12);
  for (std::size_t k = 0; k < probes.size(); ++k)
    EXPECT_EQ(static_cast<bool>(r.mask[k] & kConcave), inBand[k])
        << "probe at x " << probes[k].point.x() << ", " << 4 - probes[k].point.z() << " m from the wall";
}

TEST(ProbeRegions, TheConcaveBandFindsACreaseBetweenPatchesTiltedAcrossTheScene) {
  // A valley of two 4 m wide slopes meeting along x = 4, y = 0 (normals (±1, 1, 0)/√2, facing
  // each other): each slope's box spans all three axes, over more cells than the crease grid
  // files a box under, so only its list of large boxes finds them. Band d = 2 % of the
  // diagonal √(8² + 4² + 4²): 0.196. A probe on a slope δ from the valley line is in the band
  // exactly when δ ≤ d.
  std::istringstream in(
      "v 0 4 0\nv 4 0 0\nv 4 0 4\nv 0 4 4\n"  // left slope, normal (1, 1, 0)/√2
      "v 4 0 0\nv 8 4 0\nv 8 4 4\nv 4 0 4\n"  // right slope, normal (−1, 1, 0)/√2
      "f 1 4 3 2\nf 5 8 7 6\n");
  SceneLighting sky;
  sky.sky = Rgb{1, 1, 1};
  const Scene scene =
      parseObj(in, "valley.obj", [](const std::string&) { return std::unique_ptr<std::istream>(); }, sky);
  ASSERT_EQ(scene.patches.size(), 2u);
  ASSERT_GT(scene.patches[0].normal.x(), 0.7);
  ASSERT_LT(scene.patches[1].normal.x(), -0.7);
  const Visibility visibility(scene);
  const Vec3 up = Vec3(-1, 1, 0).normalized();  // up the left slope, away from the valley
  std::vector<Probe> probes;
  std::vector<bool> inBand;
  for (double delta : {0.05, 0.15, 0.19, 0.21, 0.5, 2.0}) {
    probes.push_back({0, Vec3(4, 0, 1.3) + delta * up, 1});
    inBand.push_back(delta <= 0.196);
  }
  const ProbeRegions r = classifyProbes(scene, visibility, probes);
  EXPECT_NEAR(r.edgeBand, 0.02 * std::sqrt(96.0), 1e-12);
  for (std::size_t k = 0; k < probes.size(); ++k)
    EXPECT_EQ(static_cast<bool>(r.mask[k] & kConcave), inBand[k]) << "probe " << k;
}

TEST(ProbeRegions, PenumbraProbesArePartialWithFinerSamplingToo) {
  // Every probe the 48-sample rule calls penumbra sees some but not all of the light with an
  // independent 512-sample set too (a hard 0 or 1 there would mean the rule flags noise).
  // Finer sampling can still put a probe with 3/48 at 0 only if the light subtends < 1/48 of
  // its visible part, so allow up to 5 % of them to be outside (0, 1).
  const Scene scene = loadScene("cornell_box");
  const Visibility visibility(scene);
  const auto probes = stratifiedProbes(scene, 3000, 4, 7);
  const ProbeRegions r = classifyProbes(scene, visibility, probes);
  const auto fine = emitterVisibleFraction(scene, visibility, probes, 512, 99);
  int penumbra = 0, inconsistent = 0, floor = 0;
  for (std::size_t k = 0; k < probes.size(); ++k) {
    EXPECT_GE(r.visibleFraction[k], 0.0);
    EXPECT_LE(r.visibleFraction[k], 1.0);
    if (r.mask[k] & kLitFloor) {
      ++floor;
      EXPECT_GT(scene.patches[probes[k].patch].normal.y(), 0.9);
    }
    if (!(r.mask[k] & kPenumbra)) continue;
    ++penumbra;
    if (!(fine[k] > 0 && fine[k] < 1)) ++inconsistent;
  }
  // Both blocks cast soft shadows on the floor and walls: many penumbra probes, many lit floor.
  EXPECT_GT(penumbra, 30);
  EXPECT_GT(floor, 30);
  EXPECT_LE(inconsistent, penumbra / 20);
}

TEST(MeshError, RegionMetricsUseOnlyTheirProbes) {
  // Receiver of parallel_squares split in four with stored radiosity 1.1, 1.2, 1.3, 1.4; the
  // reference says 1 everywhere. A region holding exactly the probes of child 2 has relative
  // L2 = 0.3 exactly (flat); the whole receiver mixes the four.
  const Scene scene = loadScene("parallel_squares");
  RadiosityMesh mesh(scene);
  const std::uint32_t receiver = scene.materials[scene.patches[0].material].isEmitter() ? 1 : 0;
  const ElementId first = mesh.split(receiver);
  std::vector<Rgb> radiosity(mesh.elementCount(), Rgb::grey(7));
  for (int c = 0; c < 4; ++c) radiosity[first + c] = Rgb::grey(1.1 + 0.1 * c);
  mesh.storeRadiosity(radiosity);
  Reference ref;
  ProbeRegions regions;
  regions.names = {"child2"};
  for (const Probe& p : stratifiedProbes(scene, 64, 64, 3)) {
    ref.probes.push_back(p);
    ref.radiosity.push_back(Rgb::grey(1.0));
    ref.standardError.push_back(Rgb::grey(0.01));
    const bool inChild = p.patch == receiver && mesh.leafContaining(receiver, p.point) == first + 2;
    regions.mask.push_back(inChild ? 1 : 0);
  }
  const MeshError e = meshError(mesh, mesh.toExportMesh(), ref, regions);
  ASSERT_EQ(e.regions.count("child2"), 1u);
  const RegionError& child = e.regions.at("child2");
  EXPECT_EQ(child.probes, 16u);  // an even 8 × 8 grid puts a quarter of the probes in each child
  EXPECT_NEAR(child.area, scene.patches[receiver].area / 4, 1e-9 * scene.patches[receiver].area);
  EXPECT_NEAR(child.flat.relativeL2Luminance, 0.3, 1e-12);
  EXPECT_GT(std::abs(e.flat.relativeL2Luminance - 0.3), 0.01);
  regions.mask.pop_back();
  EXPECT_THROW(meshError(mesh, mesh.toExportMesh(), ref, regions), std::invalid_argument);
}

}  // namespace
}  // namespace radmesh
