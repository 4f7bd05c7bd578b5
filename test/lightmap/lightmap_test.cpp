// Tests of buildLightmap, writeExr and writeObjWithLightmap: layout (no overlap, gutters), baked
// values against closed forms, seams, dilation, UVs; files read back by OpenEXR's own reader and
// an OBJ/MTL parser written here.
#include "lightmap/lightmap.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfRgbaFile.h>
#include <OpenEXR/ImfStringAttribute.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "io/exr_writer.h"
#include "io/writers.h"
#include "scene/obj_reader.h"
#include "surface/triangulate.h"

namespace radmesh {
namespace {

namespace fs = std::filesystem;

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

/// Floor of two unit quads sharing an edge (x = 1), a triangle sharing an edge with the second
/// quad, a wall quad with its own vertices, a skewed (non-parallelogram) quad, and five loose
/// triangles of assorted sizes and shapes (so some are paired in one cell).
Scene makeMixedScene() {
  Scene s;
  s.name = "mixed";
  s.materials.push_back({"white", Rgb::grey(0.5), Rgb{}});
  s.positions = {{0, 0, 0},    {1, 0, 0}, {2, 0, 0}, {0, 0, -1}, {1, 0, -1}, {2, 0, -1},
                 {3, 0, -0.5}, {0, 0, 0}, {2, 0, 0}, {2, 1, 0},  {0, 1, 0}};
  s.patches.push_back(makePatch(s, {0, 1, 4, 3}));
  s.patches.push_back(makePatch(s, {1, 2, 5, 4}));
  s.patches.push_back(makePatch(s, {2, 6, 5}));
  s.patches.push_back(makePatch(s, {7, 10, 9, 8}));
  const auto add = [&s](std::initializer_list<Vec3> corners) {
    std::vector<std::uint32_t> ids;
    for (const Vec3& c : corners) {
      ids.push_back(static_cast<std::uint32_t>(s.positions.size()));
      s.positions.push_back(c);
    }
    Patch p;
    if (ids.size() == 3)
      p = makePatch(s, {ids[0], ids[1], ids[2]});
    else
      p = makePatch(s, {ids[0], ids[1], ids[2], ids[3]});
    s.patches.push_back(p);
  };
  add({{0, 3, 0}, {1.5, 3, 0}, {1.2, 4, 0}, {0.1, 3.7, 0}});  // skewed quad: bilinear, not affine
  add({{5, 0, 0}, {6, 0, 0}, {5, 1, 0}});
  add({{7, 0, 0}, {8.2, 0, 0}, {7.3, 0.9, 0}});
  add({{5, 2, 0}, {5.5, 2, 0}, {5.2, 2.1, 0}});  // thin sliver
  add({{7, 2, 0}, {7.1, 2, 0}, {7, 2.1, 0}});    // tiny
  add({{5, 4, 1}, {6.5, 4, 0}, {5, 5.5, 0.5}});  // tilted
  return s;
}

/// Splits element e's subtree down to `depth` more levels.
void splitTo(RadiosityMesh& mesh, ElementId e, int levels) {
  if (levels == 0) return;
  const ElementId first = mesh.split(e);
  for (int k = 0; k < 4; ++k) splitTo(mesh, first + static_cast<ElementId>(k), levels - 1);
}

/// Stores f(leaf centroid) on every leaf.
void storeField(RadiosityMesh& mesh, const std::function<Rgb(const Vec3&)>& f) {
  std::vector<Rgb> b(mesh.elementCount());
  for (ElementId e : mesh.leaves()) b[e] = f(mesh.centroid(e));
  mesh.storeRadiosity(b);
}

/// A mixed scene with uneven refinement (T-vertices where patch 0 is finer than patch 1).
struct Refined {
  Scene scene = makeMixedScene();
  RadiosityMesh mesh{scene};
  Refined() {
    splitTo(mesh, 0, 3);
    splitTo(mesh, 1, 1);
    splitTo(mesh, 2, 2);
    splitTo(mesh, 4, 2);
    splitTo(mesh, 8, 1);
  }
};

Rgb smoothField(const Vec3& p) { return {1.0 + p.x(), 0.5 + 0.25 * p.z() * p.z(), 2.0 + std::sin(p.x() + p.y())}; }

std::size_t at(const Lightmap& lm, int x, int y) { return static_cast<std::size_t>(y) * lm.width + x; }
Rgb texel(const Lightmap& lm, std::size_t i) { return {lm.texels[3 * i], lm.texels[3 * i + 1], lm.texels[3 * i + 2]}; }

/// Independent point-in-chart test from the chart's corners in texel space (quads: the
/// axis-aligned rectangle; triangles: origin, origin+u, origin+v).
bool insideShape(const LightmapChart& c, const Vec2& q, double tolerance) {
  const Vec2 a = c.origin, b = c.origin + c.uAxis, d = c.origin + c.vAxis;
  if (c.shape == ChartShape::kQuad) {
    const double x0 = std::min(a.x(), b.x()), x1 = std::max(a.x(), b.x());
    const double y0 = std::min(a.y(), d.y()), y1 = std::max(a.y(), d.y());
    return q.x() >= x0 - tolerance && q.x() <= x1 + tolerance && q.y() >= y0 - tolerance && q.y() <= y1 + tolerance;
  }
  auto cross = [](const Vec2& u, const Vec2& v) { return u.x() * v.y() - u.y() * v.x(); };
  const double area = cross(b - a, d - a);
  // Signed distances to the three edges, each scaled to texels.
  const std::array<std::pair<Vec2, Vec2>, 3> edges{{{a, b}, {b, d}, {d, a}}};
  for (const auto& [p, r] : edges)
    if (cross(r - p, q - p) * (area > 0 ? 1 : -1) / (r - p).norm() < -tolerance) return false;
  return true;
}

// ---------------------------------------------------------------------------------------------

TEST(Lightmap, ChartsDoNotOverlapAndKeepAGutterOfPaddingTexels) {
  Refined r;
  storeField(r.mesh, smoothField);
  LightmapOptions options;
  options.texelSize = 0.05;
  const Lightmap lm = buildLightmap(r.mesh, options);
  ASSERT_EQ(lm.charts.size(), r.scene.patches.size());
  // Rasterise every chart's shape independently at texel centres: no texel in two charts.
  std::vector<int> claimed(static_cast<std::size_t>(lm.width) * lm.height, -1);
  for (std::size_t c = 0; c < lm.charts.size(); ++c) {
    const LightmapChart& chart = lm.charts[c];
    EXPECT_EQ(chart.patch, c);
    EXPECT_GE(chart.x0, 0);
    EXPECT_GE(chart.y0, 0);
    EXPECT_LE(chart.x1, lm.width);
    EXPECT_LE(chart.y1, lm.height);
    int inside = 0;
    for (int y = 0; y < lm.height; ++y)
      for (int x = 0; x < lm.width; ++x) {
        if (!insideShape(chart, Vec2(x + 0.5, y + 0.5), 1e-9)) continue;
        ++inside;
        EXPECT_EQ(claimed[at(lm, x, y)], -1)
            << "texel " << x << "," << y << " in charts " << claimed[at(lm, x, y)] << " and " << c;
        claimed[at(lm, x, y)] = static_cast<int>(c);
        EXPECT_EQ(lm.kind[at(lm, x, y)], TexelKind::kChart);
        EXPECT_EQ(lm.owner[at(lm, x, y)], static_cast<int>(c));
      }
    EXPECT_GT(inside, 0) << "chart " << c << " has no texel";
  }
  // Every chart texel's neighbourhood of radius `padding` (Chebyshev) holds no texel of
  // another chart and no unused texel: the gutter is at least `padding` wide all round.
  std::size_t chartTexels = 0;
  for (int y = 0; y < lm.height; ++y)
    for (int x = 0; x < lm.width; ++x) {
      const int c = claimed[at(lm, x, y)];
      if (c < 0) {
        EXPECT_NE(lm.kind[at(lm, x, y)], TexelKind::kChart);
        continue;
      }
      ++chartTexels;
      for (int dy = -lm.padding; dy <= lm.padding; ++dy)
        for (int dx = -lm.padding; dx <= lm.padding; ++dx) {
          const int nx = x + dx, ny = y + dy;
          ASSERT_TRUE(nx >= 0 && ny >= 0 && nx < lm.width && ny < lm.height) << "gutter leaves the atlas";
          EXPECT_EQ(lm.owner[at(lm, nx, ny)], c) << "texel " << nx << "," << ny << " near chart " << c;
          EXPECT_NE(lm.kind[at(lm, nx, ny)], TexelKind::kUnused);
        }
    }
  EXPECT_EQ(chartTexels, lm.chartTexels);
  EXPECT_EQ(lm.padding, 2);
}

TEST(Lightmap, TexelDensityIsAtLeastTheRequestedOne) {
  Refined r;
  storeField(r.mesh, smoothField);
  LightmapOptions options;
  options.texelSize = 0.05;
  const Lightmap lm = buildLightmap(r.mesh, options);
  // Along each chart axis, a step of one texel moves at most texelSize in the world (the
  // legs are rounded up to whole texels). For bilinear quads the step varies over the patch;
  // check it at the chart's corners and edge midpoints along both axes.
  for (const LightmapChart& chart : lm.charts) {
    const double du = 1.0 / std::abs(chart.uAxis.x()), dv = 1.0 / std::abs(chart.vAxis.y());
    for (double s : {0.0, 0.5, 1.0})
      for (double t : {0.0, 0.5, 1.0}) {
        if (chart.shape == ChartShape::kTriangle && s + t > 1) continue;
        const Vec3 p = chartPoint(r.mesh, chart, Vec2(s, t));
        if (s + du <= 1 + 1e-12) {
          EXPECT_LE((chartPoint(r.mesh, chart, Vec2(s + du, t)) - p).norm(), options.texelSize * (1 + 1e-9));
        }
        if (t + dv <= 1 + 1e-12) {
          EXPECT_LE((chartPoint(r.mesh, chart, Vec2(s, t + dv)) - p).norm(), options.texelSize * (1 + 1e-9));
        }
      }
  }
}

TEST(Lightmap, ConstantRadiosityBakesExactlyAndSurvivesHalfFloat) {
  Refined r;
  const Rgb constant{0.731, 12.5, 0.0421};
  storeField(r.mesh, [&](const Vec3&) { return constant; });
  LightmapOptions options;
  options.texelSize = 0.04;
  const Lightmap lm = buildLightmap(r.mesh, options);
  // In memory: a convex blend of equal values, rounded to float: relative error <= 2^-24
  // (plus a few double roundings, ~1e-16); allow 2^-23.
  const double floatTolerance = std::ldexp(1.0, -23);
  for (std::size_t i = 0; i < lm.kind.size(); ++i) {
    if (lm.kind[i] == TexelKind::kUnused) continue;
    const Rgb b = texel(lm, i);
    EXPECT_NEAR(b.r, constant.r, constant.r * floatTolerance);
    EXPECT_NEAR(b.g, constant.g, constant.g * floatTolerance);
    EXPECT_NEAR(b.b, constant.b, constant.b * floatTolerance);
  }
  // Through the file: half has an 11-bit significand (10 stored + 1 implicit), so round to
  // nearest is within half a unit in the last place: relative 2^-11 for normal values
  // (all three are far above half's smallest normal 6.1e-5).
  const fs::path dir = fs::temp_directory_path() / ("radmesh-lightmap-" + std::to_string(::getpid()) + "-constant");
  fs::create_directories(dir);
  const fs::path path = dir / "constant.exr";
  writeExr(path, lm.width, lm.height, lm.texels);
  Imf::RgbaInputFile in(path.string().c_str());
  const Imath::Box2i dw = in.dataWindow();
  ASSERT_EQ(dw.max.x - dw.min.x + 1, lm.width);
  ASSERT_EQ(dw.max.y - dw.min.y + 1, lm.height);
  std::vector<Imf::Rgba> pixels(static_cast<std::size_t>(lm.width) * lm.height);
  in.setFrameBuffer(pixels.data() - dw.min.x - static_cast<std::ptrdiff_t>(dw.min.y) * lm.width, 1, lm.width);
  in.readPixels(dw.min.y, dw.max.y);
  const double halfTolerance = std::ldexp(1.0, -11);
  for (std::size_t i = 0; i < lm.kind.size(); ++i) {
    if (lm.kind[i] == TexelKind::kUnused) continue;
    EXPECT_NEAR(float(pixels[i].r), constant.r, constant.r * halfTolerance);
    EXPECT_NEAR(float(pixels[i].g), constant.g, constant.g * halfTolerance);
    EXPECT_NEAR(float(pixels[i].b), constant.b, constant.b * halfTolerance);
  }
  fs::remove_all(dir);
}

TEST(Lightmap, LinearFieldIsReproducedAwayFromPatchBoundaries) {
  // One unit square refined uniformly to 8×8 leaves, B = 1 + 2x + 3y at each leaf centroid.
  // An interior vertex averages its four equal-area faces, whose centroids average to the
  // vertex: its value is exactly linear. A fan centre is the mean of its corners, again
  // linear for a square. So inside every leaf that does not touch the patch boundary the
  // Gouraud field IS 1 + 2x + 3y, and the bake must reproduce it to float precision.
  Scene s;
  s.materials.push_back({"white", Rgb::grey(0.5), Rgb{}});
  s.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  s.patches.push_back(makePatch(s, {0, 1, 2, 3}));
  RadiosityMesh mesh(s);
  splitTo(mesh, 0, 3);
  const auto field = [](const Vec3& p) { return 1 + 2 * p.x() + 3 * p.y(); };
  storeField(mesh, [&](const Vec3& p) { return Rgb::grey(field(p)); });
  LightmapOptions options;
  options.texelSize = 1.0 / 64;
  const Lightmap lm = buildLightmap(mesh, options);
  const LightmapChart& chart = lm.charts[0];
  int checked = 0;
  for (int y = 0; y < lm.height; ++y)
    for (int x = 0; x < lm.width; ++x) {
      const std::size_t i = at(lm, x, y);
      if (lm.kind[i] != TexelKind::kChart) continue;
      // World point of the texel centre from the chart frame (origin + s·u + t·v).
      const Vec2 q(x + 0.5, y + 0.5);
      const double sp = (q.x() - chart.origin.x()) / chart.uAxis.x(), tp = (q.y() - chart.origin.y()) / chart.vAxis.y();
      const Vec3 p = chartPoint(mesh, chart, Vec2(sp, tp));
      if (p.x() < 0.125 || p.x() > 0.875 || p.y() < 0.125 || p.y() > 0.875) continue;
      // Float rounding of a value <= 6: 6·2^-24 < 1e-6.
      EXPECT_NEAR(lm.texels[3 * i], field(p), 1e-6) << "at " << p.transpose();
      ++checked;
    }
  EXPECT_EQ(checked, 48 * 48);
}

TEST(Lightmap, TexelsOnBothSidesOfASharedEdgeAgree) {
  // Patches 0 and 1 share the edge x = 1 (0 <= -z <= 1) on one surface, so they share its
  // vertices and the interpolated field is continuous across it; patch 0 is refined three
  // levels, patch 1 one level, so the edge carries T-vertices. Texels next to the edge sit
  // half a texel inside each chart. Bound: the field is piecewise linear, so two points differ
  // by at most |grad B|max · distance, where |grad B|max is the steepest triangle of the
  // exported mesh near the edge (computed here from its vertex radiosity), and the distance
  // between paired texel points is at most one texel across the edge plus half a texel's
  // offset along it (the charts' texel rows need not line up): sqrt(1 + 0.25) texels.
  Refined r;
  storeField(r.mesh, smoothField);
  LightmapOptions options;
  options.texelSize = 1.0 / 32;
  const Lightmap lm = buildLightmap(r.mesh, options);
  double steepest = 0;
  const ExportMesh& m = lm.mesh;
  for (std::size_t f = 0; f < m.faceCount(); ++f) {
    const std::uint32_t* v = m.faceVertices.data() + m.faceStart[f];
    const Vec3 a = m.positions[v[0]], b = m.positions[v[1]], c = m.positions[v[2]];
    if (std::abs(a.x() - 1) > 0.3) continue;  // only triangles near the edge x = 1
    // Gradient of the linear interpolant of each channel on the triangle.
    const Vec3 e1 = b - a, e2 = c - a, n = e1.cross(e2);
    for (int ch = 0; ch < 3; ++ch) {
      auto val = [&](std::uint32_t i) {
        const Rgb& x = m.vertexRadiosity[i];
        return ch == 0 ? x.r : ch == 1 ? x.g : x.b;
      };
      const double d1 = val(v[1]) - val(v[0]), d2 = val(v[2]) - val(v[0]);
      const Vec3 g = (d1 * e2.cross(n) - d2 * e1.cross(n)) / n.squaredNorm();
      steepest = std::max(steepest, g.norm());
    }
  }
  ASSERT_GT(steepest, 0);
  const double bound = steepest * options.texelSize * std::sqrt(1.25) + 1e-6;  // + float rounding
  // Texel centres of each chart within half a texel (+ rounding) of the shared edge.
  auto edgeTexels = [&](int c) {
    std::vector<std::pair<Vec3, Rgb>> out;
    const LightmapChart& chart = lm.charts[c];
    for (int y = chart.y0; y < chart.y1; ++y)
      for (int x = chart.x0; x < chart.x1; ++x) {
        const std::size_t i = at(lm, x, y);
        if (lm.kind[i] != TexelKind::kChart || lm.owner[i] != c) continue;
        const Vec2 q(x + 0.5, y + 0.5);
        const Vec3 p = chartPoint(
            r.mesh, chart, Vec2((q.x() - chart.origin.x()) / chart.uAxis.x(), (q.y() - chart.origin.y()) / chart.vAxis.y()));
        if (std::abs(p.x() - 1) <= 0.5 * options.texelSize + 1e-9) out.emplace_back(p, texel(lm, i));
      }
    return out;
  };
  const auto left = edgeTexels(0), right = edgeTexels(1);
  ASSERT_EQ(left.size(), 32u);
  ASSERT_EQ(right.size(), 32u);
  for (const auto& [p, b] : left) {
    const auto nearest = std::min_element(
        right.begin(), right.end(), [&](const auto& u, const auto& w) { return (u.first - p).norm() < (w.first - p).norm(); });
    EXPECT_LE((nearest->first - p).norm(), options.texelSize * std::sqrt(1.25) + 1e-9);
    EXPECT_NEAR(b.r, nearest->second.r, bound);
    EXPECT_NEAR(b.g, nearest->second.g, bound);
    EXPECT_NEAR(b.b, nearest->second.b, bound);
  }
}

TEST(Lightmap, ChartTexelsAreFiniteAndNonNegativeAndGuttersCopyTheirChart) {
  Refined r;
  // Non-negative field with sharp jumps between leaves (a worst case for the blend).
  storeField(r.mesh, [](const Vec3& p) {
    const double v = std::fmod(std::abs(13.7 * p.x() + 7.3 * p.y() + 3.1 * p.z()), 1.0);
    return Rgb{v, 1 - v, v * v};
  });
  LightmapOptions options;
  options.texelSize = 0.05;
  const Lightmap lm = buildLightmap(r.mesh, options);
  std::vector<std::set<std::array<float, 3>>> chartValues(lm.charts.size());
  for (std::size_t i = 0; i < lm.kind.size(); ++i) {
    if (lm.kind[i] != TexelKind::kChart) continue;
    for (int ch = 0; ch < 3; ++ch) {
      EXPECT_TRUE(std::isfinite(lm.texels[3 * i + ch]));
      EXPECT_GE(lm.texels[3 * i + ch], 0.0f);
    }
    chartValues[lm.owner[i]].insert({lm.texels[3 * i], lm.texels[3 * i + 1], lm.texels[3 * i + 2]});
  }
  // Every gutter texel is a copy of a chart texel of its own chart, and (with padding 2) of
  // one within 2 texels when it lies within 2 texels of the chart. Unused texels are black.
  std::size_t gutters = 0;
  for (int y = 0; y < lm.height; ++y)
    for (int x = 0; x < lm.width; ++x) {
      const std::size_t i = at(lm, x, y);
      if (lm.kind[i] == TexelKind::kUnused) {
        EXPECT_EQ(texel(lm, i), Rgb{});
        continue;
      }
      if (lm.kind[i] != TexelKind::kGutter) continue;
      ++gutters;
      const int c = lm.owner[i];
      const std::array<float, 3> value{lm.texels[3 * i], lm.texels[3 * i + 1], lm.texels[3 * i + 2]};
      EXPECT_TRUE(chartValues[c].count(value)) << "gutter texel " << x << "," << y << " is no chart texel's copy";
      bool nearChart = false, nearCopy = false;
      for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= lm.width || ny >= lm.height) continue;
          const std::size_t j = at(lm, nx, ny);
          if (lm.kind[j] != TexelKind::kChart || lm.owner[j] != c) continue;
          nearChart = true;
          nearCopy |= std::array<float, 3>{lm.texels[3 * j], lm.texels[3 * j + 1], lm.texels[3 * j + 2]} == value;
        }
      if (nearChart) {
        EXPECT_TRUE(nearCopy) << "gutter texel " << x << "," << y << " copies a far texel";
      }
    }
  EXPECT_EQ(gutters, lm.gutterTexels);
  EXPECT_GT(gutters, 0u);
}

