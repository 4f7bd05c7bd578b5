// Render test of cracks along creases: the .glb and --triangulate PLY of both built-in scenes,
// rasterised the way a GPU covers pixels (crack_raster.h, 8×8 samples per pixel) from the
// scenes' cameras and into corners, show no background pixel where the ray would hit the room.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "crack_raster.h"
#include "scene/obj_reader.h"
#include "triangle_files.h"

namespace {

namespace fs = std::filesystem;
using namespace radmesh::test;

Point toPoint(const radmesh::Vec3& v) { return {v.x(), v.y(), v.z()}; }

// The unit-test mesh: the plane z = 1 in front of a camera at the origin looking along +z, cut
// along the horizontal line y = y0 that projects exactly onto the centres of pixel row 149. Two
// triangles cover the part above it; the part below is split at m, the line's middle, moved
// down off the line by a hundredth of a pixel (a few 1/256-pixel snap steps, so snapping cannot
// put it back on the line; in a real mesh the snapping itself moves a T-vertex off its edge by
// up to 1/512 px, and a crack shows wherever a pixel centre falls in the sliver). The frame
// sees nothing but this plane: every background pixel is a crack.
struct CreaseFixture {
  PinholeView view;
  double y0 = 0, epsilon = 0;
  Triangles mesh;
  explicit CreaseFixture(bool conforming) {
    view.position = {0, 0, 0};
    view.direction = {0, 0, 1};
    view.verticalFovDegrees = 60;
    const double focal = 0.5 * view.height / std::tan(std::numbers::pi / 6);
    y0 = 0.5 / focal;        // screen y = 150 - focal * y0 = 149.5, the centres of row 149
    epsilon = 0.01 / focal;  // a hundredth of a pixel at z = 1
    // 0 a, 1 b (the line's ends, beyond the frame), 2 m, 3 top-left, 4 top-right, 5 bottom-left, 6 bottom-right
    mesh.positions = {{-1, y0, 1}, {1, y0, 1}, {0, y0 - epsilon, 1}, {-1, 1, 1}, {1, 1, 1}, {-1, -1, 1}, {1, -1, 1}};
    mesh.faces = {{{0, 2, 5}}, {{2, 6, 5}}, {{2, 1, 6}}};  // below the line, fanned from m
    if (conforming)
      mesh.faces.insert(mesh.faces.end(), {{{0, 2, 3}}, {{2, 4, 3}}, {{2, 1, 4}}});  // m on both sides
    else
      mesh.faces.insert(mesh.faces.end(), {{{0, 1, 4}}, {{0, 4, 3}}});  // the edge a-b whole: a T-junction at m
  }
};

TEST(CrackRaster, ATJunctionOffItsEdgeByAHundredthOfAPixelOpensCracksAndTheConformingMeshHasNone) {
  const CreaseFixture cracked(false);
  const Frame frame = rasterise(cracked.mesh, cracked.view, /*cullBackFaces=*/false);
  // The crack is all of row 149 and nothing else: the sliver between the line and a-m-b is at
  // most 0.01 px deep, so the only centres it can hold are row 149's, on the line, which the
  // top-left rule gives to no triangle above it (a bottom edge) and which lie outside a-m-b
  // everywhere in the frame (a and b project beyond it, so a-m-b dips below the whole row).
  std::size_t inRow = 0;
  for (int i = 0; i < frame.width; ++i) inRow += frame.background(i, 149);
  EXPECT_GE(frame.backgroundPixels(), 1u);
  EXPECT_EQ(inRow, static_cast<std::size_t>(frame.width));
  EXPECT_EQ(frame.backgroundPixels(), inRow);
  const CreaseFixture conforming(true);
  EXPECT_EQ(rasterise(conforming.mesh, conforming.view, false).backgroundPixels(), 0u);
  // Denser samples (8×8, none of them at the pixel centre) find no hole in the conforming mesh.
  EXPECT_EQ(rasterise(conforming.mesh, conforming.view, false, 8).backgroundPixels(), 0u);
}

TEST(CrackRaster, SharedEdgesThroughPixelCentresLeaveNoHole) {
  // A fan of 16 triangles around a vertex at a pixel centre, its spokes through rows and
  // columns of pixel centres and diagonals: every centre on a shared edge must go to exactly
  // one side (the top-left rule), so none is lost.
  PinholeView view;
  view.verticalFovDegrees = 90;  // focal = height / 2 = 150 px
  Triangles fan;
  // The centre of pixel (199, 149): screen x = 200 - 150 x (the camera's right is -x when it
  // looks along +z with y up).
  fan.positions.push_back({(200 - 199.5) / 150, (150 - 149.5) / 150, 1});
  constexpr int kSpokes = 16;
  for (int k = 0; k < kSpokes; ++k) {
    const double angle = 2 * std::numbers::pi * k / kSpokes;
    fan.positions.push_back({fan.positions[0][0] + 10 * std::cos(angle), fan.positions[0][1] + 10 * std::sin(angle), 1});
  }
  for (std::uint32_t k = 0; k < kSpokes; ++k) fan.faces.push_back({0, 1 + k, 1 + (k + 1) % kSpokes});
  EXPECT_EQ(rasterise(fan, view, false).backgroundPixels(), 0u);
  EXPECT_EQ(rasterise(fan, view, false, 4).backgroundPixels(), 0u);  // and at samples off the centres
}

TEST(CrackRaster, CullsBackFacesAndClipsAtTheNearPlane) {
  // One triangle through the camera's plane (clipped, not dropped), drawn from both sides:
  // front-facing (counter-clockwise seen from the camera) it covers pixels, reversed it is culled.
  PinholeView view;
  view.near = 0.5;  // the clipped edges then project within crack_raster's range
  Triangles t{{{-50, -50, -1}, {50, -50, 5}, {0, 50, 5}}, {{{0, 2, 1}}}};  // normal has -z: faces the camera
  EXPECT_LT(rasterise(t, view).backgroundPixels(), static_cast<std::size_t>(view.width * view.height));
  t.faces[0] = {0, 1, 2};
  EXPECT_EQ(rasterise(t, view).backgroundPixels(), static_cast<std::size_t>(view.width * view.height));
}

/// Samples per pixel axis in the scene renders: 8×8 per pixel, denser than a GPU's 4× or 8×
/// MSAA, so each crack's sliver (at most 1/512 px wide, from the snap) is probed more finely
/// than in a viewer with antialiasing (64 places per pixel against 1). A conforming mesh leaves
/// no sample uncovered at any density. Measured on the glb and PLY that radmesh wrote before
/// its cross-surface conformity (commit c7841d2^, these settings: 108 T-junctions in the Cornell
/// box, 211 in the cube room): 10 background pixels from the Cornell box's camera (issue 12 saw
/// about 10 in three.js), 18 and 0 in its corner views, 8, 8, 4 and 1 in the cube room's; at 1
/// sample per pixel, none.
constexpr int kSamplesPerAxis = 8;

/// A view inside a scene: camera and the world-space look-at target, in scene units.
struct Look {
  Point from, at;
  double verticalFovDegrees;
};

/// The scene's bounding-box diagonal (scene units).
double diagonal(const std::vector<Point>& points) {
  Point lo = points.at(0), hi = points.at(0);
  for (const Point& p : points)
    for (int c = 0; c < 3; ++c) lo[c] = std::min(lo[c], p[c]), hi[c] = std::max(hi[c], p[c]);
  return std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) + (hi[2] - lo[2]) * (hi[2] - lo[2]));
}

