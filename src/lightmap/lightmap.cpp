// buildLightmap(): chart layout (one chart per patch, shelf-packed), baking from the
// vertex-interpolated radiosity, gutter dilation, and the per-chart triangle mesh with UVs.
#include "lightmap/lightmap.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "core/error.h"
#include "core/threads.h"
#include "surface/polygon_fan.h"
#include "surface/triangulate.h"

namespace radmesh {
namespace {

constexpr double kInsideTolerance = 1e-9;  // texel-centre-on-edge counts as inside

/// A chart's legs in texels, before placement.
struct ChartSize {
  int width = 1, height = 1;
  std::array<int, 3> triangleCorners{0, 1, 2};
};

/// A rectangle to pack: one quad chart, one triangle, or a pair of triangles sharing a cell.
struct Item {
  int width = 0, height = 0;  ///< with gutters
  std::array<int, 2> charts{-1, -1};
  int x = 0, y = 0;  ///< placement
};

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

int texelsFor(double length, double texelSize, int maxSize) {
  const double n = std::ceil(length / texelSize - 1e-9);
  if (!(n <= maxSize)) {
    throw InputError("", 0,
                     "lightmap: a patch edge of length " + number(length) + " needs " + number(n) + " texels at texel size " +
                         number(texelSize) + ", more than the largest atlas side " + std::to_string(maxSize) +
                         "; use a larger --texel-size");
  }
  return std::max(1, static_cast<int>(n));
}

ChartSize chartSize(const RadiosityMesh& mesh, std::uint32_t patch, double texelSize, int maxSize) {
  const ElementId top = mesh.topElement(patch);
  ChartSize size;
  if (mesh.cornerCount(top) == 4) {
    const Vec3 c0 = mesh.corner(top, 0), c1 = mesh.corner(top, 1), c2 = mesh.corner(top, 2), c3 = mesh.corner(top, 3);
    // Bilinear parametrisation: the longer of each pair of opposite edges sets the density,
    // so no part of the patch gets fewer texels per world unit than asked.
    size.width = texelsFor(std::max((c1 - c0).norm(), (c2 - c3).norm()), texelSize, maxSize);
    size.height = texelsFor(std::max((c3 - c0).norm(), (c2 - c1).norm()), texelSize, maxSize);
    return size;
  }
  // Triangle: a right triangle in texel space with the right angle at corner a and legs
  // along a->b (u) and a->c (v), each rounded up to whole texels, so a texel step along either
  // axis moves at most texelSize in the world. a is the corner whose angle is closest to 90°
  // (largest sine): that minimises |ab|·|ac| = 2·area / sin(angle), the texels used.
  int a = 0;
  double bestSine = -1;
  for (int k = 0; k < 3; ++k) {
    const Vec3 p = mesh.corner(top, k), u = mesh.corner(top, (k + 1) % 3) - p, v = mesh.corner(top, (k + 2) % 3) - p;
    const double lengths = u.norm() * v.norm();
    const double sine = lengths > 0 ? u.cross(v).norm() / lengths : 0;
    if (sine > bestSine) bestSine = sine, a = k;
  }
  const int b = (a + 1) % 3, c = (a + 2) % 3;
  size.width = texelsFor((mesh.corner(top, b) - mesh.corner(top, a)).norm(), texelSize, maxSize);
  size.height = texelsFor((mesh.corner(top, c) - mesh.corner(top, a)).norm(), texelSize, maxSize);
  size.triangleCorners = {a, b, c};
  return size;
}

struct Layout {
  int width = 0, height = 0;
  std::vector<LightmapChart> charts;
  std::vector<Item> items;
};

/// Shelf packing into rows of the given width, items taken in the given (tallest-first) order.
/// Returns the used width and height.
std::pair<int, int> shelfPack(std::vector<Item>& items, const std::vector<int>& order, int rowWidth) {
  int x = 0, y = 0, shelf = 0, used = 0;
  for (int i : order) {
    Item& item = items[i];
    if (x > 0 && x + item.width > rowWidth) {
      y += shelf;
      x = 0;
      shelf = 0;
    }
    item.x = x;
    item.y = y;
    x += item.width;
    used = std::max(used, x);
    shelf = std::max(shelf, item.height);
  }
  return {used, y + shelf};
}

Layout layOut(const RadiosityMesh& mesh, double texelSize, int padding, int maxSize) {
  const auto patches = static_cast<std::uint32_t>(mesh.patchCount());
  std::vector<ChartSize> sizes(patches);
  for (std::uint32_t p = 0; p < patches; ++p) sizes[p] = chartSize(mesh, p, texelSize, maxSize);

  std::vector<Item> items;
  std::vector<int> triangles;
  for (std::uint32_t p = 0; p < patches; ++p) {
    if (mesh.cornerCount(mesh.topElement(p)) == 4) {
      items.push_back({sizes[p].width + 2 * padding, sizes[p].height + 2 * padding, {static_cast<int>(p), -1}});
    } else {
      triangles.push_back(static_cast<int>(p));
    }
  }
  // Pair triangles of similar size: two share a cell, one in each half, with a diagonal gap
  // of 2·padding (so each keeps `padding` texels of gutter). Pair only when the cell is
  // smaller than two separate ones (for tiny triangles the gap costs more than it saves).
  std::stable_sort(triangles.begin(), triangles.end(), [&](int l, int r) {
    const auto key = [&](int p) {
      return std::make_pair(std::max(sizes[p].width, sizes[p].height), sizes[p].width * sizes[p].height);
    };
    return key(l) > key(r);
  });
  const int gap = 2 * padding;
  for (std::size_t i = 0; i < triangles.size();) {
    const ChartSize& s1 = sizes[triangles[i]];
    const Item single{s1.width + 2 * padding, s1.height + 2 * padding, {triangles[i], -1}};
    if (i + 1 < triangles.size()) {
      const ChartSize& s2 = sizes[triangles[i + 1]];
      const int w = std::max(s1.width, s2.width) + gap + 2 * padding;
      const int h = std::max(s1.height, s2.height) + gap + 2 * padding;
      const long long separate = static_cast<long long>(single.width) * single.height +
                                 static_cast<long long>(s2.width + 2 * padding) * (s2.height + 2 * padding);
      if (static_cast<long long>(w) * h < separate) {
        items.push_back({w, h, {triangles[i], triangles[i + 1]}});
        i += 2;
        continue;
      }
    }
    items.push_back(single);
    ++i;
  }

  std::vector<int> order(items.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int l, int r) {
    return std::make_pair(items[l].height, items[l].width) > std::make_pair(items[r].height, items[r].width);
  });
  double area = 0;
  int widest = 1;
  for (const Item& item : items) {
    area += static_cast<double>(item.width) * item.height;
    widest = std::max(widest, item.width);
  }
  // Row widths from √area up: keep the one with the smallest longer side (then smallest area).
  Layout layout;
  const double base = std::sqrt(area);
  long long bestSide = std::numeric_limits<long long>::max(), bestArea = 0;
  int bestRow = widest;
  for (int k = 0; k <= 12; ++k) {
    const int row = std::max(widest, static_cast<int>(std::ceil(base * (1.0 + 0.04 * k))));
    const auto [w, h] = shelfPack(items, order, row);
    const long long side = std::max(w, h), a = static_cast<long long>(w) * h;
    if (side < bestSide || (side == bestSide && a < bestArea)) bestSide = side, bestArea = a, bestRow = row;
  }
  std::tie(layout.width, layout.height) = shelfPack(items, order, bestRow);

