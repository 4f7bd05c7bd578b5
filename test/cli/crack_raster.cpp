// The GPU-like software rasteriser of crack_raster.h.
#include "crack_raster.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace radmesh::test {

namespace {

/// Sub-pixel precision of the snapped vertex positions: 8 bits, as Direct3D 11 and most GPUs.
constexpr std::int64_t kSubpixel = 256;
/// Largest snapped coordinate magnitude: differences stay below 2^30 and each edge-function
/// product below 2^60, so an edge function (a difference of two products) fits in int64.
constexpr std::int64_t kLargestCoordinate = std::int64_t{1} << 29;

Point sub(const Point& a, const Point& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(const Point& a, const Point& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Point cross(const Point& a, const Point& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Point normalised(const Point& a) {
  const double length = std::sqrt(dot(a, a));
  return {a[0] / length, a[1] / length, a[2] / length};
}

/// The camera's right, up and forward unit vectors and its focal length in pixels.
struct Basis {
  Point right, up, forward;
  double focal;
};

Basis basisOf(const PinholeView& view) {
  const Point forward = normalised(view.direction);
  const Point right = normalised(cross(forward, view.up));
  return {right, cross(right, forward), forward,
          0.5 * view.height / std::tan(0.5 * view.verticalFovDegrees * std::numbers::pi / 180)};
}

/// Camera-space coordinates (right, up, forward) of world point p.
Point toCamera(const Basis& b, const PinholeView& view, const Point& p) {
  const Point d = sub(p, view.position);
  return {dot(d, b.right), dot(d, b.up), dot(d, b.forward)};
}

/// Screen position of camera-space point c (c[2] > 0).
std::array<double, 2> toScreen(const Basis& b, const PinholeView& view, const Point& c) {
  return {0.5 * view.width + b.focal * c[0] / c[2], 0.5 * view.height - b.focal * c[1] / c[2]};
}

struct Snapped {
  std::int64_t x, y;
  double inverseDepth;
};

/// Twice the signed area of (a, b, p) on the y-down screen, positive when p is clockwise of a→b.
std::int64_t edgeFunction(const Snapped& a, const Snapped& b, std::int64_t px, std::int64_t py) {
  return (b.x - a.x) * (py - a.y) - (b.y - a.y) * (px - a.x);
}

/// The top-left rule for a positively oriented triangle: a pixel centre exactly on the edge
/// a→b belongs to it when the edge is a top edge (horizontal, interior below) or a left edge
/// (going up). The neighbour across a shared edge runs it the other way (b→a), so exactly one
/// of the two takes the centre: no holes, no double coverage.
bool ownsCentresOnEdge(const Snapped& a, const Snapped& b) {
  const std::int64_t dx = b.x - a.x, dy = b.y - a.y;
  return dy < 0 || (dy == 0 && dx > 0);
}

}  // namespace

std::array<double, 2> project(const PinholeView& view, const Point& p) {
  const Basis b = basisOf(view);
  return toScreen(b, view, toCamera(b, view, p));
}

Point rayDirection(const PinholeView& view, double x, double y) {
  const Basis b = basisOf(view);
  const double u = (x - 0.5 * view.width) / b.focal, v = (0.5 * view.height - y) / b.focal;
  Point d;
  for (int k = 0; k < 3; ++k) d[k] = b.forward[k] + u * b.right[k] + v * b.up[k];
  return d;
}

bool Frame::background(int i, int j) const {
  const int n = samplesPerAxis;
  for (int sj = 0; sj < n; ++sj)
    for (int si = 0; si < n; ++si)
      if (triangle[static_cast<std::size_t>((j * n + sj) * width * n + i * n + si)] == -1) return true;
  return false;
}

std::size_t Frame::backgroundPixels() const {
  std::size_t count = 0;
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i) count += background(i, j);
  return count;
}

Frame rasterise(const Triangles& mesh, const PinholeView& view, bool cullBackFaces, int samplesPerAxis) {
  if (samplesPerAxis < 1 || kSubpixel % samplesPerAxis != 0)
    throw std::runtime_error("crack_raster: samples per axis must divide 256");
  const Basis basis = basisOf(view);
  const int n = samplesPerAxis;
  const int columns = view.width * n, rows = view.height * n;
  // Sample (i, j) of the sample grid is the centre of a cell `cell` snap units wide.
  const std::int64_t cell = kSubpixel / n;
  Frame frame{view.width, view.height, n, std::vector<std::int32_t>(static_cast<std::size_t>(columns) * rows, -1)};
  std::vector<float> nearest(frame.triangle.size(), 0);  // 1/depth of the winner, 0 = none

  auto snap = [&](const Point& c) {
    const auto [x, y] = toScreen(basis, view, c);
    const double fx = std::round(x * kSubpixel), fy = std::round(y * kSubpixel);
    if (!(std::abs(fx) < kLargestCoordinate && std::abs(fy) < kLargestCoordinate))
      throw std::runtime_error("crack_raster: a vertex projects too far off screen; move the near plane out");
    return Snapped{static_cast<std::int64_t>(fx), static_cast<std::int64_t>(fy), 1 / c[2]};
  };

  auto draw = [&](Snapped a, Snapped b, Snapped c, std::int32_t index) {
    std::int64_t area = edgeFunction(a, b, c.x, c.y);
    if (area == 0) return;  // degenerate after snapping: a GPU draws nothing either
    // glTF's front faces are counter-clockwise seen from the front, i.e. clockwise on this
    // y-down screen: negative area.
    if (area > 0 && cullBackFaces) return;
    if (area < 0) std::swap(b, c), area = -area;
    const std::int64_t minX = std::min({a.x, b.x, c.x}), maxX = std::max({a.x, b.x, c.x});
    const std::int64_t minY = std::min({a.y, b.y, c.y}), maxY = std::max({a.y, b.y, c.y});
    // Sample i's centre is at (i + 1/2) cells; one cell of slack each side, clamped to the grid.
    auto first = [&](std::int64_t lo) { return std::max<std::int64_t>(0, lo / cell - 1); };
    auto last = [&](std::int64_t hi, int size) { return std::min<std::int64_t>(size - 1, hi / cell + 1); };
    const bool ownA = ownsCentresOnEdge(b, c), ownB = ownsCentresOnEdge(c, a), ownC = ownsCentresOnEdge(a, b);
    for (std::int64_t j = first(minY); j <= last(maxY, rows); ++j) {
      const std::int64_t py = j * cell + cell / 2;
      for (std::int64_t i = first(minX); i <= last(maxX, columns); ++i) {
        const std::int64_t px = i * cell + cell / 2;
        const std::int64_t wa = edgeFunction(b, c, px, py), wb = edgeFunction(c, a, px, py), wc = edgeFunction(a, b, px, py);
        if (wa < 0 || wb < 0 || wc < 0) continue;
        if ((wa == 0 && !ownA) || (wb == 0 && !ownB) || (wc == 0 && !ownC)) continue;
        // 1/depth is affine in screen space: the z-buffer compares its barycentric blend.
        const auto inverseDepth =
            static_cast<float>((static_cast<double>(wa) * a.inverseDepth + static_cast<double>(wb) * b.inverseDepth +
                                static_cast<double>(wc) * c.inverseDepth) /
                               static_cast<double>(area));
        const std::size_t sample = static_cast<std::size_t>(j * columns + i);
        if (inverseDepth > nearest[sample]) nearest[sample] = inverseDepth, frame.triangle[sample] = index;
      }
    }
  };

  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    std::array<Point, 3> corner;
    for (int k = 0; k < 3; ++k) corner[k] = toCamera(basis, view, mesh.positions.at(mesh.faces[f][k]));
    // Sutherland–Hodgman against z >= near. The crossing of an edge is computed from its
    // endpoints in lexicographic order, so the two triangles of a shared edge clip it at the
    // same point and the clipped mesh stays conforming.
    std::array<Point, 4> polygon;
    int count = 0;
    for (int k = 0; k < 3; ++k) {
      const Point& p = corner[k];
      const Point& q = corner[(k + 1) % 3];
      const bool pIn = p[2] >= view.near, qIn = q[2] >= view.near;
      if (pIn) polygon[count++] = p;
      if (pIn != qIn) {
        const Point& s = std::min(p, q);
        const Point& t = std::max(p, q);
        const double u = (view.near - s[2]) / (t[2] - s[2]);
        polygon[count++] = {s[0] + u * (t[0] - s[0]), s[1] + u * (t[1] - s[1]), view.near};
      }
    }
    if (count < 3) continue;
    const Snapped apex = snap(polygon[0]);
    for (int k = 1; k + 1 < count; ++k) draw(apex, snap(polygon[k]), snap(polygon[k + 1]), static_cast<std::int32_t>(f));
  }
  return frame;
}

}  // namespace radmesh::test
