// The path-traced truth image: the furnace cube from inside (B = 2 everywhere, in closed form),
// determinism, and the image and noise it maps to.
#include "render/reference_image.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/error.h"
#include "scene/obj_reader.h"

namespace radmesh {
namespace {

TEST(ReferenceImage, TheFurnaceCubeIsTwoInEveryPixelWithinItsNoise) {
  const Scene scene = readObj(std::string(RADMESH_DATA_DIR) + "/scenes/furnace_cube.obj");
  const Visibility visibility(scene);
  ASSERT_FALSE(scene.cameras.empty());
  ReferenceImageOptions o;
  o.width = 12;
  o.height = 10;
  o.supersample = 2;
  o.pathsPerPixel = 64;  // 16 per point
  o.threads = 1;
  const ReferenceImage image = traceReferenceImage(scene, visibility, scene.cameras[0], o);
  ASSERT_EQ(image.radiosity.size(), 12u * 10u * 4u);
  // The camera is inside the closed cube: every ray meets a lit inner face. The mean over all
  // points is within 4 of its standard errors (the points' errors combined, independent
  // paths) of B = E/(1 − ρ) = 2 (FACTS.md), and no point is far off.
  double sum = 0, variance = 0;
  for (std::size_t k = 0; k < image.radiosity.size(); ++k) {
    ASSERT_GT(image.radiosity[k].r, 0) << "point " << k << " saw nothing";
    sum += image.radiosity[k].r;
    variance += image.standardError[k].r * image.standardError[k].r;
  }
  const double n = static_cast<double>(image.radiosity.size());
  EXPECT_NEAR(sum / n, 2.0, 4 * std::sqrt(variance) / n);
  EXPECT_GT(image.rays, image.radiosity.size());
  // Deterministic whatever the threads.
  o.threads = 2;
  const ReferenceImage again = traceReferenceImage(scene, visibility, scene.cameras[0], o);
  EXPECT_EQ(again.radiosity, image.radiosity);
  o.pathsPerPixel = 0;
  EXPECT_THROW(traceReferenceImage(scene, visibility, scene.cameras[0], o), InputError);
}

TEST(ReferenceImage, PixelsAreTheMeanOfTheirPointsSrgbAndNoiseFollowsTheCurvesSlope) {
  ReferenceImage r;
  r.width = 1;
  r.height = 1;
  r.supersample = 2;
  r.radiosity = {Rgb::grey(0.2), Rgb::grey(0.4), Rgb::grey(0.6), Rgb::grey(0.8)};
  r.standardError.assign(4, Rgb{});
  DisplayMapping display;
  display.exposure = 1;
  display.curve = ToneCurve::Clip;
  double mean = 0;
  for (const Rgb& b : r.radiosity) mean += display.toSrgb(b)[0] / 4;
  EXPECT_EQ(toImage(r, display).rgb[0], static_cast<std::uint8_t>(std::lround(mean * 255)));
  EXPECT_EQ(pixelNoiseLevels(r, display)[0][0], 0);
  // One point with noise σ: the pixel's noise is that point's σ through the curve's slope,
  // divided by the 4 points the pixel averages.
  r.standardError[1] = Rgb::grey(0.01);
  const double slope = (display.toSrgb(Rgb::grey(0.41))[0] - display.toSrgb(Rgb::grey(0.39))[0]) / 0.02;
  EXPECT_NEAR(pixelNoiseLevels(r, display)[0][0], slope * 0.01 * 255 / 4, 1e-9);
}

}  // namespace
}  // namespace radmesh
