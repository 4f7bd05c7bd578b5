// Display mapping: linear radiosity -> radiance -> one exposure -> sRGB 8-bit.
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "core/rgb.h"

namespace radmesh {

/// One exposure for the whole scene: display value = exposure · B / π, then sRGB, clamped.
struct DisplayMapping {
  double exposure = 1;

  /// Automatic exposure: maps the given percentile (0..1) of non-emitter radiance luminance
  /// to display value 1. radiosity and emitter flags are per face; area weights ignored.
  /// The percentile is the nearest rank round(p·(n−1)) of the finite luminances (NaN/inf faces
  /// are skipped). An empty isEmitter span means "no emitters"; otherwise it must have one flag
  /// per face (std::invalid_argument if not). If the percentile luminance is 0 the brightest
  /// non-emitter face is used instead; with nothing positive (empty, all black) exposure is 1.
  /// The result is always finite. Throws InputError if percentile is outside [0, 1]. O(n).
  static DisplayMapping automatic(std::span<const Rgb> radiosity, std::span<const bool> isEmitter, double percentile = 0.95);

  /// sRGB-encoded 8-bit colour of a linear radiosity: round(255 · srgbEncode(exposure · B/π))
  /// per channel. Negative or NaN channels give 0, values above display 1 give 255.
  std::array<std::uint8_t, 3> toSrgb8(const Rgb& radiosity) const;

  /// The same mapping without 8-bit quantisation: sRGB-encoded values in [0, 1] per channel
  /// (for formats with float colours, e.g. OBJ vertex colours).
  std::array<double, 3> toSrgb(const Rgb& radiosity) const;
};

/// sRGB transfer curve (IEC 61966-2-1) of a linear value in [0, 1], clamped.
double srgbEncode(double linear);

}  // namespace radmesh
