// Tests of triangulated(): a quadtree-refined mesh with T-vertices becomes a crack-free,
// area-preserving triangle mesh without degenerate triangles.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "support/export_mesh_builder.h"
#include "surface/triangulate.h"

namespace radmesh {
namespace {

using test::addFace;

double triangleArea(const Vec3& a, const Vec3& b, const Vec3& c) { return 0.5 * (b - a).cross(c - a).norm(); }
// Signed area seen from +z (positive = counter-clockwise).
double signedAreaZ(const Vec3& a, const Vec3& b, const Vec3& c) { return 0.5 * (b - a).cross(c - a).z(); }

struct Leaf {
  int x, y, size;  // in units of the finest cell
};

// A 4×4 grid of cells of size 4 (finest unit 1) over [0,16]², with three cells refined to
// size 2 and one of those children refined again to size 1: neighbours of refined cells get
// one or three collinear T-vertices on a side, like the solver's in-place splits. Each leaf is
// a polygon listing EVERY mesh vertex on its boundary, counter-clockwise seen from +z.
// Face radiosity is unique per face so the test can group triangles by their parent face.
ExportMesh quadtreeMesh(double unit = 0.25) {
  std::vector<Leaf> leaves;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      const bool refine = (i == 1 && j == 1) || (i == 2 && j == 1) || (i == 1 && j == 2);
      if (!refine) {
        leaves.push_back({4 * i, 4 * j, 4});
        continue;
      }
      for (int b = 0; b < 2; ++b)
        for (int a = 0; a < 2; ++a) {
          const int x = 4 * i + 2 * a, y = 4 * j + 2 * b;
          if (i == 1 && j == 1 && a == 1 && b == 1) {
            for (int d = 0; d < 2; ++d)
              for (int c = 0; c < 2; ++c) leaves.push_back({x + c, y + d, 1});
          } else {
            leaves.push_back({x, y, 2});
          }
        }
    }
  std::map<std::pair<int, int>, std::uint32_t> vertexIndex;
  ExportMesh mesh;
  for (const Leaf& l : leaves)
    for (auto [x, y] : {std::pair{l.x, l.y}, {l.x + l.size, l.y}, {l.x + l.size, l.y + l.size}, {l.x, l.y + l.size}})
      if (vertexIndex.emplace(std::pair{x, y}, static_cast<std::uint32_t>(mesh.positions.size())).second) {
        mesh.positions.emplace_back(x * unit, y * unit, 0);
        mesh.vertexRadiosity.push_back(Rgb(x * 0.1, y * 0.1, 1.0));
      }
  auto at = [&](int x, int y) -> const std::uint32_t* {
    const auto it = vertexIndex.find({x, y});
    return it == vertexIndex.end() ? nullptr : &it->second;
  };
  for (std::size_t f = 0; f < leaves.size(); ++f) {
    const Leaf& l = leaves[f];
    std::vector<std::uint32_t> corners;
    const int s = l.size;
    // Walk the boundary one finest unit at a time: bottom (+x), right (+y), top (−x), left (−y).
    for (int t = 0; t < s; ++t)
      if (auto v = at(l.x + t, l.y)) corners.push_back(*v);
    for (int t = 0; t < s; ++t)
      if (auto v = at(l.x + s, l.y + t)) corners.push_back(*v);
    for (int t = 0; t < s; ++t)
      if (auto v = at(l.x + s - t, l.y + s)) corners.push_back(*v);
    for (int t = 0; t < s; ++t)
      if (auto v = at(l.x, l.y + s - t)) corners.push_back(*v);
    addFace(mesh, corners, Rgb(static_cast<double>(f), 0.5, 0.25));
  }
  return mesh;
}

using Edge = std::pair<std::uint32_t, std::uint32_t>;

TEST(Triangulated, TestMeshHasTVertices) {
  // Guard for the test itself: the mesh must really contain polygons with collinear vertices.
  const ExportMesh mesh = quadtreeMesh();
  std::size_t maxCorners = 0;
  for (std::size_t f = 0; f < mesh.faceCount(); ++f)
    maxCorners = std::max<std::size_t>(maxCorners, mesh.faceStart[f + 1] - mesh.faceStart[f]);
  // The size-4 cell below the refined block has 1 + 1 T-vertices on its top side, the refined
  // size-2 cells next to the size-1 cells have 1 each; the largest polygon has >= 6 corners.
  EXPECT_GE(maxCorners, 6u);
}

TEST(Triangulated, QuadtreeMeshStaysCrackFreeAndAreaPreserving) {
  const double unit = 0.25;
  const ExportMesh mesh = quadtreeMesh(unit);
  const ExportMesh tri = triangulated(mesh);

  // Original vertices are kept, at the same indices.
  ASSERT_GE(tri.positions.size(), mesh.positions.size());
  ASSERT_EQ(tri.vertexRadiosity.size(), tri.positions.size());
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    ASSERT_EQ(tri.positions[v], mesh.positions[v]);
    ASSERT_EQ(tri.vertexRadiosity[v], mesh.vertexRadiosity[v]);
  }

