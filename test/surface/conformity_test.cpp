// Tests of conformed(): surfaces that meet without sharing vertices get each other's split
// points as interpolated T-vertices, so their triangulation has no T-junction and colours stay
// per side.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "support/export_mesh_builder.h"
#include "surface/conformity.h"
#include "surface/polygon_fan.h"
#include "surface/triangulate.h"

namespace radmesh {
namespace {

std::uint32_t addVertex(ExportMesh& mesh, const Vec3& p, const Rgb& radiosity) {
  mesh.positions.push_back(p);
  mesh.vertexRadiosity.push_back(radiosity);
  return static_cast<std::uint32_t>(mesh.positions.size() - 1);
}

using test::addFace;

std::vector<std::uint32_t> faceOf(const ExportMesh& mesh, std::size_t f) {
  return {mesh.faceVertices.begin() + mesh.faceStart[f], mesh.faceVertices.begin() + mesh.faceStart[f + 1]};
}

/// Brute force: (position, triangle edge) pairs with the position strictly inside the edge
/// (farther than tol from both ends, within tol of the segment). O(vertices × edges).
std::size_t bruteForceTJunctions(const ExportMesh& triangles, double tol) {
  std::size_t count = 0;
  for (std::size_t f = 0; f < triangles.faceCount(); ++f) {
    const std::vector<std::uint32_t> c = faceOf(triangles, f);
    for (std::size_t k = 0; k < c.size(); ++k) {
      const Vec3 a = triangles.positions[c[k]], b = triangles.positions[c[(k + 1) % c.size()]];
      const Vec3 d = b - a;
      for (const Vec3& p : triangles.positions) {
        const double t = (p - a).dot(d) / d.squaredNorm();
        if (t * d.norm() <= tol || (1 - t) * d.norm() <= tol) continue;
        if ((p - a - t * d).norm() <= tol) ++count;
      }
    }
  }
  return count;
}

/// Two unit squares meeting at x = 1 in the plane z = 0 without shared vertices (two
/// surfaces): the left one's right edge has a T-vertex at y = 0.5, the right one's left edge
/// T-vertices at y = 0.25 and 0.75. Left vertices have radiosity (y, 0, 0), right ones (0, y, 0).
ExportMesh twoSurfaces() {
  ExportMesh m;
  const Rgb faceLeft{1, 0, 0}, faceRight{0, 1, 0};
  auto left = [&](double x, double y) { return addVertex(m, {x, y, 0}, {y, 0, 0}); };
  auto right = [&](double x, double y) { return addVertex(m, {x, y, 0}, {0, y, 0}); };
  const std::uint32_t l0 = left(0, 0), l1 = left(1, 0), lm = left(1, 0.5), l2 = left(1, 1), l3 = left(0, 1);
  addFace(m, {l0, l1, lm, l2, l3}, faceLeft);
  const std::uint32_t r0 = right(1, 0), r1 = right(2, 0), r2 = right(2, 1), rb = right(1, 0.75), r3 = right(1, 1),
                      ra = right(1, 0.25);
  addFace(m, {r0, r1, r2, r3, rb, ra}, faceRight);
  return m;
}

TEST(Conformed, EachSideGetsTheOtherSidesSplitPointsInOrderWithItsOwnInterpolatedColour) {
  const ExportMesh in = twoSurfaces();
  ConformityStats stats;
  const ExportMesh out = conformed(in, {}, &stats);
  ASSERT_EQ(out.faceCount(), 2u);
  EXPECT_EQ(out.faceRadiosity, in.faceRadiosity);
  // Existing vertices keep their indices and values; new ones are appended.
  ASSERT_EQ(out.positions.size(), in.positions.size() + 3);
  for (std::size_t v = 0; v < in.positions.size(); ++v) {
    EXPECT_EQ(out.positions[v], in.positions[v]);
    EXPECT_EQ(out.vertexRadiosity[v], in.vertexRadiosity[v]);
  }
  EXPECT_EQ(stats.insertedVertices, 3u);
  EXPECT_EQ(stats.splitEdges, 3u);  // left: l1-lm and lm-l2; right: rb-ra

  // Left face: l0 l1 [0.25] lm [0.75] l2 l3, the new vertices red like the left side.
  const std::vector<std::uint32_t> left = faceOf(out, 0);
  ASSERT_EQ(left.size(), 7u);
  EXPECT_EQ(out.positions[left[2]], Vec3(1, 0.25, 0));
  EXPECT_EQ(out.positions[left[4]], Vec3(1, 0.75, 0));
  EXPECT_EQ(out.vertexRadiosity[left[2]], (Rgb{0.25, 0, 0}));
  EXPECT_EQ(out.vertexRadiosity[left[4]], (Rgb{0.75, 0, 0}));
  // Right face: r0 r1 r2 r3 [..] rb [0.5] ra, the new vertex green like the right side.
  const std::vector<std::uint32_t> right = faceOf(out, 1);
  ASSERT_EQ(right.size(), 7u);
  EXPECT_EQ(out.positions[right[5]], Vec3(1, 0.5, 0));
  EXPECT_EQ(out.vertexRadiosity[right[5]], (Rgb{0, 0.5, 0}));

  // Before: the split points of each side lie inside the other side's fan edges; after: none.
  EXPECT_GT(bruteForceTJunctions(triangulated(in), 1e-9), 0u);
  EXPECT_EQ(bruteForceTJunctions(triangulated(out), 1e-9), 0u);
}

TEST(Conformed, FacesSharingAnEdgeShareItsNewVertexAndOtherEdgesAreUntouched) {
  // Two triangles of one surface share the edge a-b; a vertex of another surface lies on it.
  ExportMesh m;
  const std::uint32_t a = addVertex(m, {0, 0, 0}, {0, 0, 0}), b = addVertex(m, {2, 0, 0}, {2, 2, 2});
  const std::uint32_t c = addVertex(m, {1, 1, 0}, {1, 1, 1}), d = addVertex(m, {1, -1, 0}, {1, 1, 1});
  addFace(m, {a, b, c}, {1, 1, 1});
  addFace(m, {b, a, d}, {1, 1, 1});
  const std::uint32_t e = addVertex(m, {0.5, 0, 0}, {9, 9, 9});  // the other surface's point
  const std::uint32_t g = addVertex(m, {0.5, 0, 1}, {9, 9, 9}), h = addVertex(m, {0.2, 0, 1}, {9, 9, 9});
  addFace(m, {h, e, g}, {9, 9, 9});
  ConformityStats stats;
  const ExportMesh out = conformed(m, {}, &stats);
  EXPECT_EQ(stats.insertedVertices, 1u);
  const std::vector<std::uint32_t> first = faceOf(out, 0), second = faceOf(out, 1);
  ASSERT_EQ(first.size(), 4u);
  ASSERT_EQ(second.size(), 4u);
  EXPECT_EQ(first[1], second[1]);  // one vertex, between a and b in both (opposite) orders
  EXPECT_EQ(out.positions[first[1]], Vec3(0.5, 0, 0));
  EXPECT_EQ(out.vertexRadiosity[first[1]], (Rgb{0.5, 0.5, 0.5}));
  EXPECT_EQ(faceOf(out, 2), faceOf(m, 2));
}

TEST(Conformed, AMeshWithoutForeignPointsOnItsEdgesIsUnchanged) {
  ExportMesh m;
  const std::uint32_t a = addVertex(m, {0, 0, 0}, {1, 0, 0}), b = addVertex(m, {1, 0, 0}, {0, 1, 0});
  const std::uint32_t c = addVertex(m, {1, 1, 0}, {0, 0, 1}), d = addVertex(m, {0, 1, 0}, {1, 1, 1});
  addFace(m, {a, b, c, d}, {1, 1, 1});
  // A coincident copy of a corner (another surface's) is not inside any edge.
  const std::uint32_t a2 = addVertex(m, {0, 0, 0}, {5, 5, 5}), e = addVertex(m, {0, 0, 1}, {5, 5, 5});
  const std::uint32_t f = addVertex(m, {0, 1, 1}, {5, 5, 5});
  addFace(m, {a2, e, f}, {5, 5, 5});
  const ExportMesh out = conformed(m);
  EXPECT_EQ(out.positions, m.positions);
  EXPECT_EQ(out.faceVertices, m.faceVertices);
  EXPECT_EQ(out.faceStart, m.faceStart);
}

TEST(Conformed, ACreaseBetweenDifferentlyRefinedSurfacesTriangulatesWithoutTJunctionsOrFlatTriangles) {
  // Floor (z = 0, y in [0, 1]) and wall (y = 0, z in [0, 1]) meet along x in [0, 1] at y = z = 0.
  // The floor's edge is split into 4, the wall's into 3 (not dyadic, so no point coincides).
  ExportMesh m;
  std::vector<std::uint32_t> floorNear, floorFar, wallEdge;
  for (int i = 0; i <= 4; ++i) {
    floorNear.push_back(addVertex(m, {i / 4.0, 0, 0}, {1, 0, 0}));
    floorFar.push_back(addVertex(m, {i / 4.0, 1, 0}, {1, 0, 0}));
  }
  for (int i = 0; i < 4; ++i) addFace(m, {floorNear[i], floorNear[i + 1], floorFar[i + 1], floorFar[i]}, {1, 0, 0});
  for (int i = 0; i <= 3; ++i) wallEdge.push_back(addVertex(m, {i / 3.0, 0, 0}, {0, 1, 0}));
  const std::uint32_t w1 = addVertex(m, {1, 0, 1}, {0, 1, 0}), w0 = addVertex(m, {0, 0, 1}, {0, 1, 0});
  addFace(m, {wallEdge[3], wallEdge[2], wallEdge[1], wallEdge[0], w0, w1}, {0, 1, 0});
  const ExportMesh out = conformed(m);
  EXPECT_GT(bruteForceTJunctions(triangulated(m), 1e-9), 0u);
  const ExportMesh tri = triangulated(out);
  EXPECT_EQ(bruteForceTJunctions(tri, 1e-9), 0u);
  // Colours stay per side: every new vertex has its own face's colour.
  for (std::size_t f = 0; f < out.faceCount(); ++f)
    for (std::uint32_t v : faceOf(out, f)) {
      EXPECT_NEAR(out.vertexRadiosity[v].r, out.faceRadiosity[f].r, 1e-15);
      EXPECT_NEAR(out.vertexRadiosity[v].g, out.faceRadiosity[f].g, 1e-15);
    }
  // Every fan triangle keeps a positive area: the fan centre stays inside.
  for (std::size_t f = 0; f < tri.faceCount(); ++f) {
    const std::vector<std::uint32_t> c = faceOf(tri, f);
    EXPECT_GT((tri.positions[c[1]] - tri.positions[c[0]]).cross(tri.positions[c[2]] - tri.positions[c[0]]).norm(), 1e-6);
  }
}

TEST(Conformed, LightmapUvsAreInterpolatedAndAMismatchThrows) {
  ExportMesh m = twoSurfaces();
  for (const Vec3& p : m.positions) m.lightmapUv.push_back({p.x() / 2, p.y()});
  const ExportMesh out = conformed(m);
  ASSERT_EQ(out.lightmapUv.size(), out.positions.size());
  for (std::size_t v = 0; v < out.positions.size(); ++v)
    EXPECT_EQ(out.lightmapUv[v], Vec2(out.positions[v].x() / 2, out.positions[v].y()));
  m.lightmapUv.pop_back();
  EXPECT_THROW(conformed(m), std::runtime_error);
}

TEST(Triangulated, AnotherSurfacesVertexOnASpokeSplitsTheTwoFanTrianglesAndOneInsideATriangleIsLeftAlone) {
  // A floor square fanned from (1, 1, 0); a leg (a vertical triangle) stands with one corner on
  // the spoke to (2, 2, 0), another strictly inside the fan triangle below it.
  ExportMesh m;
  const std::uint32_t a = addVertex(m, {0, 0, 0}, {0, 0, 0}), b = addVertex(m, {2, 0, 0}, {2, 0, 0});
  const std::uint32_t c = addVertex(m, {2, 2, 0}, {4, 0, 0}), d = addVertex(m, {0, 2, 0}, {2, 0, 0});
  addFace(m, {a, b, c, d}, {2, 0, 0});
  const std::uint32_t onSpoke = addVertex(m, {1.5, 1.5, 0}, {0, 9, 0}), inside = addVertex(m, {1.5, 1.2, 0}, {0, 9, 0});
  const std::uint32_t top = addVertex(m, {1.5, 1.5, 1}, {0, 9, 0});
  addFace(m, {onSpoke, inside, top}, {0, 9, 0});
  const ExportMesh tri = triangulated(m);
  // Fan: 4 triangles; the spoke point splits two of them: 6, plus the leg.
  EXPECT_EQ(tri.faceCount(), 7u);
  ASSERT_EQ(tri.positions.size(), m.positions.size() + 2);  // the centre and the spoke point
  EXPECT_EQ(tri.positions.back(), Vec3(1.5, 1.5, 0));
  // Halfway along the spoke from the centre (mean of the corners: 2) to corner c (4).
  EXPECT_DOUBLE_EQ(tri.vertexRadiosity.back().r, 3.0);
  EXPECT_EQ(tri.vertexRadiosity.back().g, 0.0);
  EXPECT_EQ(bruteForceTJunctions(tri, 1e-9), 0u);
  // The floor's triangles still cover the square exactly.
  double area = 0;
  for (std::size_t f = 0; f + 1 < tri.faceCount(); ++f) {
    const std::vector<std::uint32_t> t = faceOf(tri, f);
    area += 0.5 * (tri.positions[t[1]] - tri.positions[t[0]]).cross(tri.positions[t[2]] - tri.positions[t[0]]).z();
  }
  EXPECT_NEAR(area, 4.0, 1e-12);
}

}  // namespace
}  // namespace radmesh