  layout.charts.resize(patches);
  for (const Item& item : items) {
    const int x = item.x + padding, y = item.y + padding;
    for (int slot = 0; slot < 2; ++slot) {
      if (item.charts[slot] < 0) continue;
      const auto p = static_cast<std::uint32_t>(item.charts[slot]);
      const ChartSize& s = sizes[p];
      LightmapChart& chart = layout.charts[p];
      chart.patch = p;
      chart.shape = mesh.cornerCount(mesh.topElement(p)) == 4 ? ChartShape::kQuad : ChartShape::kTriangle;
      chart.triangleCorners = s.triangleCorners;
      chart.x0 = item.x;
      chart.y0 = item.y;
      chart.x1 = item.x + item.width;
      chart.y1 = item.y + item.height;
      const int innerHeight = item.height - 2 * padding;
      const int innerWidth = item.width - 2 * padding;
      if (slot == 0) {
        // Right angle (or corner 0) at the bottom left; t grows upwards so the chart reads
        // unmirrored when the image is viewed with the patch's lit side towards the viewer.
        chart.origin = Vec2(x, y + innerHeight);
        chart.uAxis = Vec2(s.width, 0);
        chart.vAxis = Vec2(0, -s.height);
      } else {
        // Second triangle of a cell: right angle at the top right, same handedness.
        chart.origin = Vec2(x + innerWidth, y);
        chart.uAxis = Vec2(-s.width, 0);
        chart.vAxis = Vec2(0, s.height);
      }
    }
  }
  layout.items = std::move(items);
  return layout;
}

/// (s, t) of texel-space point q in the chart's frame (axes are axis-aligned).
Vec2 frameParameters(const LightmapChart& chart, const Vec2& q) {
  return {(q.x() - chart.origin.x()) / chart.uAxis.x(), (q.y() - chart.origin.y()) / chart.vAxis.y()};
}

bool insideChart(const LightmapChart& chart, const Vec2& st) {
  const double e = kInsideTolerance;
  if (st.x() < -e || st.y() < -e) return false;
  if (chart.shape == ChartShape::kQuad) return st.x() <= 1 + e && st.y() <= 1 + e;
  return st.x() + st.y() <= 1 + e;
}

/// Distance (texels) from q to the chart's shape in texel space; 0 inside.
double distanceToChart(const LightmapChart& chart, const Vec2& q) {
  if (insideChart(chart, frameParameters(chart, q))) return 0;
  std::array<Vec2, 4> corner{chart.origin, chart.origin + chart.uAxis, chart.origin + chart.uAxis + chart.vAxis,
                             chart.origin + chart.vAxis};
  const int n = chart.shape == ChartShape::kQuad ? 4 : 3;
  if (n == 3) corner[2] = chart.origin + chart.vAxis;
  double best = std::numeric_limits<double>::max();
  for (int k = 0; k < n; ++k) {
    const Vec2 a = corner[k], d = corner[(k + 1) % n] - a;
    const double f = std::clamp((q - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (q - (a + f * d)).norm());
  }
  return best;
}

Vec2 texelPoint(const LightmapChart& chart, const Vec2& st) { return chart.origin + st.x() * chart.uAxis + st.y() * chart.vAxis; }

template <class Body>
void parallelFor(int threads, int count, const Body& body) {
  tbb::task_arena arena(workerThreads(threads));
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, count), [&](const tbb::blocked_range<int>& r) {
      for (int i = r.begin(); i != r.end(); ++i) body(i);
    });
  });
}

