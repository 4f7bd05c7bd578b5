// simplified(): a linear field collapses to the boundary polygon, colours stay within the
// tolerance at every removed vertex, boundaries and crease points survive, no T-junction appears.
#include "mesh/simplify.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

#include "surface/conformity.h"
#include "surface/display.h"
#include "surface/triangulate.h"

namespace radmesh {
namespace {

/// An n × n grid of quads over [x0, x0 + size] × [y0, y0 + size] mapped into 3D by `place`,
/// each quad split into two triangles, counter-clockwise in (u, v); radiosity from `field`.
template <class Place, class Field>
void addGrid(ExportMesh& mesh, int n, double size, Place place, Field field) {
  const auto first = static_cast<std::uint32_t>(mesh.positions.size());
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double u = size * i / n, v = size * j / n;
      mesh.positions.push_back(place(u, v));
      mesh.vertexRadiosity.push_back(field(u, v));
    }
  auto at = [&](int i, int j) { return first + static_cast<std::uint32_t>(j * (n + 1) + i); };
  auto triangle = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    mesh.faceVertices.insert(mesh.faceVertices.end(), {a, b, c});
    mesh.faceStart.push_back(static_cast<std::uint32_t>(mesh.faceVertices.size()));
    mesh.faceRadiosity.push_back((mesh.vertexRadiosity[a] + mesh.vertexRadiosity[b] + mesh.vertexRadiosity[c]) * (1.0 / 3));
  };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      triangle(at(i, j), at(i + 1, j), at(i + 1, j + 1));
      triangle(at(i, j), at(i + 1, j + 1), at(i, j + 1));
    }
}

/// Vertices on an edge used by one triangle only (a surface's boundary).
std::set<std::uint32_t> boundaryVertices(const ExportMesh& mesh) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> uses;
  for (std::size_t f = 0; f < mesh.faceCount(); ++f)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = mesh.faceVertices[3 * f + k], b = mesh.faceVertices[3 * f + (k + 1) % 3];
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  std::set<std::uint32_t> out;
  for (const auto& [edge, count] : uses)
    if (count == 1) out.insert(edge.first), out.insert(edge.second);
  return out;
}

/// (vertex position, edge) pairs with the position strictly inside the edge: brute force, an
/// independent check of what simplified() must not create.
std::size_t tJunctions(const ExportMesh& mesh, double tolerance) {
  std::size_t count = 0;
  for (std::size_t f = 0; f < mesh.faceCount(); ++f)
    for (int k = 0; k < 3; ++k) {
      const Vec3& a = mesh.positions[mesh.faceVertices[3 * f + k]];
      const Vec3& b = mesh.positions[mesh.faceVertices[3 * f + (k + 1) % 3]];
      const double length = (b - a).norm();
      for (const Vec3& p : mesh.positions) {
        const double t = (p - a).dot(b - a) / (length * length);
        if (t * length <= tolerance || (1 - t) * length <= tolerance) continue;
        if ((p - a - t * (b - a)).norm() <= tolerance) ++count;
      }
    }
  return count;
}

/// The colour the simplified mesh shows at p of surface `surface`, as simplified() defines it:
/// the containing triangle's linear display values interpolated, in 1/255 of white.
/// Independent of the implementation: every triangle of the surface is tried.
std::array<double, 3> shownAt(const SimplifiedMesh& s, std::uint32_t surface, const Vec3& p, const DisplayMapping& display) {
  double best = -1e300;
  std::array<double, 3> shown{};
  for (std::size_t f = 0; f < s.mesh.faceCount(); ++f) {
    if (s.triangleSurface[f] != surface) continue;
    const std::uint32_t* v = s.mesh.faceVertices.data() + 3 * f;
    const Vec3 &a = s.mesh.positions[v[0]], &b = s.mesh.positions[v[1]], &c = s.mesh.positions[v[2]];
    const Vec3 n = (b - a).cross(c - a);
    const double w[3] = {(b - p).cross(c - p).dot(n) / n.squaredNorm(), (c - p).cross(a - p).dot(n) / n.squaredNorm(),
                         (a - p).cross(b - p).dot(n) / n.squaredNorm()};
    const double margin = std::min({w[0], w[1], w[2]});
    if (margin <= best) continue;
    best = margin;
    std::array<double, 3> linear{0, 0, 0};
    for (int k = 0; k < 3; ++k) {
      const auto corner = display.toLinear(s.mesh.vertexRadiosity[v[k]]);
      for (int ch = 0; ch < 3; ++ch) linear[ch] += w[k] * corner[ch];
    }
    for (int ch = 0; ch < 3; ++ch) shown[ch] = 255 * linear[ch];
  }
  EXPECT_GT(best, -1e-9) << "a removed vertex lies outside every triangle of its surface";
  return shown;
}

