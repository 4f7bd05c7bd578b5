// Display mapping: one scene-wide exposure, the tone curve, then the sRGB transfer curve.
#include "surface/display.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.h"
#include "surface/export_mesh_check.h"

namespace radmesh {

namespace {

constexpr std::string_view kToneCurveNames[] = {"shoulder", "clip"};

}  // namespace

double srgbEncode(double linear) {
  // `!(x > 0)` also catches NaN, which must not propagate into a colour byte.
  if (!(linear > 0)) return 0;
  if (linear >= 1) return 1;
  // IEC 61966-2-1: linear toe below 0.0031308, offset power curve above. The published
  // constants are rounded, so the pieces meet only to within ~3e-8 (invisible at 8 bits).
  if (linear <= 0.0031308) return 12.92 * linear;
  return 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
}

std::span<const std::string_view> toneCurveNames() { return kToneCurveNames; }

std::string_view toneCurveName(ToneCurve curve) { return kToneCurveNames[static_cast<int>(curve)]; }

std::optional<ToneCurve> toneCurveFromName(std::string_view name) {
  for (std::size_t i = 0; i < std::size(kToneCurveNames); ++i)
    if (kToneCurveNames[i] == name) return static_cast<ToneCurve>(i);
  return std::nullopt;
}

double shoulder(double x) {
  if (!(x > 0)) return 0;  // also NaN
  constexpr double k = kShoulderKnee;
  if (x <= k) return x;
  // k + (1 − k)·y/(1 + y) with y = (x − k)/(1 − k): y/(1 + y) has slope 1 at y = 0 and y's
  // scale 1/(1 − k) cancels the factor (1 − k), so the slope is 1 at the knee and the curve
  // bends without a visible kink in a gradient. Written as 1 − (1 − k)²/(x + 1 − 2k), which is
  // the same, so that huge x (where y and 1 + y overflow to inf) give 1 rather than inf/inf.
  return 1 - (1 - k) * (1 - k) / (x + 1 - 2 * k);
}

std::array<double, 3> DisplayMapping::toLinear(const Rgb& radiosity) const {
  // Lambertian surface: radiance L = B / π in every direction.
  const double scale = exposure / std::numbers::pi;
  // `!(x > 0)` also catches NaN, which must not propagate into a colour.
  auto channel = [scale](double b) { return b > 0 ? scale * b : 0.0; };
  const std::array<double, 3> d{channel(radiosity.r), channel(radiosity.g), channel(radiosity.b)};
  if (curve == ToneCurve::Clip) return {std::min(d[0], 1.0), std::min(d[1], 1.0), std::min(d[2], 1.0)};

  const double luminance = Rgb(d[0], d[1], d[2]).luminance();
  if (!(luminance > 0)) return {0, 0, 0};  // all channels 0 (they are >= 0 with positive weights)
  if (!std::isfinite(luminance)) return {1, 1, 1};
  // Luminance through the shoulder, every channel by the same factor: the ratios (hue and
  // saturation) stay as they are.
  const double grey = shoulder(luminance);
  if (!(grey < 1)) return {1, 1, 1};  // the shoulder rounded to 1: nothing left to desaturate into
  const double factor = grey / luminance;
  std::array<double, 3> c{d[0] * factor, d[1] * factor, d[2] * factor};
  // A saturated colour can still have a channel near or above 1 (a red wall's red is ~3.4 times
  // its luminance). Moving toward grey, c_t = grey + t·(c − grey), keeps the luminance (its
  // weights sum to 1) and the hue; its largest channel is grey + t·(max − grey). Measured in the
  // headroom left above grey, u = (max − grey)/(1 − grey), the gamut edge is u = 1; the same
  // shoulder maps u to s(u) < 1, so t = s(u)/u: nothing changes below the knee, and no channel
  // reaches 1.
  const double largest = std::max({c[0], c[1], c[2]});
  const double u = (largest - grey) / (1 - grey);
  if (u > kShoulderKnee) {
    const double t = shoulder(u) / u;
    for (double& v : c) v = grey + t * (v - grey);
  }
  return c;
}

std::array<double, 3> DisplayMapping::toSrgb(const Rgb& radiosity) const {
  const std::array<double, 3> linear = toLinear(radiosity);
  return {srgbEncode(linear[0]), srgbEncode(linear[1]), srgbEncode(linear[2])};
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

double clippedAreaFraction(const ExportMesh& mesh, std::span<const bool> isEmitter, const DisplayMapping& display) {
  detail::checkExportMesh(mesh, "clipped area", std::numeric_limits<std::uint32_t>::max());
  if (!isEmitter.empty() && isEmitter.size() != mesh.faceCount())
    throw std::invalid_argument("clippedAreaFraction: " + std::to_string(isEmitter.size()) + " emitter flags for " +
                                std::to_string(mesh.faceCount()) + " faces");
  double clipped = 0, total = 0;
  for (std::size_t f = 0; f < mesh.faceCount(); ++f) {
    if (!isEmitter.empty() && isEmitter[f]) continue;
    const double area = faceArea(mesh, f);
    total += area;
    const auto bytes = display.toSrgb8(mesh.faceRadiosity[f]);
    if (bytes[0] == 255 || bytes[1] == 255 || bytes[2] == 255) clipped += area;
  }
  return total > 0 ? clipped / total : 0.0;
}

}  // namespace radmesh