TEST(Lightmap, UvsAreInTheUnitSquareInsideTheirChartAndMapBackToTheVertex) {
  Refined r;
  storeField(r.mesh, smoothField);
  LightmapOptions options;
  options.texelSize = 0.05;
  const Lightmap lm = buildLightmap(r.mesh, options);
  const ExportMesh& m = lm.mesh;
  ASSERT_EQ(m.lightmapUv.size(), m.positions.size());
  ASSERT_EQ(lm.faceChart.size(), m.faceCount());
  // Area is kept: the mesh covers every patch once.
  std::vector<double> area(lm.charts.size(), 0.0);
  for (std::size_t f = 0; f < m.faceCount(); ++f) {
    ASSERT_EQ(m.faceStart[f + 1] - m.faceStart[f], 3u);
    const std::uint32_t* v = m.faceVertices.data() + m.faceStart[f];
    const LightmapChart& chart = lm.charts[lm.faceChart[f]];
    area[lm.faceChart[f]] += 0.5 * (m.positions[v[1]] - m.positions[v[0]]).cross(m.positions[v[2]] - m.positions[v[0]]).norm();
    for (int k = 0; k < 3; ++k) {
      const Vec2& uv = m.lightmapUv[v[k]];
      EXPECT_TRUE(uv.x() >= 0 && uv.x() <= 1 && uv.y() >= 0 && uv.y() <= 1);
      const Vec2 q(uv.x() * lm.width, uv.y() * lm.height);
      EXPECT_TRUE(insideShape(chart, q, 1e-6)) << "face " << f << " uv outside chart " << lm.faceChart[f];
      // Chart parameters from the texel-space point, then the world point: back at the vertex.
      const Vec2 st((q.x() - chart.origin.x()) / chart.uAxis.x(), (q.y() - chart.origin.y()) / chart.vAxis.y());
      EXPECT_LT((chartPoint(r.mesh, chart, st) - m.positions[v[k]]).norm(), 1e-9);
    }
  }
  for (std::size_t c = 0; c < lm.charts.size(); ++c) EXPECT_NEAR(area[c], r.scene.patches[c].area, 1e-9 * (1 + area[c]));
  // Vertices are per chart: no vertex index is used by faces of two charts.
  std::vector<int> vertexChart(m.positions.size(), -1);
  for (std::size_t f = 0; f < m.faceCount(); ++f)
    for (std::uint32_t i = m.faceStart[f]; i < m.faceStart[f + 1]; ++i) {
      int& c = vertexChart[m.faceVertices[i]];
      if (c < 0) c = static_cast<int>(lm.faceChart[f]);
      EXPECT_EQ(c, static_cast<int>(lm.faceChart[f]));
    }
}