/// Checks every invariant simplified() promises on `input`, with tolerance `tol`.
void expectSimplificationInvariants(const ExportMesh& input, const SimplifiedMesh& s, const SimplifyOptions& options) {
  // Every boundary vertex is kept (by source index), bit for bit.
  std::set<std::uint32_t> kept(s.sourceVertex.begin(), s.sourceVertex.end());
  for (std::uint32_t v : boundaryVertices(input)) EXPECT_TRUE(kept.count(v)) << "boundary vertex " << v << " removed";
  for (std::size_t v = 0; v < s.sourceVertex.size(); ++v) {
    EXPECT_EQ(s.mesh.positions[v], input.positions[s.sourceVertex[v]]);
    EXPECT_EQ(s.mesh.vertexRadiosity[v].r, input.vertexRadiosity[s.sourceVertex[v]].r);
  }
  // The colour at every removed vertex, interpolated on the result, within the tolerance.
  // Why this check: both meshes' Gouraud fields are piecewise linear and the simplified one
  // interpolates the kept vertices exactly, so it agrees with the original at every kept vertex
  // and the removed vertices are where the original carries information the result lost.
  std::vector<std::uint32_t> surfaceOf(input.positions.size());
  for (std::size_t f = 0; f < input.faceCount(); ++f)
    for (int k = 0; k < 3; ++k) surfaceOf[input.faceVertices[3 * f + k]] = s.inputTriangleSurface[f];
  for (std::uint32_t v = 0; v < input.positions.size(); ++v) {
    if (kept.count(v)) continue;
    const std::array<double, 3> shown = shownAt(s, surfaceOf[v], input.positions[v], options.display);
    const auto own = options.display.toLinear(input.vertexRadiosity[v]);
    for (int ch = 0; ch < 3; ++ch)
      // 1e-9 levels: rounding of the barycentric weights, far below any tolerance one gives.
      EXPECT_LE(std::abs(shown[ch] - 255 * own[ch]), options.tolerance + 1e-9) << "vertex " << v;
  }
  // Area kept (the surfaces are planar and boundaries locked) and no triangle flipped or
  // degenerate: each triangle's normal points the way its surface's input triangles do.
  auto area = [](const ExportMesh& m) {
    double a = 0;
    for (std::size_t f = 0; f < m.faceCount(); ++f) {
      const std::uint32_t* v = m.faceVertices.data() + 3 * f;
      a += 0.5 * (m.positions[v[1]] - m.positions[v[0]]).cross(m.positions[v[2]] - m.positions[v[0]]).norm();
    }
    return a;
  };
  EXPECT_NEAR(area(s.mesh), area(input), 1e-9 * area(input));
  std::map<std::uint32_t, Vec3> surfaceNormal;
  for (std::size_t f = 0; f < input.faceCount(); ++f) {
    const std::uint32_t* v = input.faceVertices.data() + 3 * f;
    surfaceNormal[s.inputTriangleSurface[f]] =
        (input.positions[v[1]] - input.positions[v[0]]).cross(input.positions[v[2]] - input.positions[v[0]]).normalized();
  }
  for (std::size_t f = 0; f < s.mesh.faceCount(); ++f) {
    const std::uint32_t* v = s.mesh.faceVertices.data() + 3 * f;
    const Vec3 n = (s.mesh.positions[v[1]] - s.mesh.positions[v[0]]).cross(s.mesh.positions[v[2]] - s.mesh.positions[v[0]]);
    EXPECT_GT(n.norm(), 0) << "degenerate triangle " << f;
    EXPECT_GT(n.normalized().dot(surfaceNormal[s.triangleSurface[f]]), 1 - 1e-9) << "triangle " << f << " flipped or tilted";
  }
}

TEST(Simplify, ALinearFieldOverAPlanarQuadGridCollapsesToItsBoundaryPolygon) {
  // B linear in (x, y), exposure so that exposure·B/π stays below the shoulder's knee: the
  // linear display value is then linear in position too, interpolation anywhere reproduces it
  // exactly, and every collapse of an interior vertex changes no colour (up to rounding). With
  // the 4n boundary vertices locked and all (n−1)² interior ones removed, a triangulated polygon
  // with b vertices and no interior one has b − 2 triangles (Euler): 4n − 2, down from 2n².
  constexpr int n = 8;
  ExportMesh grid;
  addGrid(
      grid, n, 1.0, [](double u, double v) { return Vec3(u, v, 0); },
      [](double u, double v) { return Rgb(0.2 + 0.5 * u + 0.3 * v, 0.1 + 0.4 * v, 0.3 + 0.2 * u); });
  SimplifyOptions options;
  options.display.exposure = 1.0;  // largest exposure·B/π = 1.0/π ≈ 0.32 < kShoulderKnee = 0.5
  options.tolerance = 0.01;
  SimplifyStats stats;
  const SimplifiedMesh s = simplified(grid, options, &stats);
  EXPECT_EQ(stats.trianglesBefore, 2u * n * n);
  EXPECT_EQ(stats.lockedVertices, 4u * n);
  EXPECT_EQ(s.mesh.positions.size(), 4u * n) << "every interior vertex removed, every boundary one kept";
  EXPECT_EQ(s.mesh.faceCount(), 4u * n - 2);
  EXPECT_LT(stats.largestColourChange, 1e-6);
  expectSimplificationInvariants(grid, s, options);
}