struct SceneCase {
  const char* name;
  const char* file;  // under data/scenes
  /// Views from inside, each looking at a corner where three surfaces meet (scene units).
  std::vector<Look> corners;
  /// The Cornell box is open at z = 0 (FACTS.md): only its scene camera, outside, looks in
  /// through the opening; the corner views look into the box with every ray going to +z.
  bool openAtLeastZ;
};

/// gtest prints a parameter by this (the test's name in ctest), not by its bytes.
void PrintTo(const SceneCase& scenario, std::ostream* out) { *out << scenario.name; }

const SceneCase kCases[] = {
    {"cornell-box", "cornell_box.obj", {{{420, 380, 80}, {0, 0, 559.2}, 50}, {{130, 120, 80}, {556, 548.8, 559.2}, 50}}, true},
    {"cube-room", "cube_room.obj", {{{4.5, 1.2, 4.5}, {0, 3, 0}, 60}, {{1.5, 2.2, 4.5}, {6, 0, 0}, 60}}, false},
};

/// Pixels of the frame whose centre lies inside the convex polygon `outline` (screen points, any
/// order around its centroid) at least `inset` pixels from each of its edges.
std::vector<bool> insideOutline(std::vector<std::array<double, 2>> outline, int width, int height, double inset) {
  std::array<double, 2> centre{0, 0};
  for (const auto& p : outline)
    centre[0] += p[0] / static_cast<double>(outline.size()), centre[1] += p[1] / static_cast<double>(outline.size());
  std::sort(outline.begin(), outline.end(), [&](const auto& a, const auto& b) {
    return std::atan2(a[1] - centre[1], a[0] - centre[0]) < std::atan2(b[1] - centre[1], b[0] - centre[0]);
  });
  std::vector<bool> mask(static_cast<std::size_t>(width) * height, true);
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i) {
      const double x = i + 0.5, y = j + 0.5;
      for (std::size_t k = 0; k < outline.size(); ++k) {
        const auto& a = outline[k];
        const auto& b = outline[(k + 1) % outline.size()];
        const double ex = b[0] - a[0], ey = b[1] - a[1];
        // Signed distance to the edge's line, positive on the centroid's side.
        const double side = ((x - a[0]) * ey - (y - a[1]) * ex) / std::hypot(ex, ey);
        const double centreSide = (centre[0] - a[0]) * ey - (centre[1] - a[1]) * ex;
        if ((centreSide > 0 ? side : -side) < inset) mask[static_cast<std::size_t>(j * width + i)] = false;
      }
    }
  return mask;
}