/// Fills chart `c`'s gutter texels (owned, not chart texels) breadth-first from its chart
/// texels: each new layer copies, of the sources its already-filled 8-neighbours copied, the
/// one nearest to it — the nearest chart texel up to the 8-connected front's discretisation.
void dilate(Lightmap& lm, int c, std::vector<std::int32_t>& source) {
  const LightmapChart& chart = lm.charts[c];
  const int w = lm.width;
  std::vector<std::int32_t> frontier, candidates;
  for (int y = chart.y0; y < chart.y1; ++y)
    for (int x = chart.x0; x < chart.x1; ++x) {
      const int i = y * w + x;
      if (lm.owner[i] == c && lm.kind[i] == TexelKind::kChart) {
        source[i] = i;
        frontier.push_back(i);
      }
    }
  std::vector<std::int32_t> chosen;
  while (!frontier.empty()) {
    candidates.clear();
    for (int i : frontier) {
      const int x = i % w, y = i / w;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx < chart.x0 || nx >= chart.x1 || ny < chart.y0 || ny >= chart.y1) continue;
          const int j = ny * w + nx;
          if (lm.owner[j] != c || source[j] != -1) continue;
          source[j] = -2;  // queued in this layer
          candidates.push_back(j);
        }
    }
    chosen.assign(candidates.size(), -1);
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      const int j = candidates[k], x = j % w, y = j / w;
      long long bestDistance = std::numeric_limits<long long>::max();
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx < chart.x0 || nx >= chart.x1 || ny < chart.y0 || ny >= chart.y1) continue;
          if (lm.owner[ny * w + nx] != c) continue;  // the other triangle of a cell
          const int s = source[ny * w + nx];
          if (s < 0) continue;
          const long long ddx = s % w - x, ddy = s / w - y, d = ddx * ddx + ddy * ddy;
          if (d < bestDistance || (d == bestDistance && s < chosen[k])) bestDistance = d, chosen[k] = s;
        }
    }
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      const int j = candidates[k];
      source[j] = chosen[k];
      for (int ch = 0; ch < 3; ++ch)
        lm.texels[3 * static_cast<std::size_t>(j) + ch] = lm.texels[3 * static_cast<std::size_t>(chosen[k]) + ch];
      lm.kind[j] = TexelKind::kGutter;
    }
    frontier.swap(candidates);
  }
}

}  // namespace