TEST(Lightmap, AutomaticTexelSizeAimsAtTheTargetAndIsThreadIndependent) {
  const Scene scene = readObj(fs::path(RADMESH_DATA_DIR) / "scenes" / "cornell_box.obj");
  RadiosityMesh mesh(scene);
  for (std::uint32_t p = 0; p < mesh.patchCount(); ++p) splitTo(mesh, p, 2);
  storeField(mesh, smoothField);
  LightmapOptions options;  // automatic, target 1024
  options.threads = 1;
  const auto t0 = std::chrono::steady_clock::now();
  const Lightmap one = buildLightmap(mesh, options);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const int side = std::max(one.width, one.height);
  EXPECT_LE(side, 1024);
  // The texel size grows in steps of at most ~max(1%, overshoot) from below, so the atlas
  // lands close to the target; 0.8 leaves room for the shelf packer's coarse steps.
  EXPECT_GE(side, 0.8 * 1024);
  RecordProperty("bake_seconds_1_thread", std::to_string(seconds));
  std::printf("cornell box %dx%d atlas, texel %g, %zu chart texels: %.3f s on 1 thread\n", one.width, one.height, one.texelSize,
              one.chartTexels, seconds);
  options.threads = 2;
  const Lightmap two = buildLightmap(mesh, options);
  EXPECT_EQ(one.texels, two.texels);
  EXPECT_EQ(one.mesh.lightmapUv, two.mesh.lightmapUv);
}