TEST(Simplify, ACurvedFieldKeepsEveryRemovedVertexWithinTheToleranceAndSimplifiesLessForLess) {
  // A bright spot: display values up to the shoulder, where the tone curve is nonlinear.
  // nonlinear. Smaller tolerance, more triangles kept (monotone in the tolerance for this field).
  ExportMesh grid;
  addGrid(
      grid, 16, 2.0, [](double u, double v) { return Vec3(u, 0, v); },  // the y = 0 plane, normal −y
      [](double u, double v) {
        const double r2 = (u - 0.7) * (u - 0.7) + (v - 1.1) * (v - 1.1);
        return Rgb(0.5 + 4 * std::exp(-4 * r2), 0.4 + 3 * std::exp(-4 * r2), 0.3);
      });
  std::size_t previous = 0;
  for (double tol : {8.0, 2.0, 0.5}) {
    SimplifyOptions options;
    options.display.exposure = 1.5;
    options.tolerance = tol;
    const SimplifiedMesh s = simplified(grid, options);
    expectSimplificationInvariants(grid, s, options);
    EXPECT_LT(s.mesh.faceCount(), grid.faceCount()) << "tolerance " << tol;
    EXPECT_GE(s.mesh.faceCount(), previous) << "tolerance " << tol;
    previous = s.mesh.faceCount();
  }
}

TEST(Simplify, SurfacesMeetingAtACreaseKeepTheirSharedPointsAndGetNoTJunction) {
  // A floor (z = 0, 6 × 6 quads) and a wall (y = 0, 4 × 4) meeting along x ∈ [0, 1], with
  // different split points there, made conforming as radmesh's export is (conformed, then
  // triangulated), plus a floating box corner on the floor, which a new edge must not run
  // through. Colours differ per side (no vertex shared across the crease).
  ExportMesh polygons;
  auto quadGrid = [&](int n, auto place, auto field) {
    const auto first = static_cast<std::uint32_t>(polygons.positions.size());
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        polygons.positions.push_back(place(double(i) / n, double(j) / n));
        polygons.vertexRadiosity.push_back(field(double(i) / n, double(j) / n));
      }
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const auto at = [&](int a, int b) { return first + static_cast<std::uint32_t>(b * (n + 1) + a); };
        polygons.faceVertices.insert(polygons.faceVertices.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
        polygons.faceStart.push_back(static_cast<std::uint32_t>(polygons.faceVertices.size()));
        polygons.faceRadiosity.push_back(polygons.vertexRadiosity[at(i, j)]);
      }
  };
  quadGrid(
      6, [](double u, double v) { return Vec3(u, v, 0); }, [](double u, double v) { return Rgb(0.5 + u * v, 0.5, 0.4); });
  quadGrid(
      4, [](double u, double v) { return Vec3(u, 0, v); }, [](double u, double v) { return Rgb(0.3, 0.2 + u * u * v, 0.6); });
  // A corner of something standing on the floor: a lone triangle above it, one corner on the
  // floor's interior (not on any floor edge).
  for (const Vec3& p : {Vec3(0.41, 0.43, 0), Vec3(0.45, 0.43, 0.2), Vec3(0.41, 0.47, 0.2)}) {
    polygons.positions.push_back(p);
    polygons.vertexRadiosity.push_back(Rgb(0.1, 0.1, 0.1));
  }
  const auto n = static_cast<std::uint32_t>(polygons.positions.size());
  polygons.faceVertices.insert(polygons.faceVertices.end(), {n - 3, n - 2, n - 1});
  polygons.faceStart.push_back(static_cast<std::uint32_t>(polygons.faceVertices.size()));
  polygons.faceRadiosity.push_back(Rgb(0.1, 0.1, 0.1));

  const ExportMesh triangles = triangulated(conformed(polygons));
  const double tolerance = 1e-6 * std::sqrt(3.0);  // the CLI counter's 1e-6 of the diagonal
  ASSERT_EQ(tJunctions(triangles, tolerance), 0u);
  SimplifyOptions options;
  options.tolerance = 4;
  options.display.exposure = 2;
  const SimplifiedMesh s = simplified(triangles, options);
  EXPECT_LT(s.mesh.faceCount(), triangles.faceCount() / 2);
  EXPECT_EQ(tJunctions(s.mesh, tolerance), 0u);
  expectSimplificationInvariants(triangles, s, options);
}

