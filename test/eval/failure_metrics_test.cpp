// Tests of the failure measures (eval/failure_metrics.h) on hand-split meshes of the
// "where methods fail" scenes, where the expected counts follow from the geometry alone.
#include "eval/failure_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "scene/obj_reader.h"
#include "support/test_scenes.h"

namespace radmesh {
namespace {

using test::loadScene;

/// The top element of the patch whose centroid is c (the scenes' patches have distinct centroids).
ElementId patchAt(const RadiosityMesh& mesh, const Vec3& c) {
  for (std::uint32_t p = 0; p < mesh.patchCount(); ++p)
    if ((mesh.centroid(mesh.topElement(p)) - c).norm() < 1e-6) return mesh.topElement(p);
  ADD_FAILURE() << "no patch centred at " << c.transpose();
  return 0;
}

/// Splits every leaf below e down to depth `depth` (relative to the mesh's top).
void splitTo(RadiosityMesh& mesh, ElementId e, int depth) {
  if (mesh.depth(e) >= depth) return;
  if (mesh.isLeaf(e)) mesh.split(e);
  const ElementId first = mesh.firstChild(e);
  for (ElementId c = first; c < first + 4; ++c) splitTo(mesh, c, depth);
}

TEST(FailureMetrics, EdgeRefinementCountsLeavesBesideTheEdgeAtTheFloor) {
  const Scene scene = loadScene("shared_edge");
  RadiosityMesh mesh(scene);
  const Vec3 a(0, 0, 0), b(0, 0, 1);
  // Unit squares: centroids 0.5 from the edge, within sqrt(1); 0.25 ≥ 0.1 so both can split.
  EdgeRefinement r = edgeRefinement(mesh, a, b, 0.1, 12);
  EXPECT_EQ(r.band, 2u);
  EXPECT_EQ(r.atFloor, 0u);
  EXPECT_EQ(summarize(mesh).leaves, 2u);  // the emitter is not counted
  mesh.split(patchAt(mesh, Vec3(0.5, 0, 0.5)));
  mesh.split(patchAt(mesh, Vec3(0, 0.5, 0.5)));
  // Children of area 0.25 (side 0.5): the two per square at distance 0.25 are in the band, the
  // two at 0.75 are not; 0.25 / 4 < 0.1, so all four are at the floor.
  r = edgeRefinement(mesh, a, b, 0.1, 12);
  EXPECT_EQ(r.band, 4u);
  EXPECT_EQ(r.atFloor, 4u);
  EXPECT_DOUBLE_EQ(r.fraction(), 1.0);
  // With a smaller minimum area they can split again: none at the floor; max depth 1 puts them there.
  EXPECT_EQ(edgeRefinement(mesh, a, b, 0.01, 12).atFloor, 0u);
  EXPECT_EQ(edgeRefinement(mesh, a, b, 0.01, 1).atFloor, 4u);
  const MeshSummary s = summarize(mesh);
  EXPECT_EQ(s.leaves, 8u);
  EXPECT_EQ(s.maxDepth, 1);
  EXPECT_DOUBLE_EQ(s.minLeafArea, 0.25);
}

TEST(FailureMetrics, LeafDensityRatioUnderTheOccluder) {
  const Scene scene = loadScene("small_occluder");
  RadiosityMesh mesh(scene);
  const Box floor{Vec3(-1, -1e-6, -1), Vec3(1, 1e-6, 1)};
  const Box shadow{Vec3(-0.2, -1e-6, -0.2), Vec3(0.2, 1e-6, 0.2)};
  const ElementId top = patchAt(mesh, Vec3(0, 0, 0));
  splitTo(mesh, top, 3);  // 64 leaves of side 0.25: 4 (centroids at ±0.125) in the shadow box
  DensityRatio d = leafDensityRatio(mesh, floor, shadow);
  EXPECT_EQ(d.insideLeaves, 4u);
  EXPECT_EQ(d.outsideLeaves, 60u);
  EXPECT_DOUBLE_EQ(d.ratio(), 1.0);  // uniform mesh
  // Split the four central leaves once more: 16 leaves (centroids at ±0.0625, ±0.1875) on the
  // same 0.25 area, so the density there is 4 times the open floor's.
  for (double x : {-0.1, 0.1})
    for (double z : {-0.1, 0.1}) mesh.split(mesh.leafContaining(top, Vec3(x, 0, z)));
  d = leafDensityRatio(mesh, floor, shadow);
  EXPECT_EQ(d.insideLeaves, 16u);
  EXPECT_DOUBLE_EQ(d.ratio(), 4.0);
}

TEST(FailureMetrics, UnneededSplitsCompareTheChildrensDirectRadiosity) {
  const Scene scene = loadScene("smooth_floor");
  RadiosityMesh mesh(scene);
  EXPECT_EQ(unneededSplits(mesh, 0.01).terminalSplits, 0u);  // nothing split
  const ElementId top = patchAt(mesh, Vec3(0, 0, 0));
  mesh.split(top);
  // The four children are mirror images of each other under the centred light: equal
  // radiosity, so the split was not needed at any tolerance.
  UnneededSplits u = unneededSplits(mesh, 1e-9);
  EXPECT_EQ(u.terminalSplits, 1u);
  EXPECT_EQ(u.unneeded, 1u);
  // Splitting the child at (1, 1): its children at 0.5·√2 and 1.5·√2 from the light's axis see
  // the 4 x 4 light 4 above at different angles, so their form factors differ by well over 1 %
  // (the field falls by about a factor 2 from the centre to the corner) but not by 99 %.
  mesh.split(mesh.leafContaining(top, Vec3(1, 0, 1)));
  u = unneededSplits(mesh, 0.01);
  EXPECT_EQ(u.terminalSplits, 1u);  // the top's split is no longer terminal
  EXPECT_EQ(u.unneeded, 0u);
  EXPECT_EQ(unneededSplits(mesh, 0.99).unneeded, 1u);
}

TEST(FailureMetrics, AsymmetricLeafFractionFindsUnmirroredLeaves) {
  const Scene scene = loadScene("symmetric_room");
  RadiosityMesh mesh(scene);
  EXPECT_EQ(asymmetricLeafFraction(mesh, 0.0, 1e-3), 0.0);  // the scene is symmetric about x = 0
  const ElementId floor = patchAt(mesh, Vec3(0, 0, 1));
  mesh.split(floor);  // children at x = ±0.5: still symmetric
  EXPECT_EQ(asymmetricLeafFraction(mesh, 0.0, 1e-3), 0.0);
  mesh.split(mesh.leafContaining(floor, Vec3(0.5, 0, 1.5)));
  // 16 leaves: 9 other patches, 3 floor children, 4 grandchildren. Unmatched: the 4
  // grandchildren and the mirror child at (-0.5, 0, 1.5) (its mirror was split).
  EXPECT_EQ(mesh.leafCount(), 16u);
  EXPECT_DOUBLE_EQ(asymmetricLeafFraction(mesh, 0.0, 1e-3), 5.0 / 16.0);
  mesh.split(mesh.leafContaining(floor, Vec3(-0.5, 0, 1.5)));
  EXPECT_EQ(asymmetricLeafFraction(mesh, 0.0, 1e-3), 0.0);
}

}  // namespace
}  // namespace radmesh
