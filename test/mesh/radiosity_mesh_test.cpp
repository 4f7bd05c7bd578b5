// Tests of RadiosityMesh: in-place quadtree splits keep the OpenMesh mesh valid and crack-free.
#include "mesh/radiosity_mesh.h"

#include <gtest/gtest.h>

#include <OpenMesh/Tools/Utils/MeshCheckerT.hh>
#include <cmath>
#include <map>
#include <sstream>

#include "core/random.h"

namespace radmesh {
namespace {

Patch makePatch(const Scene& s, std::initializer_list<std::uint32_t> corners, std::uint32_t material = 0) {
  Patch p;
  int k = 0;
  for (auto c : corners) p.corners[k++] = c;
  p.cornerCount = static_cast<std::uint8_t>(k);
  Vec3 sum = Vec3::Zero();
  for (int i = 0; i < k; ++i) sum += s.positions[p.corners[i]].cross(s.positions[p.corners[(i + 1) % k]]);
  p.area = 0.5 * sum.norm();
  p.normal = sum.normalized();
  p.material = material;
  return p;
}

/// A 2×1 floor of two quads sharing an edge, a triangle sharing an edge with the second quad,
/// and a separate wall quad (own vertices) meeting the floor at a crease.
Scene makeScene() {
  Scene s;
  s.materials.push_back({"white", Rgb::grey(0.5), Rgb{}});
  s.positions = {{0, 0, 0},    {1, 0, 0}, {2, 0, 0}, {0, 0, -1}, {1, 0, -1}, {2, 0, -1},
                 {3, 0, -0.5}, {0, 0, 0}, {2, 0, 0}, {2, 1, 0},  {0, 1, 0}};
  // Floor normals +y: counter-clockwise seen from above (+y) is (x, -z) order.
  s.patches.push_back(makePatch(s, {0, 1, 4, 3}));
  s.patches.push_back(makePatch(s, {1, 2, 5, 4}));
  s.patches.push_back(makePatch(s, {2, 6, 5}));
  s.patches.push_back(makePatch(s, {7, 10, 9, 8}));  // wall at z = 0, normal -z (into -z half)
  return s;
}

double boundaryLength(const SurfaceMesh& m) {
  double length = 0;
  for (auto h : m.halfedges())
    if (h.is_boundary()) length += (m.point(h.to()) - m.point(h.from())).norm();
  return length;
}

TEST(RadiosityMesh, BuildsOneFacePerPatchAndSharesOnlyWithinASurface) {
  const Scene s = makeScene();
  const RadiosityMesh mesh(s);
  EXPECT_EQ(mesh.surface().n_faces(), 4u);
  EXPECT_EQ(mesh.leafCount(), 4u);
  EXPECT_DOUBLE_EQ(mesh.area(0), 1.0);
  EXPECT_DOUBLE_EQ(mesh.area(2), 0.5);
  EXPECT_DOUBLE_EQ(mesh.area(3), 2.0);
  // Floor quads share the edge (1,4): one edge, two faces.
  const auto h = mesh.surface().find_halfedge(SurfaceMesh::VertexHandle(1), SurfaceMesh::VertexHandle(4));
  ASSERT_TRUE(h.is_valid());
  EXPECT_FALSE(mesh.surface().is_boundary(mesh.surface().edge_handle(h)));
  // The wall shares no vertex with the floor even where they meet.
  for (auto v : mesh.surface().fv_range(mesh.face(3))) EXPECT_GE(v.idx(), 7);
}

TEST(RadiosityMesh, QuadSplitMakesFourQuartersAndATVertexInTheNeighbour) {
  const Scene s = makeScene();
  RadiosityMesh mesh(s);
  const ElementId first = mesh.split(0);
  EXPECT_EQ(mesh.leafCount(), 7u);
  for (int k = 0; k < 4; ++k) {
    EXPECT_DOUBLE_EQ(mesh.area(first + k), 0.25);
    EXPECT_EQ(mesh.parent(first + k), 0u);
    EXPECT_EQ(mesh.depth(first + k), 1);
    EXPECT_EQ(mesh.elementOfFace(mesh.face(first + k)), first + k);
    EXPECT_EQ(mesh.surface().valence(mesh.face(first + k)), 4u);
  }
  // Child k holds corner k of the parent.
  for (int k = 0; k < 4; ++k) EXPECT_EQ(mesh.corner(first + k, k), mesh.corner(0, k));
  // The unsplit neighbour (patch 1) now has a fifth vertex: the shared T-vertex at (1,0,-0.5).
  EXPECT_EQ(mesh.surface().valence(mesh.face(1)), 5u);
  EXPECT_TRUE(OpenMesh::Utils::MeshCheckerT<SurfaceMesh>(mesh.surface()).check());
}

TEST(RadiosityMesh, NeighbourReusesTheMidpointVertex) {
  const Scene s = makeScene();
  RadiosityMesh mesh(s);
  mesh.split(0);
  const std::size_t vertices = mesh.surface().n_vertices();
  mesh.split(1);
  // Quad 1 adds 3 edge midpoints (one of its 4 sides is shared and already split) + centre;
  // the triangle's shared side (2,5) gets its midpoint now as well.
  EXPECT_EQ(mesh.surface().n_vertices(), vertices + 4);
  EXPECT_EQ(mesh.surface().valence(mesh.face(2)), 4u);  // triangle with one T-vertex
}

TEST(RadiosityMesh, TriangleSplitMakesFourTriangles) {
  const Scene s = makeScene();
  RadiosityMesh mesh(s);
  const ElementId first = mesh.split(2);
  for (int k = 0; k < 4; ++k) {
    EXPECT_DOUBLE_EQ(mesh.area(first + k), 0.125);
    EXPECT_EQ(mesh.elementOfFace(mesh.face(first + k)), first + k);
    EXPECT_EQ(mesh.surface().valence(mesh.face(first + k)), 3u);
  }
  for (int k = 0; k < 3; ++k) EXPECT_EQ(mesh.corner(first + k, k), mesh.corner(2, k));
}

TEST(RadiosityMesh, ChildContainingAgreesWithSampledPoints) {
  const Scene s = makeScene();
  RadiosityMesh mesh(s);
  for (ElementId e : {0u, 2u}) {
    const ElementId first = mesh.split(e);
    RandomStream rng(7, e);
    for (int k = 0; k < 4; ++k)
      for (int i = 0; i < 200; ++i) {
        const Vec3 p = mesh.samplePoint(first + k, rng.uniform(), rng.uniform());
        EXPECT_EQ(mesh.childContaining(e, p), first + k);
      }
  }
}

TEST(RadiosityMesh, SampledPointsAreUniformByArea) {
  // A trapezoid: its two triangles have areas 1 and 2, so 1/3 of the samples fall in the
  // first. With n = 30000, the count's standard deviation is sqrt(n·p(1−p)) ≈ 81.6; accept 5σ.
  Scene s;
  s.materials.push_back({"white", Rgb::grey(0.5), Rgb{}});
  s.positions = {{0, 0, 0}, {0, 0, -1}, {2, 0, -1}, {1, 0, 0}};
  s.patches.push_back(makePatch(s, {0, 3, 2, 1}));
  RadiosityMesh mesh(s);
  RandomStream rng(3, 0);
  const int n = 30000;
  int left = 0;  // x < z-dependent split line: inside triangle (0, 3, 2)?
  for (int i = 0; i < n; ++i) {
    const Vec3 p = mesh.samplePoint(0, rng.uniform(), rng.uniform());
    // Triangle (0,0,0) (1,0,0) (2,0,-1): points with x >= -2·z... i.e. below the diagonal 0->2.
    if (p.x() > -2.0 * p.z()) ++left;
  }
  const double expected = n / 3.0, sigma = std::sqrt(n * (1.0 / 3.0) * (2.0 / 3.0));
  EXPECT_NEAR(left, expected, 5 * sigma);
}

TEST(RadiosityMesh, SmallestChildAreaIsTheSmallestOfTheChildrenSplitMakes) {
  // The trapezoid with parallel sides 1 (z = 0) and 2 (z = -1), area 1.5: split at its edge
  // midpoints and centre, the two children on the short side have area (3·1 + 2)/16 = 5/16 and
  // the two on the long side (1 + 3·2)/16 = 7/16 (a trapezoid of sides a, b, height h gives
  // (3a + b)h/16 and (a + 3b)h/16), against a mean of 1.5/4 = 6/16.
  Scene s;
  s.materials.push_back({"white", Rgb::grey(0.5), Rgb{}});
  s.positions = {{0, 0, 0}, {0, 0, -1}, {2, 0, -1}, {1, 0, 0}};
  s.patches.push_back(makePatch(s, {0, 3, 2, 1}));
  s.positions.insert(s.positions.end(), {{5, 0, 0}, {7, 0, 0}, {5, 0, -2}});  // a triangle: congruent children
  s.patches.push_back(makePatch(s, {4, 5, 6}));
  RadiosityMesh mesh(s);
  const double predicted = mesh.smallestChildArea(0), triangle = mesh.smallestChildArea(1);
  EXPECT_NEAR(predicted, 5.0 / 16.0, 1e-12);
  EXPECT_NEAR(triangle, 0.5, 1e-12);  // area 2
  for (ElementId e : {ElementId{0}, ElementId{1}}) {
    const double expected = e == 0 ? predicted : triangle;
    const ElementId first = mesh.split(e);
    double smallest = mesh.area(e);
    for (ElementId c = first; c < first + 4; ++c) smallest = std::min(smallest, mesh.area(c));
    EXPECT_NEAR(smallest, expected, 1e-12) << "element " << e;
  }
}

TEST(RadiosityMesh, ThousandsOfRandomSplitsKeepTheMeshValidAndCrackFree) {
  const Scene s = makeScene();
  RadiosityMesh mesh(s);
  const double boundaryBefore = boundaryLength(mesh.surface());
  RandomStream rng(42, 0);
  std::vector<Rgb> radiosity;
  for (int i = 0; i < 3000; ++i) {
    const auto leaves = mesh.leaves();
    // Favour deep leaves so that depths differ a lot between neighbours.
    const ElementId e = leaves[static_cast<std::size_t>(rng.uniform() * static_cast<double>(leaves.size()))];
    if (mesh.depth(e) >= 9) continue;
    mesh.split(e);
  }
  ASSERT_GT(mesh.leafCount(), 3000u);
  std::ostringstream log;
  EXPECT_TRUE(OpenMesh::Utils::MeshCheckerT<SurfaceMesh>(mesh.surface())
                  .check(OpenMesh::Utils::MeshCheckerT<SurfaceMesh>::CHECK_ALL, log))
      << log.str();
  // Crack-free: a crack would add boundary; in-place splits keep the boundary as it was.
  EXPECT_NEAR(boundaryLength(mesh.surface()), boundaryBefore, 1e-9 * boundaryBefore);
  EXPECT_EQ(mesh.surface().n_faces(), mesh.leafCount());

  // Areas add up: children sum to their parent, leaves to the patch, per patch.
  std::vector<double> leafArea(s.patches.size(), 0.0);
  for (ElementId e = 0; e < mesh.elementCount(); ++e) {
    if (mesh.isLeaf(e)) {
      leafArea[mesh.patch(e)] += mesh.area(e);
      // Each leaf's face is its own and the face's polygon has the element's area.
      EXPECT_EQ(mesh.elementOfFace(mesh.face(e)), e);
    } else {
      double children = 0;
      for (int k = 0; k < 4; ++k) children += mesh.area(mesh.firstChild(e) + k);
      EXPECT_NEAR(children, mesh.area(e), 1e-12 * mesh.area(e));
      EXPECT_EQ(mesh.area(mesh.firstChild(e)), mesh.area(e) / 4);  // regular quadtree
    }
  }
  for (std::size_t p = 0; p < s.patches.size(); ++p) EXPECT_NEAR(leafArea[p], s.patches[p].area, 1e-9);

  // Every face polygon's area (T-vertices included) equals its element's area.
  for (auto f : mesh.surface().faces()) {
    OpenMesh::Vec3d sum(0, 0, 0);
    for (auto h : mesh.surface().fh_range(f))
      sum += OpenMesh::cross(mesh.surface().point(h.from()), mesh.surface().point(h.to()));
    EXPECT_NEAR(0.5 * sum.norm(), mesh.area(mesh.elementOfFace(f)), 1e-12);
  }

  // Properties follow the split: radiosity stored per element lands on the right faces.
  radiosity.resize(mesh.elementCount());
  for (ElementId e = 0; e < mesh.elementCount(); ++e) radiosity[e] = Rgb(e, 2.0 * e, 0);
  mesh.storeRadiosity(radiosity);
  for (auto f : mesh.surface().faces()) EXPECT_EQ(mesh.faceRadiosity(f).r, mesh.elementOfFace(f));
}

TEST(RadiosityMesh, ExportAveragesVertexRadiosityWithinASurfaceOnly) {
  const Scene s = makeScene();
  RadiosityMesh mesh(s);
  std::vector<Rgb> radiosity(mesh.elementCount(), Rgb::grey(1));
  radiosity[3] = Rgb::grey(5);  // the wall
  radiosity[0] = Rgb::grey(3);  // floor quad 0 (area 1); quad 1 has 1 (area 1)
  mesh.storeRadiosity(radiosity);
  const ExportMesh out = mesh.toExportMesh();
  EXPECT_EQ(out.faceCount(), 4u);
  // Vertex 1 (shared by floor quads 0 and 1, equal areas) averages 3 and 1; the wall's
  // vertex at the same position (7 is at (0,0,0), not shared with the floor) keeps 5.
  EXPECT_DOUBLE_EQ(out.vertexRadiosity[1].r, 2.0);
  EXPECT_DOUBLE_EQ(out.vertexRadiosity[7].r, 5.0);
  EXPECT_DOUBLE_EQ(out.vertexRadiosity[0].r, 3.0);
}

TEST(RadiosityMesh, StoredDisplayedMeansAreTheMeansOfTheLinearFieldShown) {
  // Vertex values of a linear field f = 1 + x + 2y + 3z: every face's displayed mean is f at
  // its area centroid (the fan reproduces a linear field), and both the mesh's face property
  // and the export's face value become it, whatever the solver stored there before (7).
  const Scene s = makeScene();
  RadiosityMesh mesh(s);
  mesh.split(0);  // floor quad 0 into four: quad 1 gets a T-vertex on their shared edge
  mesh.storeRadiosity(std::vector<Rgb>(mesh.elementCount(), Rgb::grey(7)));
  auto field = [](const Vec3& p) { return Rgb::grey(1 + p.x() + 2 * p.y() + 3 * p.z()); };
  std::vector<Rgb> vertexValues;
  for (auto v : mesh.surface().vertices()) {
    const auto& q = mesh.surface().point(v);
    vertexValues.push_back(field(Vec3(q[0], q[1], q[2])));
  }
  ExportMesh polygons = mesh.toExportMesh(vertexValues);
  mesh.storeDisplayedMeans(polygons);
  std::size_t i = 0;
  for (auto f : mesh.surface().faces()) {
    const ElementId e = mesh.elementOfFace(f);
    // Tolerance: centroid() is cached in single precision, 2^-24 relative on coordinates <= 3,
    // so f there is off by up to (1 + 2 + 3) x 3 x 6e-8 = 1.1e-6; the fan's own rounding is far below.
    EXPECT_NEAR(mesh.faceRadiosity(f).r, field(mesh.centroid(e)).r, 2e-6) << "face " << i;
    EXPECT_EQ(polygons.faceRadiosity[i], mesh.faceRadiosity(f));
    ++i;
  }
  EXPECT_EQ(i, 7u);  // 4 children + quad 1 + triangle + wall
  ExportMesh other = RadiosityMesh(s).toExportMesh();
  EXPECT_THROW(mesh.storeDisplayedMeans(other), std::invalid_argument);
}

}  // namespace
}  // namespace radmesh
