// Image differences: per-pixel absolute and noise-corrected RMS, and Gaussian-window SSIM.
#include "render/image_metrics.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <vector>

namespace radmesh {
namespace {

void checkSameSize(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height || a.rgb.size() != b.rgb.size() || a.rgb.empty())
    throw std::invalid_argument("image metric: the images must be non-empty and of the same size");
}

std::vector<double> luma(const Image& image) {
  std::vector<double> y(image.rgb.size() / 3);
  for (std::size_t p = 0; p < y.size(); ++p)
    y[p] = 0.2126 * image.rgb[3 * p] + 0.7152 * image.rgb[3 * p + 1] + 0.0722 * image.rgb[3 * p + 2];
  return y;
}

constexpr int kRadius = 5;  // 11 × 11 window
constexpr double kSigma = 1.5;

/// The image filtered by the normalised Gaussian window, at the window positions that fit
/// (the "valid" part: (w − 10) × (h − 10)), separably.
std::vector<double> windowMeans(const std::vector<double>& v, int w, int h, const std::array<double, 2 * kRadius + 1>& g) {
  const int ow = w - 2 * kRadius, oh = h - 2 * kRadius;
  std::vector<double> rows(static_cast<std::size_t>(ow) * static_cast<std::size_t>(h));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < ow; ++x) {
      double s = 0;
      for (int k = 0; k <= 2 * kRadius; ++k) s += g[static_cast<std::size_t>(k)] * v[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x + k)];
      rows[static_cast<std::size_t>(y) * static_cast<std::size_t>(ow) + static_cast<std::size_t>(x)] = s;
    }
  std::vector<double> out(static_cast<std::size_t>(ow) * static_cast<std::size_t>(oh));
  for (int y = 0; y < oh; ++y)
    for (int x = 0; x < ow; ++x) {
      double s = 0;
      for (int k = 0; k <= 2 * kRadius; ++k) s += g[static_cast<std::size_t>(k)] * rows[static_cast<std::size_t>(y + k) * static_cast<std::size_t>(ow) + static_cast<std::size_t>(x)];
      out[static_cast<std::size_t>(y) * static_cast<std::size_t>(ow) + static_cast<std::size_t>(x)] = s;
    }
  return out;
}

}  // namespace

double meanAbsoluteDifference(const Image& a, const Image& b) {
  checkSameSize(a, b);
  double sum = 0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) sum += std::abs(static_cast<double>(a.rgb[i]) - b.rgb[i]);
  return sum / static_cast<double>(a.rgb.size());
}

double noiseCorrectedRmsDifference(const Image& image, const Image& reference, std::span<const std::array<double, 3>> noise) {
  checkSameSize(image, reference);
  if (noise.size() * 3 != image.rgb.size()) throw std::invalid_argument("image metric: one noise entry per pixel");
  double sum = 0;
  for (std::size_t p = 0; p < noise.size(); ++p)
    for (std::size_t k = 0; k < 3; ++k) {
      const double d = static_cast<double>(image.rgb[3 * p + k]) - reference.rgb[3 * p + k];
      sum += d * d - noise[p][k] * noise[p][k];
    }
  return std::sqrt(std::max(0.0, sum / static_cast<double>(image.rgb.size())));
}

double ssim(const Image& a, const Image& b) {
  checkSameSize(a, b);
  if (a.width < 2 * kRadius + 1 || a.height < 2 * kRadius + 1)
    throw std::invalid_argument("ssim: the images must be at least 11 x 11 pixels");
  std::array<double, 2 * kRadius + 1> g{};
  double total = 0;
  for (int k = -kRadius; k <= kRadius; ++k) total += g[static_cast<std::size_t>(k + kRadius)] = std::exp(-0.5 * k * k / (kSigma * kSigma));
  for (double& v : g) v /= total;

  const std::vector<double> x = luma(a), y = luma(b);
  std::vector<double> xx(x.size()), yy(x.size()), xy(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    xx[i] = x[i] * x[i];
    yy[i] = y[i] * y[i];
    xy[i] = x[i] * y[i];
  }
  const std::vector<double> mx = windowMeans(x, a.width, a.height, g), my = windowMeans(y, a.width, a.height, g),
                            mxx = windowMeans(xx, a.width, a.height, g), myy = windowMeans(yy, a.width, a.height, g),
                            mxy = windowMeans(xy, a.width, a.height, g);
  constexpr double c1 = (0.01 * 255) * (0.01 * 255), c2 = (0.03 * 255) * (0.03 * 255);
  double sum = 0;
  for (std::size_t i = 0; i < mx.size(); ++i) {
    const double vx = mxx[i] - mx[i] * mx[i], vy = myy[i] - my[i] * my[i], cxy = mxy[i] - mx[i] * my[i];
    sum += (2 * mx[i] * my[i] + c1) * (2 * cxy + c2) / ((mx[i] * mx[i] + my[i] * my[i] + c1) * (vx + vy + c2));
  }
  return sum / static_cast<double>(mx.size());
}

}  // namespace radmesh