Vec3 chartPoint(const RadiosityMesh& mesh, const LightmapChart& chart, const Vec2& st) {
  const ElementId top = mesh.topElement(chart.patch);
  const double s = st.x(), t = st.y();
  if (chart.shape == ChartShape::kQuad) {
    return (1 - s) * (1 - t) * mesh.corner(top, 0) + s * (1 - t) * mesh.corner(top, 1) + s * t * mesh.corner(top, 2) +
           (1 - s) * t * mesh.corner(top, 3);
  }
  const Vec3 a = mesh.corner(top, chart.triangleCorners[0]);
  return a + s * (mesh.corner(top, chart.triangleCorners[1]) - a) + t * (mesh.corner(top, chart.triangleCorners[2]) - a);
}

Vec2 chartParameters(const RadiosityMesh& mesh, const LightmapChart& chart, const Vec3& p) {
  const ElementId top = mesh.topElement(chart.patch);
  const Vec3& n = mesh.normal(top);
  if (chart.shape == ChartShape::kTriangle) {
    // The same barycentric weights the bake interpolates with (surface/polygon_fan.h).
    const FanTriangle t{{mesh.corner(top, chart.triangleCorners[0]), mesh.corner(top, chart.triangleCorners[1]),
                         mesh.corner(top, chart.triangleCorners[2])},
                        {}};
    std::array<double, 3> w{};
    if (!fanWeights(t, p, n, w)) return Vec2::Zero();
    return {w[1], w[2]};
  }
  // Inverse bilinear map by Gauss-Newton on the 3D residual (the bilinear map of a convex
  // planar quad is one-to-one, and converges from the centre in a few steps).
  const Vec3 c0 = mesh.corner(top, 0), c1 = mesh.corner(top, 1), c2 = mesh.corner(top, 2), c3 = mesh.corner(top, 3);
  Vec2 st(0.5, 0.5);
  for (int iteration = 0; iteration < 50; ++iteration) {
    const double s = st.x(), t = st.y();
    const Vec3 r = (1 - s) * (1 - t) * c0 + s * (1 - t) * c1 + s * t * c2 + (1 - s) * t * c3 - p;
    const Vec3 ds = (1 - t) * (c1 - c0) + t * (c2 - c3);
    const Vec3 dt = (1 - s) * (c3 - c0) + s * (c2 - c1);
    const double a = ds.dot(ds), b = ds.dot(dt), d = dt.dot(dt);
    const double det = a * d - b * b;
    if (!(det > 0)) break;
    const double gs = ds.dot(r), gt = dt.dot(r);
    const Vec2 step((d * gs - b * gt) / det, (a * gt - b * gs) / det);
    st -= step;
    if (step.norm() < 1e-15) break;
  }
  return {std::clamp(st.x(), 0.0, 1.0), std::clamp(st.y(), 0.0, 1.0)};
}