TEST(Lightmap, RefusesBadOptionsWithAMessage) {
  Refined r;
  storeField(r.mesh, smoothField);
  LightmapOptions options;
  options.texelSize = -1;
  EXPECT_THROW(buildLightmap(r.mesh, options), InputError);
  options.texelSize = 1e-6;  // a unit edge would need 10^6 texels
  try {
    buildLightmap(r.mesh, options);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--texel-size"), std::string::npos) << e.what();
  }
  options.texelSize = 0.05;
  options.padding = 0;
  EXPECT_THROW(buildLightmap(r.mesh, options), InputError);
}

// ---------------------------------------------------------------------------------------------
// Files.

struct Scratch {
  fs::path path;
  Scratch() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path = fs::temp_directory_path() / ("radmesh-lightmap-" + std::to_string(::getpid()) + "-" + info->name());
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~Scratch() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
};

TEST(LightmapFiles, ExrIsHalfRgbZipAndReadsBackTexelForTexel) {
  Refined r;
  storeField(r.mesh, smoothField);
  LightmapOptions options;
  options.texelSize = 0.05;
  const Lightmap lm = buildLightmap(r.mesh, options);
  Scratch dir;
  const fs::path path = dir.path / "atlas.exr";
  writeExr(path, lm.width, lm.height, lm.texels);
  // Only the file itself: the temporary was renamed.
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir.path)) names.push_back(e.path().filename().string());
  EXPECT_EQ(names, std::vector<std::string>{"atlas.exr"});

  Imf::RgbaInputFile in(path.string().c_str());
  EXPECT_EQ(in.compression(), Imf::ZIP_COMPRESSION);  // lossless
  EXPECT_EQ(in.channels(), Imf::WRITE_RGB);
  const Imf::ChannelList& channels = in.header().channels();
  int count = 0;
  for (auto it = channels.begin(); it != channels.end(); ++it, ++count) EXPECT_EQ(it.channel().type, Imf::HALF) << it.name();
  EXPECT_EQ(count, 3);
  const Imath::Box2i dw = in.dataWindow();
  ASSERT_EQ(dw.max.x - dw.min.x + 1, lm.width);
  ASSERT_EQ(dw.max.y - dw.min.y + 1, lm.height);
  std::vector<Imf::Rgba> pixels(static_cast<std::size_t>(lm.width) * lm.height);
  in.setFrameBuffer(pixels.data() - dw.min.x - static_cast<std::ptrdiff_t>(dw.min.y) * lm.width, 1, lm.width);
  in.readPixels(dw.min.y, dw.max.y);
  // Lossless: each value is exactly the half nearest the float written.
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    ASSERT_EQ(pixels[i].r.bits(), half(lm.texels[3 * i]).bits()) << i;
    ASSERT_EQ(pixels[i].g.bits(), half(lm.texels[3 * i + 1]).bits()) << i;
    ASSERT_EQ(pixels[i].b.bits(), half(lm.texels[3 * i + 2]).bits()) << i;
  }
}

