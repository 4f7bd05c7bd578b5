// Tests of PolygonFan: the area-centroid centre, and interpolation that reproduces the vertex
// values, is linear along edges and stays a convex blend just outside the face.
#include "support/export_mesh_builder.h"
#include "surface/polygon_fan.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "surface/triangulate.h"

namespace radmesh {
namespace {

const Vec3 kUp(0, 0, 1);

using test::addFace;

// A quad with no symmetry, (0,0) (4,0) (3,2) (0,3), with a T-vertex at (2,0) on its bottom
// side. Shoelace: area 17/2, centroid (83/51, 61/51); the vertex mean (9/5, 1) is elsewhere.
ExportMesh skewQuad() {
  ExportMesh mesh;
  mesh.positions = {{0, 0, 0}, {2, 0, 0}, {4, 0, 0}, {3, 2, 0}, {0, 3, 0}};
  for (int i = 0; i < 5; ++i) mesh.vertexRadiosity.push_back(Rgb(1 + i, 2 * i, 10 - i * i));
  addFace(mesh, {0, 1, 2, 3, 4}, Rgb::grey(1));
  return mesh;
}

void expectNear(const Rgb& a, const Rgb& b, double tolerance) {
  EXPECT_NEAR(a.r, b.r, tolerance);
  EXPECT_NEAR(a.g, b.g, tolerance);
  EXPECT_NEAR(a.b, b.b, tolerance);
}

TEST(PolygonFan, CentreIsTheAreaCentroidNotTheVertexMean) {
  const ExportMesh mesh = skewQuad();
  const PolygonFan fan = fanOf(mesh, 0);
  EXPECT_NEAR((fan.centre - Vec3(83.0 / 51, 61.0 / 51, 0)).norm(), 0, 1e-14);
  EXPECT_GT((fan.centre - Vec3(9.0 / 5, 1, 0)).norm(), 0.1);
}

/// A linear field over the plane z = 0, different per channel.
Rgb linearField(const Vec3& p) { return {1 + 0.5 * p.x() - 0.25 * p.y(), 2 - 0.1 * p.x() + 0.3 * p.y(), 0.7 + 0.2 * p.x()}; }

TEST(PolygonFan, ReproducesALinearFieldOnAPolygonWithTVertices) {
  // Three T-vertices on the bottom side pull the vertex mean's value towards that side's
  // values, so a centre carrying the mean would bend a linear field; the least-squares fit at
  // the centroid does not. Exact up to double rounding (values ~1, a few dozen operations).
  ExportMesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}, {4, 0, 0}, {3, 2, 0}, {0, 3, 0}};
  for (const Vec3& p : mesh.positions) mesh.vertexRadiosity.push_back(linearField(p));
  addFace(mesh, {0, 1, 2, 3, 4, 5, 6}, Rgb::grey(1));
  const PolygonFan fan = fanOf(mesh, 0);
  expectNear(fan.centreRadiosity, linearField(fan.centre), 1e-12);
  // ... and so is every interior point of every fan triangle.
  for (double x : {0.3, 1.1, 2.5, 3.2})
    for (double y : {0.2, 0.9, 1.7}) {
      const Vec3 p(x, y, 0);
      if (x > 4 - 0.5 * y) continue;  // outside the side (4,0)-(3,2)
      expectNear(fanRadiosity(mesh, 0, fan, p, kUp), linearField(p), 1e-12);
    }
  // The plain mean is measurably elsewhere (so the test can tell the two apart).
  Rgb mean;
  for (const Rgb& b : mesh.vertexRadiosity) mean += b * (1.0 / 7);
  EXPECT_GT(std::abs(mean.r - linearField(fan.centre).r), 0.05);
}

TEST(PolygonFan, CentreWeightsAreTheCentreValueAsALinearFunctionOfTheCorners) {
  // The skew quad's corners carry values that are not linear in the position, and no channel
  // reaches the clamp: the centre value must be Σ_j weight(p_j) v_j per channel, the weights
  // must sum to 1, and at the vertex mean (not this face's centre) they must be 1/n each.
  const ExportMesh mesh = skewQuad();
  const PolygonFan fan = fanOf(mesh, 0);
  auto position = [&](std::size_t i) -> const Vec3& { return mesh.positions[i]; };
  const FanCentreWeights weight = fanCentreWeights(5, position, kUp, fan.centre);
  Rgb combined;
  double sum = 0;
  for (std::size_t i = 0; i < 5; ++i) {
    combined += mesh.vertexRadiosity[i] * weight(mesh.positions[i]);
    sum += weight(mesh.positions[i]);
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);
  // Clamping would show as a channel at a corner value's bound; make sure none is there.
  ASSERT_GT(fan.centreRadiosity.r, 1.0 + 1e-6);
  ASSERT_LT(fan.centreRadiosity.r, 5.0 - 1e-6);
  expectNear(combined, fan.centreRadiosity, 1e-12);
  const FanCentreWeights atMean = fanCentreWeights(5, position, kUp, Vec3(9.0 / 5, 1, 0));
  for (std::size_t i = 0; i < 5; ++i) EXPECT_NEAR(atMean(mesh.positions[i]), 0.2, 1e-12);
}

