// Tests of the probe classification into error regions and of the per-region error metrics.
#include <gtest/gtest.h>

#include <cmath>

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