TEST(LightmapFiles, ExrClampsOutOfRangeAndRefusesWrongSizes) {
  Scratch dir;
  const fs::path path = dir.path / "range.exr";
  const std::vector<float> rgb{1e6f, std::nanf(""), 0.5f, -1e9f, 1.0f, 2.0f};
  writeExr(path, 2, 1, rgb);
  Imf::RgbaInputFile in(path.string().c_str());
  std::vector<Imf::Rgba> pixels(2);
  in.setFrameBuffer(pixels.data(), 1, 2);
  in.readPixels(0, 0);
  EXPECT_EQ(float(pixels[0].r), 65504.0f);
  EXPECT_EQ(float(pixels[0].g), 0.0f);
  EXPECT_EQ(float(pixels[1].r), -65504.0f);
  EXPECT_THROW(writeExr(dir.path / "bad.exr", 3, 1, rgb), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir.path / "bad.exr"));
}

TEST(LightmapFiles, FullFloatExrKeepsValuesBeyondHalfAndStringAttributesAreWritten) {
  // 94 247.8 (π·30000, an emitter of Ke 30000) does not fit a half; a 32-bit channel holds the
  // float exactly. halfOverflow counts the texels a half-float file would clamp.
  Scratch dir;
  const fs::path path = dir.path / "full.exr";
  const std::vector<float> rgb{94247.78f, 1.0f, 0.25f, 65504.0f, 0.0f, 1e-3f, 7.0f, std::nanf(""), 65505.0f};
  const HalfOverflow overflow = halfOverflow(rgb);
  EXPECT_EQ(overflow.texels, 2u);  // texel 0 (94 247.8) and texel 2 (65 505); 65 504 itself fits
  EXPECT_EQ(overflow.largest, 94247.78f);
  ExrOptions options;
  options.floatBits = 32;
  options.attributes = {{"radmesh/exposure", "5.65"}, {"radmesh/uv", "v = 0 at the top row"}};
  writeExr(path, 3, 1, rgb, options);

  Imf::InputFile in(path.string().c_str());
  int channels = 0;
  for (auto it = in.header().channels().begin(); it != in.header().channels().end(); ++it, ++channels)
    EXPECT_EQ(it.channel().type, Imf::FLOAT) << it.name();
  EXPECT_EQ(channels, 3);
  std::vector<float> back(9, -1.0f);
  Imf::FrameBuffer frame;
  for (int c = 0; c < 3; ++c)
    frame.insert(c == 0   ? "R"
                 : c == 1 ? "G"
                          : "B",
                 Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(back.data() + c), 3 * sizeof(float), 9 * sizeof(float)));
  in.setFrameBuffer(frame);
  in.readPixels(0, 0);
  for (std::size_t i = 0; i < rgb.size(); ++i)
    EXPECT_EQ(back[i], std::isnan(rgb[i]) ? 0.0f : rgb[i]) << i;  // exact; NaN written as 0
  const auto* exposure = in.header().findTypedAttribute<Imf::StringAttribute>("radmesh/exposure");
  ASSERT_NE(exposure, nullptr);
  EXPECT_EQ(exposure->value(), "5.65");
  EXPECT_EQ(in.header().findTypedAttribute<Imf::StringAttribute>("radmesh/uv")->value(), "v = 0 at the top row");

  // Only 16 and 32; a standard attribute cannot be replaced. Nothing is written then.
  options.floatBits = 24;
  EXPECT_THROW(writeExr(dir.path / "bad.exr", 3, 1, rgb, options), std::invalid_argument);
  options.floatBits = 16;
  options.attributes = {{"compression", "none"}};
  EXPECT_THROW(writeExr(dir.path / "bad.exr", 3, 1, rgb, options), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir.path / "bad.exr"));
}

