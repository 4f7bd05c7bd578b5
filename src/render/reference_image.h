// The truth beside the mesh: the scene itself path traced from a camera, pixel by pixel, with
// each pixel's noise, so a render of the mesh can be compared with what it should look like.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/rgb.h"
#include "render/render.h"
#include "scene/scene.h"
#include "surface/display.h"
#include "visibility/visibility.h"

namespace radmesh {

/// Settings of traceReferenceImage().
struct ReferenceImageOptions {
  int width = 512;
  int height = 512;
  /// n × n primary rays per pixel at the points render() casts (so edges match its image).
  int supersample = 2;
  /// Paths per pixel, shared out over its supersample² points (at least 1 path each).
  int pathsPerPixel = 256;
  std::uint64_t seed = 1;
  int threads = 0;  ///< 0: all cores; the image does not depend on it
};

/// The path-traced radiosity seen through each pixel's points: samples[(pixel · n² + s)] is
/// B at point s of pixel (row-major, rows from the top); a point whose ray escapes or meets a
/// surface's unlit back side sees black (as render() draws it) and has no noise.
struct ReferenceImage {
  int width = 0, height = 0, supersample = 1;
  std::vector<Rgb> radiosity;      ///< linear B per point
  std::vector<Rgb> standardError;  ///< per point, per channel
  std::uint64_t rays = 0;          ///< primary rays plus the paths' rays
  double seconds = 0;
};

/// Casts render()'s primary rays into the scene (its own patches, not a mesh) and path traces
/// B = E + ρ·H at every lit point they meet, with eval's reference estimator
/// (computeReferenceAt: next-event estimation and MIS, the sky, Russian roulette), so the image
/// is the same truth the error figures are measured against. camera is in the scene's
/// coordinates. Cost: width · height · pathsPerPixel paths. Deterministic for any thread count.
/// Throws InputError for sizes or counts out of range.
ReferenceImage traceReferenceImage(const Scene& scene, const Visibility& visibility, const Camera& camera,
                                   const ReferenceImageOptions& options);

/// The reference as an 8-bit sRGB image through `display`, each pixel the mean of its points'
/// sRGB values, as render() averages its rays.
Image toImage(const ReferenceImage& reference, const DisplayMapping& display);

/// Each pixel's noise in the image's 8-bit levels, per channel: the standard error of the
/// pixel's mean sRGB value, the points' standard errors carried through the display mapping by
/// its local slope. The floor under any difference from this image.
std::vector<std::array<double, 3>> pixelNoiseLevels(const ReferenceImage& reference, const DisplayMapping& display);

}  // namespace radmesh