TEST(Simplify, NoNewEdgeRunsThroughAnotherSurfacesVertex) {
  // A 2 × 2 quad floor with one interior vertex and a linear field, so that every collapse of
  // it is free colour-wise; every edge a collapse would create (ring vertex w to a ring vertex
  // u not joined to it) gets another surface's vertex 30 % along it, where a thin triangle
  // stands on the floor, strictly inside a floor triangle (no T-junction in the input). Every
  // collapse would put that vertex inside a floor edge, a T-junction, so the floor must stay
  // as it is: 8 triangles, against 4n − 2 = 6 without the foreign vertices.
  ExportMesh mesh;
  addGrid(
      mesh, 2, 1.0, [](double u, double v) { return Vec3(u, v, 0); },
      [](double u, double v) { return Rgb(0.2 + 0.3 * u, 0.2 + 0.3 * v, 0.2); });
  const ExportMesh floorOnly = mesh;
  std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
  std::set<std::uint32_t> ring;
  for (std::size_t f = 0; f < mesh.faceCount(); ++f)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = mesh.faceVertices[3 * f + k], b = mesh.faceVertices[3 * f + (k + 1) % 3];
      edges.insert({std::min(a, b), std::max(a, b)});
      if (a == 4) ring.insert(b);  // vertex 4 is the centre of the 3 × 3 grid
    }
  std::vector<Vec3> foreign;
  for (std::uint32_t w : ring)
    for (std::uint32_t u : ring) {
      if (u == w || edges.count({std::min(u, w), std::max(u, w)})) continue;
      const Vec3 p = mesh.positions[w] + 0.3 * (mesh.positions[u] - mesh.positions[w]);
      bool onInputEdge = false;  // e.g. along the grid's diagonal through the centre: skip it
      for (const auto& [a, b] : edges) {
        const Vec3 &pa = mesh.positions[a], &pb = mesh.positions[b];
        const double t = (p - pa).dot(pb - pa) / (pb - pa).squaredNorm();
        if (t > 0 && t < 1 && (p - pa - t * (pb - pa)).norm() < 1e-9) onInputEdge = true;
      }
      if (!onInputEdge) foreign.push_back(p);
    }
  ASSERT_GE(foreign.size(), 6u);
  for (const Vec3& p : foreign) {
    const auto first = static_cast<std::uint32_t>(mesh.positions.size());
    for (const Vec3& q : {p, Vec3(p + Vec3(0.01, 0, 0.1)), Vec3(p + Vec3(0, 0.01, 0.1))}) {
      mesh.positions.push_back(q);
      mesh.vertexRadiosity.push_back(Rgb(0.1, 0.1, 0.1));
    }
    mesh.faceVertices.insert(mesh.faceVertices.end(), {first, first + 1, first + 2});
    mesh.faceStart.push_back(static_cast<std::uint32_t>(mesh.faceVertices.size()));
    mesh.faceRadiosity.push_back(Rgb(0.1, 0.1, 0.1));
  }
  const double tolerance = 1e-6;
  ASSERT_EQ(tJunctions(mesh, tolerance), 0u);
  SimplifyOptions options;
  options.tolerance = 1;
  EXPECT_EQ(simplified(floorOnly, options).mesh.faceCount(), 6u) << "alone, the floor collapses to its boundary";
  const SimplifiedMesh s = simplified(mesh, options);
  EXPECT_EQ(tJunctions(s.mesh, tolerance), 0u);
  EXPECT_EQ(s.mesh.faceCount(), 8u + foreign.size());
  expectSimplificationInvariants(mesh, s, options);
}

TEST(Simplify, RefusesWhatItCannotDo) {
  ExportMesh quad;
  quad.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)};
  quad.vertexRadiosity.assign(4, Rgb(1, 1, 1));
  quad.faceVertices = {0, 1, 2, 3};
  quad.faceStart = {0, 4};
  quad.faceRadiosity = {Rgb(1, 1, 1)};
  EXPECT_THROW(simplified(quad, {}), std::invalid_argument) << "a quad";
  ExportMesh triangles = triangulated(quad);
  SimplifyOptions zero;
  zero.tolerance = 0;
  EXPECT_THROW(simplified(triangles, zero), std::invalid_argument);
  triangles.lightmapUv.assign(triangles.positions.size(), Vec2(0, 0));
  EXPECT_THROW(simplified(triangles, {}), std::invalid_argument) << "lightmap UVs";
  triangles.lightmapUv.clear();
  EXPECT_NO_THROW(simplified(triangles, {}));
}

}  // namespace
}  // namespace radmesh