TEST(LightmapFiles, ObjHasOneVtPerVertexAndTheMtlNamesTheExr) {
  Refined r;
  storeField(r.mesh, smoothField);
  LightmapOptions options;
  options.texelSize = 0.05;
  const Lightmap lm = buildLightmap(r.mesh, options);
  Scratch dir;
  const fs::path obj = dir.path / "lit.obj";
  writeObjWithLightmap(obj, lm.mesh, DisplayMapping{1.0}, "lit.exr");
  ASSERT_TRUE(fs::exists(dir.path / "lit.mtl"));
  EXPECT_EQ(lightmapMtlPath(obj), dir.path / "lit.mtl");

  // OBJ: v, vt, f v/vt lines; mtllib and usemtl.
  std::ifstream in(obj);
  std::string line, mtllib, usemtl;
  std::vector<Vec3> v;
  std::vector<Vec2> vt;
  std::size_t faces = 0;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "v") {
      Vec3 p;
      ls >> p.x() >> p.y() >> p.z();
      v.push_back(p);
    } else if (key == "vt") {
      Vec2 t;
      ls >> t.x() >> t.y();
      vt.push_back(t);
    } else if (key == "f") {
      std::string corner;
      int corners = 0;
      while (ls >> corner) {
        const auto slash = corner.find('/');
        ASSERT_NE(slash, std::string::npos) << line;
        const long vi = std::stol(corner.substr(0, slash)), ti = std::stol(corner.substr(slash + 1));
        const std::uint32_t expected = lm.mesh.faceVertices[lm.mesh.faceStart[faces] + corners];
        EXPECT_EQ(vi, static_cast<long>(expected) + 1);
        EXPECT_EQ(ti, vi);
        ++corners;
      }
      EXPECT_EQ(corners, 3);
      ++faces;
    } else if (key == "mtllib") {
      ls >> mtllib;
    } else if (key == "usemtl") {
      ls >> usemtl;
    }
  }
  EXPECT_EQ(v.size(), lm.mesh.positions.size());
  ASSERT_EQ(vt.size(), lm.mesh.positions.size());
  EXPECT_EQ(faces, lm.mesh.faceCount());
  EXPECT_EQ(mtllib, "lit.mtl");
  for (std::size_t i = 0; i < vt.size(); ++i) {
    // Written with 9 significant digits of a float: within 1e-7 of the value; v flipped.
    EXPECT_NEAR(vt[i].x(), lm.mesh.lightmapUv[i].x(), 1e-7);
    EXPECT_NEAR(vt[i].y(), 1.0 - lm.mesh.lightmapUv[i].y(), 1e-7);
    EXPECT_NEAR(v[i].x(), lm.mesh.positions[i].x(), 1e-6 * (1 + std::abs(v[i].x())));
  }
  // MTL: the material used, with map_Kd naming the EXR.
  std::ifstream mtl(dir.path / "lit.mtl");
  std::map<std::string, std::string> keys;
  std::string current;
  while (std::getline(mtl, line)) {
    std::istringstream ls(line);
    std::string key, rest;
    ls >> key;
    std::getline(ls >> std::ws, rest);
    if (key == "newmtl")
      current = rest;
    else if (!key.empty() && key[0] != '#')
      keys[current + "." + key] = rest;
  }
  EXPECT_EQ(keys[usemtl + ".map_Kd"], "lit.exr");
  EXPECT_EQ(keys[usemtl + ".Kd"], "1 1 1");
}

TEST(LightmapFiles, ObjWithoutUvsIsRefusedAndLeavesNoFile) {
  Refined r;
  storeField(r.mesh, smoothField);
  ExportMesh m = triangulated(r.mesh.toExportMesh());  // no lightmapUv
  Scratch dir;
  EXPECT_THROW(writeObjWithLightmap(dir.path / "x.obj", m, DisplayMapping{1.0}, "x.exr"), std::runtime_error);
  EXPECT_TRUE(fs::is_empty(dir.path));
}

}  // namespace
}  // namespace radmesh