  // Group triangles by parent face (unique face radiosity .r = face index).
  ASSERT_EQ(tri.faceRadiosity.size(), tri.faceCount());
  std::vector<double> areaOfFace(mesh.faceCount(), 0.0);
  std::vector<bool> vertexUsed(tri.positions.size(), false);
  std::map<Edge, int> directedEdgeUses;
  // Smallest triangle: a fan triangle has a sub-edge of length ≥ unit as base and the centre
  // of its square at height size/2 ≥ unit/2, so its area is ≥ unit²/4.
  const double minimumArea = unit * unit / 4;
  for (std::size_t t = 0; t < tri.faceCount(); ++t) {
    ASSERT_EQ(tri.faceStart[t + 1] - tri.faceStart[t], 3u) << "face " << t << " is not a triangle";
    const std::uint32_t* c = tri.faceVertices.data() + tri.faceStart[t];
    const Vec3 &a = tri.positions[c[0]], &b = tri.positions[c[1]], &d = tri.positions[c[2]];
    const double area = signedAreaZ(a, b, d);
    ASSERT_GE(area, minimumArea * (1 - 1e-12)) << "triangle " << t << " is degenerate or flipped";
    const auto parent = static_cast<std::size_t>(tri.faceRadiosity[t].r);
    ASSERT_LT(parent, mesh.faceCount());
    ASSERT_EQ(tri.faceRadiosity[t], mesh.faceRadiosity[parent]);
    areaOfFace[parent] += area;
    for (int i = 0; i < 3; ++i) {
      vertexUsed[c[i]] = true;
      ++directedEdgeUses[{c[i], c[(i + 1) % 3]}];
    }
  }
  for (std::size_t v = 0; v < vertexUsed.size(); ++v) EXPECT_TRUE(vertexUsed[v]) << "vertex " << v << " unused";

  // Areas: each leaf polygon is a square, so its area is size²; sum of squares is 16² units.
  double total = 0;
  for (std::size_t f = 0; f < mesh.faceCount(); ++f) {
    const Vec3& p0 = mesh.positions[mesh.faceVertices[mesh.faceStart[f]]];
    double polygonArea = 0;  // fan from corner 0 (exact for convex polygons)
    for (std::uint32_t i = mesh.faceStart[f] + 1; i + 1 < mesh.faceStart[f + 1]; ++i)
      polygonArea += signedAreaZ(p0, mesh.positions[mesh.faceVertices[i]], mesh.positions[mesh.faceVertices[i + 1]]);
    // Sums of a few dozen products of multiples of 0.25: exact or within a few ulp.
    EXPECT_NEAR(areaOfFace[f], polygonArea, 1e-12) << "face " << f;
    total += areaOfFace[f];
  }
  EXPECT_NEAR(total, 16 * unit * 16 * unit, 1e-12);

  // Every original (sub-)edge between consecutive polygon vertices is a triangle edge with the
  // same direction.
  for (std::size_t f = 0; f < mesh.faceCount(); ++f) {
    const std::uint32_t begin = mesh.faceStart[f], n = mesh.faceStart[f + 1] - begin;
    for (std::uint32_t i = 0; i < n; ++i) {
      const Edge e{mesh.faceVertices[begin + i], mesh.faceVertices[begin + (i + 1) % n]};
      EXPECT_EQ(directedEdgeUses[e], 1) << "edge " << e.first << "-" << e.second << " of face " << f;
    }
  }
  // Crack-free: every directed edge is used once, and its reverse once as well unless the edge
  // lies on the outline of the square [0, 4]² (the only boundary of this mesh).
  const double side = 16 * unit;
  auto onOutline = [&](const Vec3& a, const Vec3& b) {
    for (int axis = 0; axis < 2; ++axis)
      for (double value : {0.0, side})
        if (a[axis] == value && b[axis] == value) return true;
    return false;
  };
  for (const auto& [edge, uses] : directedEdgeUses) {
    EXPECT_EQ(uses, 1);
    const bool hasTwin = directedEdgeUses.count({edge.second, edge.first}) == 1;
    EXPECT_EQ(hasTwin, !onOutline(tri.positions[edge.first], tri.positions[edge.second]))
        << "edge " << edge.first << "-" << edge.second;
  }
}

