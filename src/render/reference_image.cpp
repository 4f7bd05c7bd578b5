// Path-traced reference images: render()'s primary rays, then eval's path tracer at the hits.
#include "render/reference_image.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "core/error.h"
#include "eval/reference.h"
#include "render/camera_rays.h"

namespace radmesh {

ReferenceImage traceReferenceImage(const Scene& scene, const Visibility& visibility, const Camera& camera,
                                   const ReferenceImageOptions& o) {
  if (o.width < 1 || o.height < 1 || o.width > 16384 || o.height > 16384)
    throw InputError("reference image", 0, "width and height must be 1..16384");
  if (o.supersample < 1 || o.supersample > 8) throw InputError("reference image", 0, "supersample must be 1..8");
  if (o.pathsPerPixel < 1) throw InputError("reference image", 0, "paths per pixel must be at least 1");
  const auto start = std::chrono::steady_clock::now();
  const int n = o.supersample;
  const std::size_t points = static_cast<std::size_t>(o.width) * static_cast<std::size_t>(o.height) * static_cast<std::size_t>(n * n);
  ReferenceImage image;
  image.width = o.width;
  image.height = o.height;
  image.supersample = n;
  image.radiosity.assign(points, Rgb{});
  image.standardError.assign(points, Rgb{});

  // The primary rays, as render() casts them; each lit hit becomes a probe.
  const PixelRays rays(camera, o.width, o.height);
  std::vector<Probe> probes;
  std::vector<std::size_t> pointOfProbe;
  for (int y = 0; y < o.height; ++y)
    for (int x = 0; x < o.width; ++x)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const Vec3 d = rays.direction(x + (i + 0.5) / n, y + (j + 0.5) / n);
          const SurfaceHit hit = visibility.closestHit(camera.position, Vec3::Zero(), d);
          ++image.rays;
          if (!hit.valid() || !hit.frontFacing) continue;
          probes.push_back(Probe{hit.patch, hit.point, 0});
          pointOfProbe.push_back(((static_cast<std::size_t>(y) * static_cast<std::size_t>(o.width) + static_cast<std::size_t>(x)) *
                                  static_cast<std::size_t>(n * n)) +
                                 static_cast<std::size_t>(j * n + i));
        }

  ReferenceOptions paths;
  paths.pathsPerProbe = std::max(1, o.pathsPerPixel / (n * n));
  paths.seed = o.seed;
  paths.threads = o.threads;
  const Reference traced = computeReferenceAt(scene, visibility, std::move(probes), paths);
  for (std::size_t k = 0; k < pointOfProbe.size(); ++k) {
    image.radiosity[pointOfProbe[k]] = traced.radiosity[k];
    image.standardError[pointOfProbe[k]] = traced.standardError[k];
  }
  image.rays += traced.rays;
  image.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return image;
}

Image toImage(const ReferenceImage& reference, const DisplayMapping& display) {
  Image image(reference.width, reference.height);
  const std::size_t perPixel = static_cast<std::size_t>(reference.supersample * reference.supersample);
  for (std::size_t pixel = 0; pixel * 3 < image.rgb.size(); ++pixel) {
    std::array<double, 3> sum{0, 0, 0};
    for (std::size_t s = 0; s < perPixel; ++s) {
      const std::array<double, 3> c = display.toSrgb(reference.radiosity[pixel * perPixel + s]);
      for (int k = 0; k < 3; ++k) sum[static_cast<std::size_t>(k)] += c[static_cast<std::size_t>(k)];
    }
    for (std::size_t k = 0; k < 3; ++k)
      image.rgb[pixel * 3 + k] =
          static_cast<std::uint8_t>(std::lround(std::clamp(sum[k] / static_cast<double>(perPixel), 0.0, 1.0) * 255.0));
  }
  return image;
}

std::vector<std::array<double, 3>> pixelNoiseLevels(const ReferenceImage& reference, const DisplayMapping& display) {
  const std::size_t perPixel = static_cast<std::size_t>(reference.supersample * reference.supersample);
  const std::size_t pixels = static_cast<std::size_t>(reference.width) * static_cast<std::size_t>(reference.height);
  std::vector<std::array<double, 3>> noise(pixels, {0, 0, 0});
  for (std::size_t pixel = 0; pixel < pixels; ++pixel) {
    std::array<double, 3> variance{0, 0, 0};
    for (std::size_t s = 0; s < perPixel; ++s) {
      const Rgb& b = reference.radiosity[pixel * perPixel + s];
      const Rgb& se = reference.standardError[pixel * perPixel + s];
      // The mapping's slope at B, per channel, over ±σ (a central difference: the curve is
      // smooth, and at σ's scale close to linear).
      const std::array<double, 3> up = display.toSrgb(b + se), down = display.toSrgb(b - se);
      for (std::size_t k = 0; k < 3; ++k) {
        const double levels = 0.5 * (up[k] - down[k]) * 255.0;
        variance[k] += levels * levels;
      }
    }
    // The pixel is the mean of its points: variance / perPixel².
    for (std::size_t k = 0; k < 3; ++k) noise[pixel][k] = std::sqrt(variance[k]) / static_cast<double>(perPixel);
  }
  return noise;
}

}  // namespace radmesh
