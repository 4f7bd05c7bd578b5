// Tests for the built-in scenes in data/scenes: they load cleanly and match their documented geometry.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "scene/obj_reader.h"

namespace radmesh {
namespace {

Scene load(const std::string& name) { return readObj(std::string(RADMESH_DATA_DIR) + "/scenes/" + name + ".obj"); }

Vec3 centroid(const Scene& s, const Patch& p) {
  Vec3 c = Vec3::Zero();
  for (int k = 0; k < p.cornerCount; ++k) c += s.corner(p, k);
  return c / p.cornerCount;
}

// Independent area of a planar polygon (or a fan of a non-planar one): ½|Σ (p_k − p_0) × (p_{k+1} − p_0)|.
double polygonArea(const std::vector<Vec3>& p) {
  Vec3 sum = Vec3::Zero();
  for (std::size_t k = 1; k + 1 < p.size(); ++k) sum += (p[k] - p[0]).cross(p[k + 1] - p[0]);
  return 0.5 * sum.norm();
}

// Relative tolerance for sums of a few dozen areas computed two ways from the same decimal
// coordinates: each area is exact to ~1e-16 relative, so 1e-12 leaves a wide margin.
constexpr double kAreaRel = 1e-12;

TEST(BuiltinScenes, AllLoadWithoutWarnings) {
  for (const char* name : {"cornell_box", "cube_room", "furnace_cube", "closed_cube_lit", "parallel_squares",
                           "perpendicular_squares", "shared_edge", "small_occluder", "smooth_floor", "symmetric_room"}) {
    SCOPED_TRACE(name);
    Scene s = load(name);
    EXPECT_EQ(s.name, name);
    EXPECT_FALSE(s.patches.empty());
    EXPECT_GT(s.strongestEmitterPower(), 0);
    for (const std::string& w : s.warnings) ADD_FAILURE() << w;
  }
}

// --- Cornell box ----------------------------------------------------------------------------

struct Block {
  double height;
  std::array<Vec3, 4> top;  // FACTS.md corners
};
const Block kShort{165, {Vec3(130, 165, 65), Vec3(82, 165, 225), Vec3(240, 165, 272), Vec3(290, 165, 114)}};
const Block kTall{330, {Vec3(423, 330, 247), Vec3(265, 330, 296), Vec3(314, 330, 456), Vec3(472, 330, 406)}};

// A patch belongs to a block when all its corners stand on the block's top corners' (x, z).
bool onBlock(const Scene& s, const Patch& p, const Block& b) {
  for (int k = 0; k < p.cornerCount; ++k) {
    const Vec3& c = s.corner(p, k);
    bool found = false;
    for (const Vec3& t : b.top) found = found || (c.x() == t.x() && c.z() == t.z());
    if (!found) return false;
  }
  return true;
}

double blockArea(const Block& b) {
  std::vector<Vec3> top(b.top.begin(), b.top.end());
  double a = polygonArea(top);
  for (int k = 0; k < 4; ++k) a += (b.top[(k + 1) % 4] - b.top[k]).norm() * b.height;  // vertical sides
  return a;
}

TEST(CornellBox, PatchCountsAndCamera) {
  Scene s = load("cornell_box");
  // floor 1 + ceiling 8 + light 1 + back 1 + green 1 + red 2 triangles + 2 blocks × (top + 4 sides).
  EXPECT_EQ(s.patches.size(), 24u);
  int triangles = 0;
  for (const Patch& p : s.patches) triangles += p.cornerCount == 3;
  EXPECT_EQ(triangles, 2);
  ASSERT_EQ(s.cameras.size(), 1u);
  EXPECT_EQ(s.cameras[0].position, Vec3(278, 273, -800));
  EXPECT_EQ(s.cameras[0].direction, Vec3(0, 0, 1));
  EXPECT_DOUBLE_EQ(s.cameras[0].verticalFovDegrees, 39.3077);
  // The measured data is in millimetres, and the file says so (outputs convert: glTF is metres).
  ASSERT_TRUE(s.unit.has_value());
  EXPECT_EQ(s.unit->name, "mm");
}

TEST(CornellBox, TotalAreaMatchesMeasuredCoordinates) {
  Scene s = load("cornell_box");
  // From FACTS.md: light + ceiling-with-hole = the whole ceiling; red wall as its two triangles
  // along the shorter diagonal (0-2); blocks without bottoms.
  const Vec3 r0(552.8, 0, 0), r1(549.6, 0, 559.2), r2(556, 548.8, 559.2), r3(556, 548.8, 0);
  double expected =
      polygonArea({Vec3(552.8, 0, 0), Vec3(0, 0, 0), Vec3(0, 0, 559.2), Vec3(549.6, 0, 559.2)}) +
      556.0 * 559.2 +  // ceiling + light
      polygonArea({Vec3(549.6, 0, 559.2), Vec3(0, 0, 559.2), Vec3(0, 548.8, 559.2), Vec3(556, 548.8, 559.2)}) +  // back wall
      548.8 * 559.2 +                                                                                            // green wall
      polygonArea({r0, r1, r2}) + polygonArea({r0, r2, r3}) + blockArea(kShort) + blockArea(kTall);
  EXPECT_NEAR(s.totalArea(), expected, kAreaRel * expected);
  // Each patch's stored area agrees with its corners (quads are planar, so the fan is exact).
  for (const Patch& p : s.patches) {
    std::vector<Vec3> c;
    for (int k = 0; k < p.cornerCount; ++k) c.push_back(s.corner(p, k));
    EXPECT_NEAR(p.area, polygonArea(c), kAreaRel * p.area) << "line " << p.sourceLine;
  }
}

TEST(CornellBox, LightAndStrongestEmitter) {
  Scene s = load("cornell_box");
  int lights = 0;
  for (const Patch& p : s.patches) {
    const Material& m = s.materials[p.material];
    if (!m.isEmitter()) continue;
    ++lights;
    EXPECT_NEAR(p.area, 130.0 * 105.0, kAreaRel * 130 * 105);
    EXPECT_NEAR((p.normal - Vec3(0, -1, 0)).norm(), 0, 1e-15);
    EXPECT_DOUBLE_EQ(m.emission.r, std::numbers::pi * 17);
    EXPECT_DOUBLE_EQ(m.emission.g, std::numbers::pi * 12);
    EXPECT_DOUBLE_EQ(m.emission.b, std::numbers::pi * 4);
  }
  EXPECT_EQ(lights, 1);
  const double power = std::numbers::pi * 17 * 130 * 105;  // red is the largest channel
  EXPECT_NEAR(s.strongestEmitterPower(), power, 1e-12 * power);
}

TEST(CornellBox, NormalsPointIntoTheRoomAndOutOfTheBlocks) {
  Scene s = load("cornell_box");
  const Vec3 boxCentre(278, 274.4, 279.6);
  int blockFaces = 0;
  for (const Patch& p : s.patches) {
    SCOPED_TRACE("patch from line " + std::to_string(p.sourceLine));
    EXPECT_NEAR(p.normal.norm(), 1, 1e-15);
    const Vec3 c = centroid(s, p);
    const Block* block = onBlock(s, p, kShort) ? &kShort : onBlock(s, p, kTall) ? &kTall : nullptr;
    if (block) {
      ++blockFaces;
      Vec3 blockCentre = Vec3::Zero();
      for (const Vec3& t : block->top) blockCentre += t;
      blockCentre = blockCentre / 4 - Vec3(0, block->height / 2, 0);
      EXPECT_GT(p.normal.dot(c - blockCentre), 0);
    } else {
      EXPECT_GT(p.normal.dot(boxCentre - c), 0);
    }
  }
  EXPECT_EQ(blockFaces, 10);
}

TEST(CornellBox, MaterialsFromFacts) {
  Scene s = load("cornell_box");
  std::set<std::string> names;
  for (const Material& m : s.materials) {
    names.insert(m.name);
    if (m.name == "white") {
      EXPECT_EQ(m.reflectance, Rgb(0.725, 0.71, 0.68));
    } else if (m.name == "red") {
      EXPECT_EQ(m.reflectance, Rgb(0.63, 0.065, 0.05));
    } else if (m.name == "green") {
      EXPECT_EQ(m.reflectance, Rgb(0.14, 0.45, 0.091));
    }
  }
  EXPECT_EQ(names, (std::set<std::string>{"white", "red", "green", "light"}));
}

TEST(CornellBox, CeilingAroundTheLightIsOneConformingSurface) {
  Scene s = load("cornell_box");
  std::set<std::uint32_t> ceilingCorners;
  double ceilingArea = 0;
  int ceilingPatches = 0;
  for (const Patch& p : s.patches) {
    if (s.materials[p.material].name != "white" || std::fabs(centroid(s, p).y() - 548.8) > 1e-9) continue;
    ++ceilingPatches;
    ceilingArea += p.area;
    for (int k = 0; k < 4; ++k) ceilingCorners.insert(p.corners[k]);
  }
  EXPECT_EQ(ceilingPatches, 8);
  EXPECT_EQ(ceilingCorners.size(), 16u);  // a 4×4 grid of shared vertices, no duplicates
  const double hole = 556.0 * 559.2 - 130.0 * 105.0;
  EXPECT_NEAR(ceilingArea, hole, kAreaRel * hole);
}

// --- cube room ------------------------------------------------------------------------------

TEST(CubeRoom, ShellFacesInwardAndTwoPanelsLightIt) {
  Scene s = load("cube_room");
  EXPECT_LE(s.patches.size(), 400u);  // "a few hundred input patches at most"
  const Vec3 lo(0, 0, 0), hi(6, 3, 6), centre = (lo + hi) / 2;
  int shell = 0, lights = 0;
  double shellArea = 0;
  for (const Patch& p : s.patches) {
    const Vec3 c = centroid(s, p);
    bool onShell = false;
    for (int a = 0; a < 3; ++a) onShell = onShell || c[a] == lo[a] || c[a] == hi[a];
    if (onShell) {
      ++shell;
      shellArea += p.area;
      EXPECT_GT(p.normal.dot(centre - c), 0) << "line " << p.sourceLine;
    }
    if (s.materials[p.material].isEmitter()) {
      ++lights;
      EXPECT_DOUBLE_EQ(p.area, 1.0);
      EXPECT_EQ(c.y(), 3.0);
    }
  }
  EXPECT_EQ(lights, 2);
  EXPECT_EQ(shell, 36 + 36 + 4 * 18);                    // 1 m tiles; lights are part of the ceiling
  EXPECT_NEAR(shellArea, 2 * 36 + 4 * 18, 1e-12 * 144);  // closed 6×6×3 room
  EXPECT_NEAR(s.strongestEmitterPower(), 10 * std::numbers::pi, 1e-12);
  // Two views of the room (issue: "two views of the cube room"), both from inside it.
  ASSERT_EQ(s.cameras.size(), 2u);
  for (const Camera& cam : s.cameras) {
    EXPECT_TRUE(cam.position.x() > 0 && cam.position.x() < 6 && cam.position.y() > 0 && cam.position.y() < 3 &&
                cam.position.z() > 0 && cam.position.z() < 6)
        << cam.position.transpose();
  }
}

// --- analytic scenes ------------------------------------------------------------------------

// Checks a closed unit cube: six unit quads, inward normals along the axes.
void expectClosedUnitCube(const Scene& s) {
  ASSERT_EQ(s.patches.size(), 6u);
  EXPECT_NEAR(s.totalArea(), 6.0, 1e-15);
  const Vec3 centre(0.5, 0.5, 0.5);
  for (const Patch& p : s.patches) {
    EXPECT_EQ(p.cornerCount, 4);
    EXPECT_DOUBLE_EQ(p.area, 1.0);
    Vec3 inward = centre - centroid(s, p);
    EXPECT_NEAR((p.normal - inward / inward.norm()).norm(), 0, 1e-15);
  }
  EXPECT_EQ(s.positions.size(), 24u);  // no corner shared across a crease
}

TEST(AnalyticScenes, FurnaceCubeIsUniform) {
  Scene s = load("furnace_cube");
  expectClosedUnitCube(s);
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_EQ(s.materials[0].reflectance, Rgb::grey(0.5));
  // Ke = 1/π written with 16 digits: E = π·Ke = 1 to a couple of ulps.
  EXPECT_NEAR(s.materials[0].emission.r, 1.0, 4e-16);
  EXPECT_EQ(s.materials[0].emission.r, s.materials[0].emission.b);
}

TEST(AnalyticScenes, ClosedCubeLitHasOneEmittingCeiling) {
  Scene s = load("closed_cube_lit");
  expectClosedUnitCube(s);
  int emitters = 0;
  double emittedPower = 0;
  for (const Patch& p : s.patches) {
    const Material& m = s.materials[p.material];
    EXPECT_EQ(m.reflectance, Rgb::grey(0.5));  // uniform ρ, as the energy balance needs
    if (m.isEmitter()) {
      ++emitters;
      emittedPower += p.area * m.emission.r;
      EXPECT_EQ(centroid(s, p).y(), 1.0);
    }
  }
  EXPECT_EQ(emitters, 1);
  EXPECT_NEAR(emittedPower, 1.0, 4e-16);  // so Σ A B = 1 / (1 − 0.5) = 2
}

TEST(AnalyticScenes, ParallelSquaresFaceEachOtherAtDistanceOne) {
  Scene s = load("parallel_squares");
  ASSERT_EQ(s.patches.size(), 2u);
  const Patch& a = s.patches[0];
  const Patch& b = s.patches[1];
  EXPECT_DOUBLE_EQ(a.area, 1.0);
  EXPECT_DOUBLE_EQ(b.area, 1.0);
  EXPECT_NEAR(a.normal.dot(b.normal), -1, 1e-15);
  Vec3 d = centroid(s, b) - centroid(s, a);
  EXPECT_NEAR(d.norm(), 1.0, 1e-15);
  EXPECT_NEAR(a.normal.dot(d), 1.0, 1e-15);  // directly opposed: offset along the normal
  EXPECT_NE(s.materials[a.material].isEmitter(), s.materials[b.material].isEmitter());
}

TEST(AnalyticScenes, PerpendicularSquaresShareAnEdgeButNoVertices) {
  Scene s = load("perpendicular_squares");
  ASSERT_EQ(s.patches.size(), 2u);
  const Patch& a = s.patches[0];
  const Patch& b = s.patches[1];
  EXPECT_NEAR(a.normal.dot(b.normal), 0, 1e-15);
  int coincident = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      coincident += s.corner(a, i) == s.corner(b, j);
      EXPECT_NE(a.corners[i], b.corners[j]);  // a crease and two materials: never shared
    }
  EXPECT_EQ(coincident, 2);  // the shared edge
  EXPECT_EQ(s.positions.size(), 8u);
}

}  // namespace
}  // namespace radmesh