TEST(Triangulated, CentreIsTheAreaCentroidAndCarriesTheLinearFit) {
  // A unit square with three T-vertices on its bottom side: the vertex mean would be pulled
  // down to y = 2/7; the area centroid stays at (0.5, 0.5). The vertex values are the linear
  // field 2 + 3x − y, so the centre's fitted value is 2 + 1.5 − 0.5 = 3 (the vertex mean,
  // pulled down with the position, would be 2 + 1.5 − 2/7).
  ExportMesh mesh;
  mesh.positions = {{0, 0, 0}, {0.25, 0, 0}, {0.5, 0, 0}, {0.75, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  for (const Vec3& p : mesh.positions) mesh.vertexRadiosity.push_back(Rgb::grey(2 + 3 * p.x() - p.y()));
  addFace(mesh, {0, 1, 2, 3, 4, 5, 6}, Rgb(9, 8, 7));
  const ExportMesh tri = triangulated(mesh);
  ASSERT_EQ(tri.positions.size(), 8u);
  ASSERT_EQ(tri.faceCount(), 7u);
  EXPECT_NEAR((tri.positions[7] - Vec3(0.5, 0.5, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR(tri.vertexRadiosity[7].r, 3.0, 1e-14);
  for (const Rgb& b : tri.faceRadiosity) EXPECT_EQ(b, Rgb(9, 8, 7));
}

TEST(Triangulated, TiltedPolygonAndTrianglePassThrough) {
  // A pentagon with a collinear T-vertex on a plane tilted out of every axis, plus a triangle
  // that must be copied unchanged. Areas are compared in 3D.
  const Vec3 u = Vec3(1, 2, 0.5).normalized();
  const Vec3 w = u.cross(Vec3(0.3, -1, 2)).normalized();
  const Vec3 origin(10, -3, 7);
  auto plane = [&](double a, double b) { return Vec3(origin + a * u + b * w); };
  ExportMesh mesh;
  mesh.positions = {plane(0, 0), plane(1, 0), plane(2, 0), plane(2, 1), plane(0, 1), plane(3, 3)};
  mesh.vertexRadiosity.assign(6, Rgb::grey(0.5));
  addFace(mesh, {0, 1, 2, 3, 4}, Rgb::grey(1));
  addFace(mesh, {2, 5, 3}, Rgb::grey(2));
  const ExportMesh tri = triangulated(mesh);
  ASSERT_EQ(tri.faceCount(), 5u + 1u);
  // The triangle is the last face here, as written, with its radiosity.
  const std::uint32_t* last = tri.faceVertices.data() + tri.faceStart[5];
  EXPECT_EQ(std::vector<std::uint32_t>(last, last + 3), (std::vector<std::uint32_t>{2, 5, 3}));
  EXPECT_EQ(tri.faceRadiosity[5], Rgb::grey(2));
  double pentagonArea = 0;
  for (std::size_t t = 0; t < 5; ++t) {
    const std::uint32_t* c = tri.faceVertices.data() + tri.faceStart[t];
    const double area = triangleArea(tri.positions[c[0]], tri.positions[c[1]], tri.positions[c[2]]);
    // The 2×1 rectangle's centre is 0.5 from the long sides and 1 from the short ones; the
    // smallest fan triangle has base 1 and height 0.5: area 0.25.
    EXPECT_GE(area, 0.25 * (1 - 1e-12));
    pentagonArea += area;
  }
  EXPECT_NEAR(pentagonArea, 2.0, 1e-12);  // 2×1 in an orthonormal (u, w) frame
  // The centre lies in the polygon's plane.
  EXPECT_NEAR((tri.positions[6] - origin).dot(u.cross(w)), 0, 1e-12);
}

TEST(Triangulated, DegeneratePolygonDoesNotCrashOrProduceNaN) {
  ExportMesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};  // all collinear: zero area
  mesh.vertexRadiosity.assign(4, Rgb::grey(1));
  addFace(mesh, {0, 1, 2, 3}, Rgb::grey(1));
  const ExportMesh tri = triangulated(mesh);
  ASSERT_EQ(tri.positions.size(), 5u);
  EXPECT_TRUE(tri.positions[4].allFinite());
  EXPECT_NEAR((tri.positions[4] - Vec3(1.5, 0, 0)).norm(), 0, 1e-15);  // vertex mean fallback
}

TEST(Triangulated, InconsistentMeshThrows) {
  ExportMesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh.vertexRadiosity.assign(3, Rgb{});
  addFace(mesh, {0, 1, 3}, Rgb{});
  EXPECT_THROW(triangulated(mesh), std::runtime_error);
}

}  // namespace
}  // namespace radmesh
