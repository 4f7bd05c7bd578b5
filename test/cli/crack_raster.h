// Test helper: a small software rasteriser that covers pixels the way a GPU does (vertices
// snapped to 1/256 pixel, integer edge functions, top-left fill rule, z-buffer), so a
// T-junction opens real cracks in it while edges shared with identical positions never do.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "triangle_files.h"

namespace radmesh::test {

/// Pinhole camera: position, view direction and up (any lengths; up not parallel to the
/// direction), vertical field of view in degrees, image size in pixels, near plane distance in
/// world units (geometry nearer than it is clipped, as a GPU's near plane does).
struct PinholeView {
  Point position{};
  Point direction{0, 0, 1};
  Point up{0, 1, 0};
  double verticalFovDegrees = 60;
  int width = 400;
  int height = 300;
  double near = 1e-3;
};

/// Screen position of world point p in view: pixels, x right, y down, (0, 0) the top-left
/// corner of the frame (pixel (i, j) has its centre at (i + 1/2, j + 1/2)). p must lie in front
/// of the camera.
std::array<double, 2> project(const PinholeView& view, const Point& p);

/// World direction (not normalised) of the ray through screen point (x, y) of view, the
/// inverse of project().
Point rayDirection(const PinholeView& view, double x, double y);

/// The rasterised frame, sampled on an n×n grid in each pixel (n = samplesPerAxis; n = 1 is the
/// pixel centre alone): per sample (row-major over the (n·width)×(n·height) sample grid, row 0
/// at the top) the index of the triangle seen there, or -1 for background.
struct Frame {
  int width = 0;
  int height = 0;
  int samplesPerAxis = 1;
  std::vector<std::int32_t> triangle;
  /// Whether some sample of pixel (i, j) sees no triangle: background shows through there.
  bool background(int i, int j) const;
  /// Pixels where background shows through.
  std::size_t backgroundPixels() const;
};

/// Rasterises mesh from view: each triangle is clipped to the near plane in camera space (the
/// clip point of an edge computed from its endpoints in one canonical order, so both triangles
/// of a shared edge get the same point), projected, snapped to 1/256 pixel like a GPU's
/// sub-pixel grid, and covers the samples its three integer edge functions put inside, with the
/// top-left rule for samples on an edge; the nearest (by interpolated 1/depth) wins. Samples
/// sit at the centres of an n×n grid of cells in each pixel, n = samplesPerAxis, a divisor of
/// 256 (1: the pixel centre, as without antialiasing; more probe a crack's thin sliver more
/// densely, while a conforming mesh leaves no sample uncovered at any n). Back faces (clockwise
/// on screen, glTF's counter-clockwise front faces seen from behind) are culled when
/// cullBackFaces, as a single-sided material is. Throws std::runtime_error if a projected
/// coordinate leaves the range the 64-bit edge functions hold (|x| < 2^21 pixels: move the near
/// plane out) or n does not divide 256. Cost O(triangles + covered bounding-box samples).
Frame rasterise(const Triangles& mesh, const PinholeView& view, bool cullBackFaces = true, int samplesPerAxis = 1);

}  // namespace radmesh::test