class BuiltinSceneCracks : public ::testing::TestWithParam<SceneCase> {};

TEST_P(BuiltinSceneCracks, GlbAndTriangulatedPlyShowNoBackgroundWhereTheRoomIsClosed) {
  const SceneCase& scenario = GetParam();
  const radmesh::Scene scene = radmesh::readObj(fs::path(RADMESH_DATA_DIR) / "scenes" / scenario.file);
  std::vector<Point> scenePoints;
  for (const auto& v : scene.positions) scenePoints.push_back(toPoint(v));

  std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  std::replace(name.begin(), name.end(), '/', '_');
  const fs::path dir = fs::temp_directory_path() / ("radmesh-cracks-" + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string err;
  // The default settings, as a user runs them; --rays only bounds the test's run time.
  ASSERT_EQ(
      runRadmesh(dir, {"refine", scenario.name, "-q", "--rays", "20000", "-o", "m.glb", "--triangulate", "-o", "t.ply"}, err), 0)
      << err;

  const std::pair<const char*, Triangles> files[] = {{"glb", readGlbTriangles(dir / "m.glb")},
                                                     {"triangulated PLY", readPlyTriangles(dir / "t.ply")}};
  const double sceneDiagonal = diagonal(scenePoints);
  for (const auto& [kind, mesh] : files) {
    SCOPED_TRACE(kind);
    // The file is in the scene's unit or in metres (the glb): the ratio of the diagonals says
    // which, and the cameras scale with it.
    const double scale = diagonal(mesh.positions) / sceneDiagonal;
    const double metres = scene.unit ? scene.unit->metres : 1.0;
    ASSERT_TRUE(std::abs(scale - 1) < 1e-4 || std::abs(scale / metres - 1) < 1e-4) << "scale " << scale;
    auto scaled = [&](Point p) {
      for (double& c : p) c *= scale;
      return p;
    };
    std::vector<std::pair<std::string, PinholeView>> views;
    for (std::size_t c = 0; c < scene.cameras.size(); ++c) {
      PinholeView v;
      v.position = scaled(toPoint(scene.cameras[c].position));
      v.direction = toPoint(scene.cameras[c].direction);
      v.up = toPoint(scene.cameras[c].up);
      v.verticalFovDegrees = scene.cameras[c].verticalFovDegrees;
      views.emplace_back("scene camera " + std::to_string(c + 1), v);
    }
    for (const Look& look : scenario.corners) {
      PinholeView v;
      v.position = scaled(look.from);
      const Point at = scaled(look.at);
      v.direction = {at[0] - v.position[0], at[1] - v.position[1], at[2] - v.position[2]};
      v.verticalFovDegrees = look.verticalFovDegrees;
      views.emplace_back("corner view", v);
    }
    for (auto& [label, view] : views) {
      SCOPED_TRACE(label);
      // A near plane at 1e-3 of the scene keeps projected coordinates small (crack_raster's
      // range) and is nearer than any surface to these cameras.
      view.near = 1e-3 * sceneDiagonal * scale;
      const Frame frame = rasterise(mesh, view, /*cullBackFaces=*/true, kSamplesPerAxis);
      std::vector<bool> mustCover(static_cast<std::size_t>(frame.width) * frame.height, true);
      if (scenario.openAtLeastZ) {
        double leastZ = scenePoints[0][2];
        for (const Point& p : scenePoints) leastZ = std::min(leastZ, p[2]);
        if (view.position[2] < leastZ * scale) {
          // Outside, looking in: only what the opening frames, 1 px in from its rim (the rim's
          // vertices are float positions, off by ~1e-4 px here, and snapped to 1/512 px, so a
          // centre 1 px inside the projected rim is inside the exported rim).
          std::vector<Point> rimPoints;
          for (const Point& p : scenePoints)
            if (p[2] == leastZ) rimPoints.push_back(p);
          std::sort(rimPoints.begin(), rimPoints.end());
          rimPoints.erase(std::unique(rimPoints.begin(), rimPoints.end()), rimPoints.end());
          std::vector<std::array<double, 2>> rim;
          for (const Point& p : rimPoints) rim.push_back(project(view, scaled(p)));
          ASSERT_GE(rim.size(), 3u);
          mustCover = insideOutline(rim, view.width, view.height, 1.0);
        } else {
          // Inside: every ray of the frame must head away from the opening (+z), which holds when
          // the four corner rays do (the frustum is their convex cone).
          for (int cx : {0, view.width})
            for (int cy : {0, view.height})
              ASSERT_GT(rayDirection(view, cx, cy)[2], 0) << "a corner ray could leave through the open front";
        }
      }
      std::size_t background = 0;
      std::ostringstream where;
      for (int j = 0; j < frame.height; ++j)
        for (int i = 0; i < frame.width; ++i) {
          const std::size_t pixel = static_cast<std::size_t>(j * frame.width + i);
          if (!mustCover[pixel] || !frame.background(i, j)) continue;
          if (background++ < 5) where << " (" << i << ", " << j << ")";
        }
      const auto covered = static_cast<std::size_t>(std::count(mustCover.begin(), mustCover.end(), true));
      EXPECT_GT(covered, mustCover.size() / 10) << "the checked region is too small to mean anything";
      EXPECT_EQ(background, 0u) << background << " background pixels of " << covered << " checked, e.g." << where.str();
    }
  }
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Scenes, BuiltinSceneCracks, ::testing::ValuesIn(kCases), [](const auto& param) {
  std::string n = param.param.name;
  std::replace(n.begin(), n.end(), '-', '_');
  return n;
});

}  // namespace
