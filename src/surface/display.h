// Display mapping: linear radiosity -> radiance -> one exposure -> tone curve -> sRGB 8-bit.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "core/rgb.h"
#include "surface/export_mesh.h"

namespace radmesh {

/// How display values above 1 (brighter than the exposure's white) are brought into [0, 1].
enum class ToneCurve {
  /// Hue-preserving (the default): the colour is scaled by shoulder(L)/L, L its luminance, so
  /// channel ratios are kept; a colour whose largest channel then comes close to 1 is
  /// desaturated toward its luminance through the same shoulder, keeping L and the hue. No
  /// channel reaches 1 for a finite input.
  Shoulder,
  /// Each channel clamped to [0, 1] on its own (radmesh's mapping before the shoulder): bright
  /// coloured surfaces shift hue (a red wall near the light turns orange) and flatten.
  Clip,
};

/// The names the settings use, in the order of the enum: "shoulder", "clip".
std::span<const std::string_view> toneCurveNames();
/// The name of a curve ("shoulder", "clip").
std::string_view toneCurveName(ToneCurve curve);
/// The curve of a name, or nothing for an unknown name.
std::optional<ToneCurve> toneCurveFromName(std::string_view name);

/// Where the shoulder leaves the identity: below it, display values are kept exactly. Chosen by
/// measurement: with the automatic exposure, knee 0.6 left 1.4 % of the Cornell box's
/// non-emitter area at an 8-bit 255 (the yellow-lit floor under the light, whose luminance
/// comes so close to 1 that desaturation has no headroom left), 0.5 left 0.5 % (cube room: 0
/// for both).
inline constexpr double kShoulderKnee = 0.5;

/// The shoulder curve on x >= 0: x itself up to kShoulderKnee = k, then
/// k + (1 − k)·y/(1 + y) with y = (x − k)/(1 − k). Continuous with a continuous slope (1 at the
/// knee from both sides), strictly increasing, below 1 for every finite x, and tends to 1:
/// 1 − s(x) = (1 − k)²/(x + 1 − 2k), so a grey needs x > 56 to reach the 8-bit 255
/// (linear 0.99554). Negative and NaN give 0, +inf gives 1.
double shoulder(double x);

/// One exposure for the whole scene and a tone curve: display value = curve(exposure · B / π),
/// then sRGB.
struct DisplayMapping {
  double exposure = 1;
  ToneCurve curve = ToneCurve::Shoulder;

  /// Automatic exposure: maps the given percentile (0..1) of non-emitter radiance luminance
  /// to display value 1 (before the tone curve; the result has the default curve).
  /// radiosity and emitter flags are per face; area weights ignored.
  /// The percentile is the nearest rank round(p·(n−1)) of the finite luminances (NaN/inf faces
  /// are skipped). An empty isEmitter span means "no emitters"; otherwise it must have one flag
  /// per face (std::invalid_argument if not). If the percentile luminance is 0 the brightest
  /// non-emitter face is used instead; with nothing positive (empty, all black) exposure is 1.
  /// The result is always finite. Throws InputError if percentile is outside [0, 1]. O(n).
  static DisplayMapping automatic(std::span<const Rgb> radiosity, std::span<const bool> isEmitter, double percentile = 0.95);

  /// Linear display values in [0, 1] of a linear radiosity: the curve applied to
  /// exposure · B/π. Negative or NaN channels count as 0. What glTF's linear COLOR_0 holds.
  std::array<double, 3> toLinear(const Rgb& radiosity) const;

  /// sRGB-encoded 8-bit colour: round(255 · srgbEncode(toLinear(B))) per channel.
  std::array<std::uint8_t, 3> toSrgb8(const Rgb& radiosity) const;

  /// The same mapping without 8-bit quantisation: sRGB-encoded values in [0, 1] per channel
  /// (for formats with float colours, e.g. OBJ vertex colours).
  std::array<double, 3> toSrgb(const Rgb& radiosity) const;
};

/// sRGB transfer curve (IEC 61966-2-1) of a linear value in [0, 1], clamped.
double srgbEncode(double linear);

/// The fraction of the non-emitter area whose 8-bit face colour (display.toSrgb8 of the face
/// radiosity) has a channel at 255, i.e. is clipped or at the edge of the gamut: the
/// area of such faces over the area of all non-emitter faces (polygon areas from the positions,
/// so T-vertices change nothing). isEmitter: one flag per face, or empty for "no emitters"
/// (std::invalid_argument otherwise). 0 when there is no non-emitter area. The mesh must be
/// consistent (detail::checkExportMesh). Cost O(face corners).
double clippedAreaFraction(const ExportMesh& mesh, std::span<const bool> isEmitter, const DisplayMapping& display);

}  // namespace radmesh