TEST(PolygonFan, CentreValueStaysWithinTheVertexValues) {
  // A curved field (one high corner) must not make the fitted centre overshoot: it is clamped
  // per channel to the range of the face's vertex values.
  ExportMesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}};
  mesh.vertexRadiosity = {Rgb::grey(0), Rgb::grey(0), Rgb::grey(0), Rgb::grey(10), Rgb::grey(0)};
  addFace(mesh, {0, 1, 2, 3, 4}, Rgb::grey(1));
  const PolygonFan fan = fanOf(mesh, 0);
  EXPECT_GE(fan.centreRadiosity.r, 0);
  EXPECT_LE(fan.centreRadiosity.r, 10);
}

TEST(PolygonFan, CentreOfAParallelogramWithoutTVerticesIsTheMean) {
  // Symmetry: for a parallelogram the centroid is the vertex mean, where the fit equals the mean.
  ExportMesh mesh;
  mesh.positions = {{0, 0, 0}, {2, 0, 0}, {3, 1, 0}, {1, 1, 0}};
  mesh.vertexRadiosity = {Rgb(1, 2, 3), Rgb(5, 1, 0), Rgb(2, 2, 9), Rgb(0, 4, 1)};
  addFace(mesh, {0, 1, 2, 3}, Rgb::grey(1));
  expectNear(fanOf(mesh, 0).centreRadiosity, Rgb(2, 2.25, 3.25), 1e-12);
}

TEST(PolygonFan, InterpolationAtTheCentreIsTheCentreValue) {
  const ExportMesh mesh = skewQuad();
  const PolygonFan fan = fanOf(mesh, 0);
  expectNear(fanRadiosity(mesh, 0, fan, fan.centre, kUp), fan.centreRadiosity, 1e-12);
}

TEST(PolygonFan, InterpolationAtAVertexIsTheVertexValue) {
  const ExportMesh mesh = skewQuad();
  const PolygonFan fan = fanOf(mesh, 0);
  for (std::size_t v = 0; v < mesh.positions.size(); ++v)
    expectNear(fanRadiosity(mesh, 0, fan, mesh.positions[v], kUp), mesh.vertexRadiosity[v], 1e-12);
}

TEST(PolygonFan, InterpolationIsLinearAlongEachEdge) {
  const ExportMesh mesh = skewQuad();
  const PolygonFan fan = fanOf(mesh, 0);
  const std::size_t n = mesh.positions.size();
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t a = k, b = (k + 1) % n;
    for (double t : {0.1, 0.25, 0.5, 0.9}) {
      const Vec3 p = (1 - t) * mesh.positions[a] + t * mesh.positions[b];
      expectNear(fanRadiosity(mesh, 0, fan, p, kUp), mesh.vertexRadiosity[a] * (1 - t) + mesh.vertexRadiosity[b] * t, 1e-12);
    }
  }
}

TEST(PolygonFan, InterpolationIsLinearAlongTheSpokeToTheCentre) {
  // Inside a fan triangle the value is linear in position, so halfway along the spoke from a
  // vertex to the centre it is the average of the two values.
  const ExportMesh mesh = skewQuad();
  const PolygonFan fan = fanOf(mesh, 0);
  const Vec3 p = 0.5 * (mesh.positions[3] + fan.centre);
  expectNear(fanRadiosity(mesh, 0, fan, p, kUp), (mesh.vertexRadiosity[3] + fan.centreRadiosity) * 0.5, 1e-12);
}

TEST(PolygonFan, TriangleIsItsOwnFanAndInterpolatesLinearly) {
  ExportMesh mesh;
  mesh.positions = {{0, 0, 0}, {3, 0, 0}, {1, 2, 0}};
  // A linear function of position, B = 1 + x + 2y per channel, is reproduced exactly.
  for (const Vec3& p : mesh.positions) mesh.vertexRadiosity.push_back(Rgb::grey(1 + p.x() + 2 * p.y()));
  addFace(mesh, {0, 1, 2}, Rgb::grey(1));
  const PolygonFan fan = fanOf(mesh, 0);
  EXPECT_EQ(fanTriangleCount(3), 1u);
  const FanTriangle t = fanTriangle(mesh, 0, fan, 0);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(t.position[i], mesh.positions[i]);
  const Vec3 p(1.2, 0.7, 0);
  EXPECT_NEAR(fanRadiosity(mesh, 0, fan, p, kUp).g, 1 + 1.2 + 1.4, 1e-12);
  EXPECT_NEAR(interpolate(t, p, kUp).g, 1 + 1.2 + 1.4, 1e-12);
}

