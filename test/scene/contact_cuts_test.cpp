// Tests of cutAtContacts and removePatches on small scenes built in memory.
#include "scene/contact_cuts.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace radmesh {
namespace {

/// Adds a planar polygon (counter-clockwise seen from its normal) as one patch of `material`,
/// with its own copies of the corners (a crease on every side, as the OBJ reader shares none).
void addPatch(Scene& s, const std::vector<Vec3>& corners, std::uint32_t material) {
  Patch p;
  p.cornerCount = static_cast<std::uint8_t>(corners.size());
  for (std::size_t k = 0; k < corners.size(); ++k) {
    p.corners[k] = static_cast<std::uint32_t>(s.positions.size());
    s.positions.push_back(corners[k]);
  }
  const Vec3 n = (corners[1] - corners[0]).cross(corners[2] - corners[0]) +
                 (corners.size() == 4 ? (corners[2] - corners[0]).cross(corners[3] - corners[0]) : Vec3::Zero());
  p.normal = n.normalized();
  p.area = 0.5 * n.norm();
  p.material = material;
  s.patches.push_back(p);
}

/// A 10 × 10 floor (y = 0, facing up), and a box x, z in [4, 6], y in [0, 1] standing on it:
/// four sides and a top, facing out, no bottom.
Scene boxOnFloor() {
  Scene s;
  s.materials = {Material{"floor", Rgb(0.5, 0.5, 0.5), Rgb()}, Material{"box", Rgb(0.5, 0.5, 0.5), Rgb()}};
  addPatch(s, {{0, 0, 0}, {0, 0, 10}, {10, 0, 10}, {10, 0, 0}}, 0);
  const double a = 4, b = 6, h = 1;
  addPatch(s, {{a, 0, a}, {a, 0, b}, {a, h, b}, {a, h, a}}, 1);  // -x
  addPatch(s, {{b, 0, a}, {b, h, a}, {b, h, b}, {b, 0, b}}, 1);  // +x
  addPatch(s, {{a, 0, a}, {a, h, a}, {b, h, a}, {b, 0, a}}, 1);  // -z
  addPatch(s, {{a, 0, b}, {b, 0, b}, {b, h, b}, {a, h, b}}, 1);  // +z
  addPatch(s, {{a, h, a}, {a, h, b}, {b, h, b}, {b, h, a}}, 1);  // top
  return s;
}

double floorArea(const Scene& s) {
  double area = 0;
  for (const Patch& p : s.patches)
    if (p.material == 0) area += p.area;
  return area;
}

TEST(ContactCuts, ABoxOnAFloorCutsTheFloorAlongItsFootprintOnly) {
  Scene s = boxOnFloor();
  const ContactCuts cuts = cutAtContacts(s);
  EXPECT_EQ(cuts.cutPatches, 1u);  // the floor; the box's faces stand on nothing
  // Four footprint edges, each splitting the one piece it crosses: 1 + 4 pieces, each a quad.
  EXPECT_EQ(cuts.pieces.size(), 5u);
  EXPECT_NEAR(floorArea(s), 100.0, 1e-9);
  // Exactly one piece is the footprint, 2 × 2.
  int footprints = 0;
  for (std::uint32_t p : cuts.pieces) {
    const Patch& piece = s.patches[p];
    EXPECT_EQ(piece.material, 0u);
    EXPECT_NEAR(piece.normal.y(), 1.0, 1e-12);
    Vec3 centroid = Vec3::Zero();
    for (int k = 0; k < piece.cornerCount; ++k) {
      EXPECT_NEAR(s.corner(piece, k).y(), 0.0, 1e-12);  // on the floor's plane
      centroid += s.corner(piece, k);
    }
    centroid /= piece.cornerCount;
    if (centroid.x() > 4 && centroid.x() < 6 && centroid.z() > 4 && centroid.z() < 6) {
      ++footprints;
      EXPECT_NEAR(piece.area, 4.0, 1e-9);
    }
  }
  EXPECT_EQ(footprints, 1);
  // Every contact edge now lies on piece boundaries: a second pass finds nothing to cut.
  const std::size_t patchCount = s.patches.size();
  EXPECT_EQ(cutAtContacts(s).cutPatches, 0u);
  EXPECT_EQ(s.patches.size(), patchCount);
}

TEST(ContactCuts, AFaceJustInFrontOfAWallAndFacingItCutsTheWallAlongItsOutline) {
  // A 10 × 10 wall (x = 0, facing +x) and, 1 mm in front of it, a 2 × 2 panel facing the wall
  // (a bookcase's back): the gap is under kClosedGap of the diagonal (1e-4 of 14.2), so the wall
  // is cut along the panel's outline, projected, and one piece is exactly what the panel covers.
  Scene s;
  s.materials = {Material{"wall", Rgb(0.5, 0.5, 0.5), Rgb()}, Material{"back", Rgb(0.5, 0.5, 0.5), Rgb()}};
  addPatch(s, {{0, 0, 0}, {0, 10, 0}, {0, 10, 10}, {0, 0, 10}}, 0);
  const double g = 1e-3;
  addPatch(s, {{g, 4, 4}, {g, 4, 6}, {g, 6, 6}, {g, 6, 4}}, 1);  // facing −x
  ASSERT_LT(s.patches[1].normal.x(), -0.999);
  const ContactCuts cuts = cutAtContacts(s);
  EXPECT_EQ(cuts.cutPatches, 1u);  // the wall; nothing lies in the panel's plane
  int covered = 0;
  double area = 0;
  for (const Patch& p : s.patches) {
    if (p.material != 0) continue;
    area += p.area;
    Vec3 c = Vec3::Zero();
    for (int k = 0; k < p.cornerCount; ++k) {
      EXPECT_NEAR(s.corner(p, k).x(), 0.0, 1e-12);  // in the wall's plane, not the panel's
      c += s.corner(p, k);
    }
    c /= p.cornerCount;
    if (c.y() > 4 && c.y() < 6 && c.z() > 4 && c.z() < 6) {
      ++covered;
      EXPECT_NEAR(p.area, 4.0, 1e-9);
    }
  }
  EXPECT_EQ(covered, 1);
  EXPECT_NEAR(area, 100.0, 1e-9);
  // A gap ten times kClosedGap (of this scene's diagonal) is open: nothing is cut.
  Scene open;
  open.materials = s.materials;
  addPatch(open, {{0, 0, 0}, {0, 10, 0}, {0, 10, 10}, {0, 0, 10}}, 0);
  const double wide = 10 * kClosedGap * std::sqrt(0.2 * 0.2 + 100 + 100);
  addPatch(open, {{wide, 4, 4}, {wide, 4, 6}, {wide, 6, 6}, {wide, 6, 4}}, 1);
  EXPECT_EQ(cutAtContacts(open).cutPatches, 0u);
  // Nor does a panel facing away from the wall (its back to it) cut it.
  Scene away;
  away.materials = s.materials;
  addPatch(away, {{0, 0, 0}, {0, 10, 0}, {0, 10, 10}, {0, 0, 10}}, 0);
  addPatch(away, {{g, 4, 4}, {g, 6, 4}, {g, 6, 6}, {g, 4, 6}}, 1);  // facing +x
  EXPECT_EQ(cutAtContacts(away).cutPatches, 0u);
}

TEST(ContactCuts, WallsMeetingAFloorAtItsBoundaryAndCoplanarNeighboursCutNothing) {
  Scene s;
  s.materials = {Material{"m", Rgb(0.5, 0.5, 0.5), Rgb()}};
  addPatch(s, {{0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {1, 0, 0}}, 0);  // floor
  addPatch(s, {{1, 0, 0}, {1, 0, 1}, {2, 0, 1}, {2, 0, 0}}, 0);  // its coplanar neighbour
  addPatch(s, {{0, 0, 0}, {0, 1, 0}, {0, 1, 1}, {0, 0, 1}}, 0);  // a wall on the floor's edge x = 0
  const std::size_t before = s.patches.size();
  EXPECT_EQ(cutAtContacts(s).cutPatches, 0u);
  EXPECT_EQ(s.patches.size(), before);
}

TEST(ContactCuts, ASurfaceHangingBelowAPlaneDoesNotCutIt) {
  // A panel whose top edge touches the floor's plane from behind (below) is not standing on the
  // lit side: the floor's back is never lit, so there is nothing to cut for.
  Scene s;
  s.materials = {Material{"m", Rgb(0.5, 0.5, 0.5), Rgb()}};
  addPatch(s, {{0, 0, 0}, {0, 0, 2}, {2, 0, 2}, {2, 0, 0}}, 0);
  addPatch(s, {{1, 0, 0.5}, {1, -1, 0.5}, {1, -1, 1.5}, {1, 0, 1.5}}, 0);
  EXPECT_EQ(cutAtContacts(s).cutPatches, 0u);
}

TEST(ContactCuts, AnEdgeOnlyTouchingTheFloorAtAPointCutsNothing) {
  // A slanted panel resting on one corner: no edge lies in the floor's plane.
  Scene s;
  s.materials = {Material{"m", Rgb(0.5, 0.5, 0.5), Rgb()}};
  addPatch(s, {{0, 0, 0}, {0, 0, 2}, {2, 0, 2}, {2, 0, 0}}, 0);
  addPatch(s, {{1, 0, 1}, {1.5, 0.5, 1}, {1.5, 1, 1.5}}, 0);
  EXPECT_EQ(cutAtContacts(s).cutPatches, 0u);
}

TEST(ContactCuts, ATriangleFootprintOnATriangleFloorGivesConvexPiecesThatTileIt) {
  // A floor triangle and a tent-shaped wall standing on it along a slanted line: the pieces are
  // convex, lie in the plane, and their areas sum to the floor's.
  Scene s;
  s.materials = {Material{"m", Rgb(0.5, 0.5, 0.5), Rgb()}};
  addPatch(s, {{0, 0, 0}, {0, 0, 4}, {4, 0, 0}}, 0);
  addPatch(s, {{0.5, 0, 0.5}, {1.5, 0, 1.7}, {1, 1, 1.1}}, 0);
  const double area = s.patches[0].area;
  const ContactCuts cuts = cutAtContacts(s);
  ASSERT_EQ(cuts.cutPatches, 1u);
  // At least the two sides of the wall's line (the floor is more than kContactPieceSize × the
  // 1.56-long edge, so it is first split away from it too).
  ASSERT_GE(cuts.pieces.size(), 2u);
  double sum = 0;
  for (std::uint32_t p : cuts.pieces) {
    const Patch& piece = s.patches[p];
    sum += piece.area;
    // Convex and counter-clockwise about the floor's normal: every turn is to the left.
    for (int k = 0; k < piece.cornerCount; ++k) {
      const Vec3& a = s.corner(piece, k);
      const Vec3& b = s.corner(piece, (k + 1) % piece.cornerCount);
      const Vec3& c = s.corner(piece, (k + 2) % piece.cornerCount);
      EXPECT_GT((b - a).cross(c - b).dot(piece.normal), 0) << "piece " << p << " corner " << k;
    }
  }
  EXPECT_NEAR(sum, area, 1e-12 * area);
  EXPECT_EQ(cutAtContacts(s).cutPatches, 0u);  // the wall's edge lies on piece boundaries
}

/// Longest side squared over area: the written mesh's aspect ratio (surface/mesh_quality.h),
/// a triangle counted as the parallelogram it halves.
double aspectRatio(const Scene& s, const Patch& p) {
  double longest = 0;
  for (int k = 0; k < p.cornerCount; ++k)
    longest = std::max(longest, (s.corner(p, (k + 1) % p.cornerCount) - s.corner(p, k)).squaredNorm());
  return longest / (p.cornerCount == 3 ? 2 * p.area : p.area);
}

TEST(ContactCuts, AThinLegCutsAGradedPatchAroundItsFootprintNotStripsAcrossTheFloor) {
  // A 10 × 10 floor and a 0.1 × 0.1 leg standing on it at x, z in [3, 3.1]. Full-line cuts
  // would make strips 0.1 wide and up to 10 long (aspect ratio 100) across the floor; the floor
  // is first split away from the leg down to about kContactPieceSize (3) leg widths, so the
  // leg's lines cut only that piece.
  Scene s;
  s.materials = {Material{"floor", Rgb(0.5, 0.5, 0.5), Rgb()}, Material{"leg", Rgb(0.5, 0.5, 0.5), Rgb()}};
  addPatch(s, {{0, 0, 0}, {0, 0, 10}, {10, 0, 10}, {10, 0, 0}}, 0);
  const double a = 3, b = 3.1, h = 1;
  addPatch(s, {{a, 0, a}, {a, 0, b}, {a, h, b}, {a, h, a}}, 1);  // -x
  addPatch(s, {{b, 0, a}, {b, h, a}, {b, h, b}, {b, 0, b}}, 1);  // +x
  addPatch(s, {{a, 0, a}, {a, h, a}, {b, h, a}, {b, 0, a}}, 1);  // -z
  addPatch(s, {{a, 0, b}, {b, 0, b}, {b, h, b}, {a, h, b}}, 1);  // +z
  const ContactCuts cuts = cutAtContacts(s);
  EXPECT_NEAR(floorArea(s), 100.0, 1e-9);
  int footprints = 0, floorPieces = 0;
  double elongatedArea = 0;
  for (const Patch& p : s.patches) {
    if (p.material != 0) continue;
    ++floorPieces;
    Vec3 c = Vec3::Zero();
    for (int k = 0; k < p.cornerCount; ++k) c += s.corner(p, k);
    c /= p.cornerCount;
    if (c.x() > a && c.x() < b && c.z() > a && c.z() < b) {
      ++footprints;
      EXPECT_NEAR(p.area, 0.01, 1e-12);
    }
    // Every piece at least 0.07 wide (5e-3 of the diagonal, the narrowest split for its shape)
    // is split until its long side is at most 3 × its width: aspect ratio at most 3 for these
    // rectangles. None is narrower here: the leg's strips are kept a third of its width apart.
    EXPECT_LE(aspectRatio(s, p), 3 + 1e-9) << "piece of area " << p.area << " at " << c.transpose();
    if (aspectRatio(s, p) > 4) elongatedArea += p.area;
  }
  EXPECT_EQ(footprints, 1);
  EXPECT_EQ(elongatedArea, 0.0);
  // Graded, not a uniform grid: each halving from 10 down to ~0.3 (five levels per axis) leaves
  // one piece aside, then the leg's four lines cut the last piece into at most 9.
  EXPECT_LE(floorPieces, 2 * 6 + 9);
  EXPECT_GE(cuts.pieces.size(), 9u);
  const std::size_t patchCount = s.patches.size();
  EXPECT_EQ(cutAtContacts(s).cutPatches, 0u);
  EXPECT_EQ(s.patches.size(), patchCount);
}

TEST(ContactCuts, AnElongatedWallIsSplitAcrossItsLengthAndATriangleIsLeftAlone) {
  // A 12 × 1 wall nothing stands on: split across its long side until each piece is at most 3
  // long for its width of 1 (12 → 6 → 3: four pieces). A long thin triangle (a tessellated
  // surface's) keeps its author's shape.
  Scene s;
  s.materials = {Material{"m", Rgb(0.5, 0.5, 0.5), Rgb()}};
  addPatch(s, {{0, 0, 0}, {0, 1, 0}, {12, 1, 0}, {12, 0, 0}}, 0);
  addPatch(s, {{0, 0, 5}, {12, 0, 5}, {0, 0.5, 5}}, 0);
  const ContactCuts cuts = cutAtContacts(s);
  EXPECT_EQ(cuts.cutPatches, 1u);
  ASSERT_EQ(cuts.pieces.size(), 4u);
  for (std::uint32_t p : cuts.pieces) EXPECT_NEAR(s.patches[p].area, 3.0, 1e-12);
  EXPECT_EQ(s.patches.size(), 5u);
}

TEST(ContactCuts, ManyCornersBecomeQuadsAndATriangle) {
  // A square floor cut by a diamond footprint (a box turned 45°): the pieces outside the diamond
  // are triangles and pentagons; a pentagon becomes a quad and a triangle, all in the plane.
  Scene s = boxOnFloor();
  // Turn the box 45° about its centre (5, 5).
  for (std::size_t i = 4; i < s.positions.size(); ++i) {
    Vec3& p = s.positions[i];
    const double x = p.x() - 5, z = p.z() - 5;
    p = Vec3(5 + (x - z) / std::sqrt(2.0), p.y(), 5 + (x + z) / std::sqrt(2.0));
  }
  const ContactCuts cuts = cutAtContacts(s);
  EXPECT_EQ(cuts.cutPatches, 1u);
  EXPECT_NEAR(floorArea(s), 100.0, 1e-9);
  for (std::uint32_t p : cuts.pieces) EXPECT_LE(s.patches[p].cornerCount, 4);
  EXPECT_EQ(cutAtContacts(s).cutPatches, 0u);
}

TEST(RemovePatches, KeepsTheOthersAndOnlyTheirPositionsInOrder) {
  Scene s = boxOnFloor();
  const Vec3 firstBoxCorner = s.positions[4];
  removePatches(s, std::vector<std::uint32_t>{0});  // the floor and its 4 positions
  ASSERT_EQ(s.patches.size(), 5u);
  EXPECT_EQ(s.positions.size(), 20u);
  EXPECT_EQ(s.positions[0], firstBoxCorner);
  for (const Patch& p : s.patches) {
    EXPECT_EQ(p.material, 1u);
    for (int k = 0; k < p.cornerCount; ++k) EXPECT_LT(p.corners[k], s.positions.size());
  }
}

}  // namespace
}  // namespace radmesh
