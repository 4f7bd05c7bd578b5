// Image metrics against closed forms: SSIM of constant images, noise removal from the RMS.
#include "render/image_metrics.h"

#include <gtest/gtest.h>

#include <array>
#include <stdexcept>
#include <vector>

namespace radmesh {
namespace {

Image filled(int w, int h, std::uint8_t v) {
  Image image(w, h);
  std::fill(image.rgb.begin(), image.rgb.end(), v);
  return image;
}

/// A textured image: a deterministic pattern with edges and gradients.
Image pattern(int w, int h, int phase) {
  Image image(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int k = 0; k < 3; ++k)
        image.rgb[(static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)) * 3 + static_cast<std::size_t>(k)] =
            static_cast<std::uint8_t>((((x + phase) / 4 + y / 4) % 2) * 150 + 3 * x + k * 10);
  return image;
}

TEST(ImageMetrics, SsimIsOneForIdenticalImagesAndTheClosedFormForConstantOnes) {
  const Image a = pattern(40, 30, 0);
  EXPECT_NEAR(ssim(a, a), 1.0, 1e-12);
  // Constant images: every window has zero variance and covariance, so the structure term is
  // C2/C2 = 1 and SSIM = (2xy + C1)/(x² + y² + C1) with x, y the lumas (grey: the value).
  const double c1 = (0.01 * 255) * (0.01 * 255), x = 100, y = 120;
  EXPECT_NEAR(ssim(filled(20, 20, 100), filled(20, 20, 120)), (2 * x * y + c1) / (x * x + y * y + c1), 1e-12);
  // A shifted pattern is structurally different: well below 1, and symmetric.
  const Image b = pattern(40, 30, 2);
  EXPECT_LT(ssim(a, b), 0.9);
  EXPECT_NEAR(ssim(a, b), ssim(b, a), 1e-12);
  EXPECT_THROW(ssim(a, pattern(40, 31, 0)), std::invalid_argument);
  EXPECT_THROW(ssim(filled(10, 10, 1), filled(10, 10, 1)), std::invalid_argument);  // smaller than the window
}

TEST(ImageMetrics, MeanAbsoluteAndNoiseCorrectedRmsDifferences) {
  const Image a = filled(8, 6, 100), b = filled(8, 6, 103);
  EXPECT_DOUBLE_EQ(meanAbsoluteDifference(a, b), 3);
  EXPECT_DOUBLE_EQ(meanAbsoluteDifference(b, a), 3);
  std::vector<std::array<double, 3>> noise(48, {0, 0, 0});
  EXPECT_DOUBLE_EQ(noiseCorrectedRmsDifference(a, b, noise), 3);
  // A reference whose noise alone explains the difference: nothing is left of it.
  noise.assign(48, {3, 3, 3});
  EXPECT_DOUBLE_EQ(noiseCorrectedRmsDifference(a, b, noise), 0);
  // Noise of 2 leaves sqrt(9 − 4).
  noise.assign(48, {2, 2, 2});
  EXPECT_NEAR(noiseCorrectedRmsDifference(a, b, noise), std::sqrt(5.0), 1e-12);
  noise.pop_back();
  EXPECT_THROW(noiseCorrectedRmsDifference(a, b, noise), std::invalid_argument);
}

}  // namespace
}  // namespace radmesh