TEST(PolygonFan, PointJustOutsideGivesAConvexBlend) {
  // Rounding can put a point a hair outside its face; the value must stay within the range
  // of the corner values instead of extrapolating.
  const ExportMesh mesh = skewQuad();
  const PolygonFan fan = fanOf(mesh, 0);
  const Rgb b = fanRadiosity(mesh, 0, fan, Vec3(1, -0.5, 0), kUp);
  double lo = fan.centreRadiosity.r, hi = lo;
  for (const Rgb& v : mesh.vertexRadiosity) lo = std::min(lo, v.r), hi = std::max(hi, v.r);
  EXPECT_GE(b.r, lo);
  EXPECT_LE(b.r, hi);
}

TEST(PolygonFan, DegeneratePolygonFallsBackToTheVertexMean) {
  ExportMesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};  // collinear: zero area
  for (int i = 0; i < 4; ++i) mesh.vertexRadiosity.push_back(Rgb::grey(i));
  addFace(mesh, {0, 1, 2, 3}, Rgb::grey(1));
  const PolygonFan fan = fanOf(mesh, 0);
  EXPECT_NEAR((fan.centre - Vec3(1.5, 0, 0)).norm(), 0, 1e-15);
  const Rgb b = fanRadiosity(mesh, 0, fan, Vec3(1, 0, 0), kUp);
  EXPECT_TRUE(std::isfinite(b.r));
  EXPECT_EQ(b, fan.centreRadiosity);  // every fan triangle is degenerate: the centre's value
}

TEST(PolygonFan, TriangulatedWritesTheFanCentreExactly) {
  // triangulated() and every other user must agree to the bit, so the exported file is what
  // the lightmap bakes, render draws and eval measures.
  const ExportMesh mesh = skewQuad();
  const ExportMesh tri = triangulated(mesh);
  const PolygonFan fan = fanOf(mesh, 0);
  ASSERT_EQ(tri.positions.size(), 6u);
  EXPECT_EQ(tri.positions[5], fan.centre);
  EXPECT_EQ(tri.vertexRadiosity[5], fan.centreRadiosity);
  ASSERT_EQ(tri.faceCount(), 5u);
  for (std::size_t k = 0; k < 5; ++k) {
    const FanTriangle t = fanTriangle(mesh, 0, fan, k);
    const std::uint32_t* c = tri.faceVertices.data() + tri.faceStart[k];
    for (int i = 0; i < 3; ++i) EXPECT_EQ(tri.positions[c[i]], t.position[i]) << "triangle " << k << " corner " << i;
  }
}

TEST(PolygonFan, MeanOfALinearFieldIsItsValueAtTheAreaCentroid) {
  // The mean of a linear field over a polygon is its value at the area centroid, and the fan
  // reproduces a linear field exactly (test above), so fanMean must give linearField(centroid),
  // (83/51, 61/51) for skewQuad's outline, up to double rounding. The vertex mean, which
  // weights the T-vertex like a corner, is measurably different.
  ExportMesh mesh = skewQuad();
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) mesh.vertexRadiosity[v] = linearField(mesh.positions[v]);
  const Rgb mean = fanMean(mesh, 0, fanOf(mesh, 0));
  expectNear(mean, linearField(Vec3(83.0 / 51, 61.0 / 51, 0)), 1e-12);
  Rgb vertexMean;
  for (const Rgb& b : mesh.vertexRadiosity) vertexMean += b * (1.0 / 5);
  EXPECT_GT(std::abs(vertexMean.r - mean.r), 0.05);
}

TEST(PolygonFan, MeanOverATriangleIsItsCornersMean) {
  // Any values on a triangle: the linear interpolant's mean is the corners' mean (exact).
  ExportMesh mesh;
  mesh.positions = {{0, 0, 0}, {5, 1, 0}, {1, 4, 0}};
  mesh.vertexRadiosity = {Rgb(1, 0, 9), Rgb(4, 2, 0), Rgb(7, 1, 3)};
  addFace(mesh, {0, 1, 2}, Rgb::grey(1));
  expectNear(fanMean(mesh, 0, fanOf(mesh, 0)), Rgb(4, 1, 4), 1e-12);
}

}  // namespace
}  // namespace radmesh
