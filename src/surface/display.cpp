// Display mapping: one scene-wide exposure, then the sRGB transfer curve, for 8-bit colours.
#include "surface/display.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.h"

namespace radmesh {

double srgbEncode(double linear) {
  // `!(x > 0)` also catches NaN, which must not propagate into a colour byte.
  if (!(linear > 0)) return 0;
  if (linear >= 1) return 1;
  // IEC 61966-2-1: linear toe below 0.0031308, offset power curve above. The published
  // constants are rounded, so the pieces meet only to within ~3e-8 (invisible at 8 bits).
  if (linear <= 0.0031308) return 12.92 * linear;
  return 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
}

std::array<double, 3> DisplayMapping::toSrgb(const Rgb& radiosity) const {
  // Lambertian surface: radiance L = B / π in every direction.
  const double scale = exposure / std::numbers::pi;
  return {srgbEncode(scale * radiosity.r), srgbEncode(scale * radiosity.g), srgbEncode(scale * radiosity.b)};
}

std::array<std::uint8_t, 3> DisplayMapping::toSrgb8(const Rgb& radiosity) const {
  const std::array<double, 3> encoded = toSrgb(radiosity);
  std::array<std::uint8_t, 3> bytes{};
  for (int c = 0; c < 3; ++c) {
    // encoded is in [0, 1] (srgbEncode clamps and maps NaN to 0), so the cast cannot overflow.
    bytes[c] = static_cast<std::uint8_t>(std::lround(encoded[c] * 255.0));
  }
  return bytes;
}

DisplayMapping DisplayMapping::automatic(std::span<const Rgb> radiosity, std::span<const bool> isEmitter, double percentile) {
  if (!(percentile >= 0 && percentile <= 1)) {
    throw InputError("", 0, "automatic exposure percentile must be between 0 and 1, got " + std::to_string(percentile));
  }
  if (!isEmitter.empty() && isEmitter.size() != radiosity.size()) {
    throw std::invalid_argument("DisplayMapping::automatic: " + std::to_string(isEmitter.size()) + " emitter flags for " +
                                std::to_string(radiosity.size()) + " faces");
  }
  std::vector<double> luminance;
  luminance.reserve(radiosity.size());
  for (std::size_t f = 0; f < radiosity.size(); ++f) {
    if (!isEmitter.empty() && isEmitter[f]) continue;
    const double l = radiosity[f].luminance() / std::numbers::pi;
    // Non-finite values (a diverged face) would poison the ranking; skip them.
    if (std::isfinite(l)) luminance.push_back(l);
  }
  DisplayMapping mapping;  // exposure 1: the fallback when nothing sensible can be measured
  if (luminance.empty()) return mapping;

  // Nearest rank k = round(p·(n−1)); nth_element is O(n), enough for millions of faces.
  const auto k = static_cast<std::size_t>(std::llround(percentile * static_cast<double>(luminance.size() - 1)));
  std::nth_element(luminance.begin(), luminance.begin() + static_cast<std::ptrdiff_t>(k), luminance.end());
  double reference = luminance[k];
  // A scene that is mostly dark (percentile value 0) but has some light still deserves a
  // visible image: fall back to the brightest non-emitter face.
  if (!(reference > 0)) reference = *std::max_element(luminance.begin(), luminance.end());
  if (!(reference > 0)) return mapping;  // all zero or negative
  const double exposure = 1.0 / reference;
  if (std::isfinite(exposure)) mapping.exposure = exposure;  // a denormal reference overflows
  return mapping;
}

}  // namespace radmesh