Lightmap buildLightmap(const RadiosityMesh& mesh, const LightmapOptions& options) {
  if (!(options.texelSize >= 0) || !std::isfinite(options.texelSize))
    throw InputError("", 0,
                     "lightmap: texel size must be a finite number > 0 (or 0: automatic), got " + number(options.texelSize));
  if (options.padding < 1 || options.padding > 64) throw InputError("", 0, "lightmap: padding must be in [1, 64] texels");
  if (options.targetSize < 16 || options.maxSize < options.targetSize)
    throw InputError("", 0, "lightmap: target size must be >= 16 and at most the largest size");
  if (mesh.patchCount() == 0) throw InputError("", 0, "lightmap: the scene has no patches");

  // Texel size: given, or grown from the zero-gutter ideal √(area / target²) in steps of at
  // least 1% until the atlas fits (gutters and rounding make the ideal too small).
  double texelSize = options.texelSize;
  Layout layout;
  if (texelSize > 0) {
    layout = layOut(mesh, texelSize, options.padding, options.maxSize);
  } else {
    const double target = options.targetSize;
    texelSize = std::sqrt(mesh.scene().totalArea() / (target * target));
    int previousSide = std::numeric_limits<int>::max();
    for (int attempt = 0; attempt < 200; ++attempt) {
      layout = layOut(mesh, texelSize, options.padding, std::numeric_limits<int>::max() / 4);
      const int side = std::max(layout.width, layout.height);
      if (side <= options.targetSize) break;
      // Every chart at one texel: gutters alone exceed the target, a larger texel cannot help.
      if (side >= previousSide && attempt > 20) break;
      previousSide = side;
      texelSize *= std::clamp(static_cast<double>(side) / target, 1.01, 2.0);
    }
  }
  if (std::max(layout.width, layout.height) > options.maxSize) {
    throw InputError("", 0,
                     "lightmap: the atlas would be " + std::to_string(layout.width) + "x" + std::to_string(layout.height) +
                         " texels at texel size " + number(texelSize) + ", larger than " + std::to_string(options.maxSize) +
                         "; use a larger --texel-size");
  }

  Lightmap lm;
  lm.width = layout.width;
  lm.height = layout.height;
  lm.texelSize = texelSize;
  lm.padding = options.padding;
  lm.charts = std::move(layout.charts);
  const std::size_t texelCount = static_cast<std::size_t>(lm.width) * lm.height;
  lm.texels.assign(3 * texelCount, 0.0f);
  lm.kind.assign(texelCount, TexelKind::kUnused);
  lm.owner.assign(texelCount, -1);

  // Ownership: every texel of an item's box belongs to its chart; the two triangles of a cell
  // split the box by distance, so each keeps the gutter nearer to it.
  for (const Item& item : layout.items) {
    for (int y = item.y; y < item.y + item.height; ++y)
      for (int x = item.x; x < item.x + item.width; ++x) {
        const Vec2 q(x + 0.5, y + 0.5);
        const std::size_t i = static_cast<std::size_t>(y) * lm.width + x;
        int c = item.charts[0];
        if (item.charts[1] >= 0 && distanceToChart(lm.charts[item.charts[1]], q) < distanceToChart(lm.charts[item.charts[0]], q))
          c = item.charts[1];
        lm.owner[i] = c;
        if (insideChart(lm.charts[c], frameParameters(lm.charts[c], q))) lm.kind[i] = TexelKind::kChart;
      }
  }

  const ExportMesh polygons = mesh.toExportMesh(options.vertexRadiosity);
  if (polygons.faceCount() != mesh.surface().n_faces())
    throw std::logic_error("buildLightmap: export faces are not in OpenMesh index order");
  // The leaf polygons' fans, the same triangulated() writes, so the bake and the exported
  // triangles agree.
  const std::vector<PolygonFan> fans = fansOf(polygons);

  // Bake: each chart texel independently, so rows run in parallel with identical results.
  parallelFor(options.threads, lm.height, [&](int y) {
    for (int x = 0; x < lm.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * lm.width + x;
      if (lm.kind[i] != TexelKind::kChart) continue;
      const LightmapChart& chart = lm.charts[lm.owner[i]];
      const Vec2 st = frameParameters(chart, Vec2(x + 0.5, y + 0.5)).cwiseMax(0.0);
      const Vec3 p = chartPoint(mesh, chart, st);
      const ElementId top = mesh.topElement(chart.patch);
      const ElementId leaf = mesh.leafContaining(top, p);
      const auto f = static_cast<std::size_t>(mesh.face(leaf).idx());
      const Rgb b = fanRadiosity(polygons, f, fans[f], p, mesh.normal(top));
      lm.texels[3 * i + 0] = static_cast<float>(b.r);
      lm.texels[3 * i + 1] = static_cast<float>(b.g);
      lm.texels[3 * i + 2] = static_cast<float>(b.b);
    }
  });

  // Gutters: charts own disjoint texels, so they dilate in parallel.
  {
    std::vector<std::int32_t> source(texelCount, -1);
    parallelFor(options.threads, static_cast<int>(lm.charts.size()), [&](int c) { dilate(lm, c, source); });
  }
  for (TexelKind k : lm.kind) {
    lm.chartTexels += k == TexelKind::kChart;
    lm.gutterTexels += k == TexelKind::kGutter;
  }

  // Mesh: per chart, its leaves' polygons with vertices local to the chart, fanned like
  // triangulated(); UVs from each vertex's chart parameters.
  ExportMesh& out = lm.mesh;
  std::vector<std::uint32_t> triangleStart;
  const ExportMesh triangles = triangulated(polygons, &triangleStart);
  std::vector<std::uint32_t> local(triangles.positions.size(), std::numeric_limits<std::uint32_t>::max());
  std::vector<std::uint32_t> touched;
  std::vector<ElementId> stack;
  const Vec2 scale(1.0 / lm.width, 1.0 / lm.height);
  auto addVertex = [&](const LightmapChart& chart, const Vec3& position, const Rgb& radiosity) {
    out.positions.push_back(position);
    out.vertexRadiosity.push_back(radiosity);
    out.lightmapUv.push_back(texelPoint(chart, chartParameters(mesh, chart, position)).cwiseProduct(scale));
    return static_cast<std::uint32_t>(out.positions.size() - 1);
  };
  auto addTriangle = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c, const Rgb& radiosity, std::uint32_t chart) {
    out.faceVertices.insert(out.faceVertices.end(), {a, b, c});
    out.faceStart.push_back(static_cast<std::uint32_t>(out.faceVertices.size()));
    out.faceRadiosity.push_back(radiosity);
    lm.faceChart.push_back(chart);
  };
  for (std::uint32_t c = 0; c < lm.charts.size(); ++c) {
    const LightmapChart& chart = lm.charts[c];
    for (std::uint32_t v : touched) local[v] = std::numeric_limits<std::uint32_t>::max();
    touched.clear();
    stack.assign(1, mesh.topElement(chart.patch));
    while (!stack.empty()) {
      const ElementId e = stack.back();
      stack.pop_back();
      if (!mesh.isLeaf(e)) {
        for (int k = 3; k >= 0; --k) stack.push_back(mesh.firstChild(e) + static_cast<ElementId>(k));
        continue;
      }
      const auto f = static_cast<std::size_t>(mesh.face(e).idx());
      const std::uint32_t* v = polygons.faceVertices.data() + polygons.faceStart[f];
      const std::size_t n = polygons.faceStart[f + 1] - polygons.faceStart[f];
      // The polygon's own vertices first, in its order (shared within the chart).
      for (std::size_t k = 0; k < n; ++k) {
        if (local[v[k]] == std::numeric_limits<std::uint32_t>::max()) {
          local[v[k]] = addVertex(chart, polygons.positions[v[k]], polygons.vertexRadiosity[v[k]]);
          touched.push_back(v[k]);
        }
      }
      // The face's triangles as triangulated() writes them (its fan, plus other surfaces'
      // vertices on fan edges inside it), so the lightmapped mesh has no T-junction either.
      // Vertices past the polygons' own (centre, inserted points) belong to this face only.
      for (std::uint32_t t = triangleStart[f]; t < triangleStart[f + 1]; ++t) {
        std::array<std::uint32_t, 3> corner{};
        for (int k = 0; k < 3; ++k) {
          const std::uint32_t u = triangles.faceVertices[3 * t + k];
          if (u >= polygons.positions.size() && local[u] == std::numeric_limits<std::uint32_t>::max()) {
            local[u] = addVertex(chart, triangles.positions[u], triangles.vertexRadiosity[u]);
            touched.push_back(u);
          }
          corner[k] = local[u];
        }
        addTriangle(corner[0], corner[1], corner[2], polygons.faceRadiosity[f], c);
      }
    }
  }
  return lm;
}

}  // namespace radmesh
