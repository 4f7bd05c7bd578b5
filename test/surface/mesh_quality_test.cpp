// Face aspect ratios against closed forms: rectangles, T-vertices, triangles, the area shares.
#include "surface/mesh_quality.h"

#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>

namespace radmesh {
namespace {

/// Appends a face with these corners (counter-clockwise, in the plane z = 0).
void addFace(ExportMesh& m, std::initializer_list<Vec3> corners) {
  for (const Vec3& p : corners) {
    m.faceVertices.push_back(static_cast<std::uint32_t>(m.positions.size()));
    m.positions.push_back(p);
    m.vertexRadiosity.push_back(Rgb{});
  }
  m.faceStart.push_back(static_cast<std::uint32_t>(m.faceVertices.size()));
  m.faceRadiosity.push_back(Rgb{});
}

TEST(MeshQuality, AspectRatioIsLongestSideSquaredOverAreaWithTVerticesMerged) {
  ExportMesh m;
  addFace(m, {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)});  // square: 1
  addFace(m, {Vec3(0, 0, 0), Vec3(4, 0, 0), Vec3(4, 1, 0), Vec3(0, 1, 0)});  // 4 × 1: 16/4 = 4
  // 5 × 1 with T-vertices on both long sides (as finer neighbours leave them): still 25/5 = 5,
  // though no single edge between consecutive vertices is longer than 2.5.
  addFace(m, {Vec3(0, 0, 0), Vec3(2.5, 0, 0), Vec3(5, 0, 0), Vec3(5, 1, 0), Vec3(2.5, 1, 0), Vec3(0, 1, 0)});
  addFace(m, {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, std::sqrt(3.0) / 2, 0)});  // equilateral: 1/(2·√3/4) = 2/√3
  EXPECT_NEAR(faceAspectRatio(m, 0), 1, 1e-12);
  EXPECT_NEAR(faceAspectRatio(m, 1), 4, 1e-12);
  EXPECT_NEAR(faceAspectRatio(m, 2), 5, 1e-12);
  EXPECT_NEAR(faceAspectRatio(m, 3), 2 / std::sqrt(3.0), 1e-12);
  // Half of a 5 × 1 rectangle: (25 + 1)/5, as elongated as the rectangle.
  ExportMesh half;
  addFace(half, {Vec3(0, 0, 0), Vec3(5, 0, 0), Vec3(5, 1, 0)});
  EXPECT_NEAR(faceAspectRatio(half, 0), 26.0 / 5, 1e-12);

  // Above 4: only the 5 × 1 face (the 4 × 1 one is at the bound, not above it).
  const AspectStats s = aspectStats(m);
  EXPECT_EQ(s.faces, 4u);
  EXPECT_EQ(s.elongatedFaces, 1u);
  const double total = 1 + 4 + 5 + std::sqrt(3.0) / 4;
  EXPECT_NEAR(s.area, total, 1e-12);
  EXPECT_NEAR(s.areaShare(), 5 / total, 1e-12);
  EXPECT_NEAR(s.faceShare(), 0.25, 1e-12);
}

TEST(MeshQuality, ADegenerateFaceIsInfinitelyElongated) {
  ExportMesh m;
  addFace(m, {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)});
  EXPECT_TRUE(std::isinf(faceAspectRatio(m, 0)));
  EXPECT_EQ(aspectStats(m).elongatedFaces, 1u);
}

}  // namespace
}  // namespace radmesh
