// Tests of the display mapping: sRGB curve values, 8-bit rounding, automatic exposure, the tone
// curves (shoulder and clip) and the clipped-area measure.
#include "surface/display.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "core/error.h"

namespace radmesh {
namespace {

constexpr double kPi = std::numbers::pi;

// Inverse sRGB curve written here from the standard, independent of the code under test.
double srgbDecode(double encoded) { return encoded <= 0.04045 ? encoded / 12.92 : std::pow((encoded + 0.055) / 1.055, 2.4); }

TEST(SrgbEncode, KnownValues) {
  EXPECT_EQ(srgbEncode(0.0), 0.0);
  // 1.055 · 1 − 0.055 = 1 up to one rounding of each operation (~2 ulp).
  EXPECT_NEAR(srgbEncode(1.0), 1.0, 4 * std::numeric_limits<double>::epsilon());
  // 1.055 · 0.5^(1/2.4) − 0.055, evaluated in extended precision elsewhere.
  EXPECT_NEAR(srgbEncode(0.5), 0.7353569830524495, 1e-15);
  // Linear toe: exactly 12.92 · x.
  EXPECT_DOUBLE_EQ(srgbEncode(0.001), 0.01292);
}

TEST(SrgbEncode, ClampsAndRejectsNaN) {
  EXPECT_EQ(srgbEncode(-0.5), 0.0);
  EXPECT_EQ(srgbEncode(-std::numeric_limits<double>::infinity()), 0.0);
  EXPECT_EQ(srgbEncode(std::numeric_limits<double>::quiet_NaN()), 0.0);
  EXPECT_EQ(srgbEncode(2.0), 1.0);
  EXPECT_EQ(srgbEncode(std::numeric_limits<double>::infinity()), 1.0);
}

TEST(SrgbEncode, ContinuousAtTheBoundary) {
  // The standard's rounded constants make the two pieces meet at 0.0031308 only to within
  // 12.92·0.0031308 − (1.055·0.0031308^(1/2.4) − 0.055) = 2.85e-8; the slope there is 12.92, so
  // one ulp either side adds ~1e-17. A wrong threshold or constant would jump by >1e-3.
  const double t = 0.0031308;
  const double below = srgbEncode(std::nextafter(t, 0.0));
  const double above = srgbEncode(std::nextafter(t, 1.0));
  EXPECT_NEAR(below, above, 1e-7);
  EXPECT_NEAR(srgbEncode(t), 0.040449936, 1e-7);
}

TEST(SrgbEncode, MonotoneOnAFineGrid) {
  double previous = srgbEncode(0.0);
  for (int i = 1; i <= 100000; ++i) {
    const double value = srgbEncode(i / 100000.0);
    ASSERT_GE(value, previous) << "at " << i / 100000.0;
    previous = value;
  }
}

TEST(DisplayMapping, ToSrgb8RoundsToNearest) {
  // exposure π makes the display value equal to B. For each byte k, inputs whose encoded value
  // is k + 0.4 and k + 0.6 (in units of 1/255) must round to k and k + 1; truncation would
  // give k for both. The margin 0.1/255 dwarfs the round-trip error of srgbDecode (~1e-15).
  const DisplayMapping display{kPi, ToneCurve::Clip};
  for (int k = 0; k < 255; ++k) {
    const double low = srgbDecode((k + 0.4) / 255.0);
    const double high = srgbDecode((k + 0.6) / 255.0);
    const auto lowBytes = display.toSrgb8(Rgb{low, low, low});
    const auto highBytes = display.toSrgb8(Rgb{low, high, high});
    ASSERT_EQ(lowBytes[0], k);
    ASSERT_EQ(highBytes[1], k + 1);
    ASSERT_EQ(highBytes[2], k + 1);
  }
}

TEST(DisplayMapping, ToSrgb8ChannelsAndLimits) {
  const DisplayMapping display{kPi, ToneCurve::Clip};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto bytes = display.toSrgb8(Rgb{1.0, 0.5, 0.0});
  EXPECT_EQ(bytes[0], 255);
  EXPECT_EQ(bytes[1], 188);  // 255 · 0.7353569830524495 = 187.52
  EXPECT_EQ(bytes[2], 0);
  const auto odd = display.toSrgb8(Rgb{nan, -3.0, 1e300});
  EXPECT_EQ(odd[0], 0);
  EXPECT_EQ(odd[1], 0);
  EXPECT_EQ(odd[2], 255);
  // Radiance is B/π: with exposure 1, B = π gives display value 1.
  const DisplayMapping clip{1, ToneCurve::Clip};
  EXPECT_EQ(clip.toSrgb8(Rgb::grey(kPi))[0], 255);
  EXPECT_EQ(clip.toSrgb8(Rgb::grey(kPi * 0.5))[0], 188);
}

TEST(DisplayMapping, AutomaticMapsThePercentileTo255) {
  // Faces with radiance luminance 1..100 (B = π·i, grey), shuffled; plus emitters far brighter
  // that must be ignored. Nearest rank round(0.95·99) = 94 → the 95th value, luminance 95.
  // std::vector<bool> is not contiguous, so the flags live in a plain bool array.
  constexpr std::size_t kFaces = 110;
  std::vector<Rgb> radiosity;
  const auto isEmitter = std::make_unique<bool[]>(kFaces);
  for (int i = 0; i < 100; ++i) {
    const int value = (i * 37) % 100 + 1;  // 37 is coprime with 100: a permutation of 1..100
    radiosity.push_back(Rgb::grey(kPi * value));
    if (i % 10 == 0) {
      isEmitter[radiosity.size()] = true;
      radiosity.push_back(Rgb::grey(kPi * 1e6));
    }
  }
  ASSERT_EQ(radiosity.size(), kFaces);
  DisplayMapping display = DisplayMapping::automatic(radiosity, std::span<const bool>(isEmitter.get(), kFaces), 0.95);
  // Grey luminance is 0.2126v + 0.7152v + 0.0722v, equal to v within a few ulp.
  EXPECT_NEAR(display.exposure, 1.0 / 95.0, 1e-14);
  // The default curve is the shoulder: the percentile's display value 1 becomes s(1) = 0.75,
  // 255 · srgb(0.75) = 255 · 0.88082 = 224.6 → 225.
  EXPECT_EQ(display.curve, ToneCurve::Shoulder);
  EXPECT_EQ(display.toSrgb8(Rgb::grey(kPi * 95))[0], 225);
  display.curve = ToneCurve::Clip;
  EXPECT_EQ(display.toSrgb8(Rgb::grey(kPi * 95))[0], 255);
  // The next rank down is 94/95 of full scale: 255 · srgb(0.98947) = 253.8 → 254, not 255.
  EXPECT_EQ(display.toSrgb8(Rgb::grey(kPi * 94))[0], 254);
}

TEST(DisplayMapping, AutomaticUsesLuminanceNotMaxChannel) {
  // One pure green face: luminance 0.7152 · B/π with B = π.
  const std::vector<Rgb> radiosity{Rgb{0, kPi, 0}};
  const auto display = DisplayMapping::automatic(radiosity, {}, 0.5);
  EXPECT_NEAR(display.exposure, 1.0 / 0.7152, 1e-12);
}

TEST(DisplayMapping, AutomaticFallbacksAreFinite) {
  EXPECT_EQ(DisplayMapping::automatic({}, {}).exposure, 1.0);
  const std::vector<Rgb> black(10, Rgb{});
  EXPECT_EQ(DisplayMapping::automatic(black, {}).exposure, 1.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Rgb> broken{Rgb::grey(nan), Rgb::grey(std::numeric_limits<double>::infinity())};
  EXPECT_EQ(DisplayMapping::automatic(broken, {}).exposure, 1.0);
  // Only emitters: nothing to measure.
  const std::vector<Rgb> lights{Rgb::grey(10)};
  const bool yes[] = {true};
  EXPECT_EQ(DisplayMapping::automatic(lights, yes).exposure, 1.0);
  // Denormal radiance: 1/reference overflows to inf, so exposure stays 1.
  const std::vector<Rgb> tiny{Rgb::grey(1e-320)};
  EXPECT_TRUE(std::isfinite(DisplayMapping::automatic(tiny, {}).exposure));
  // Mostly black scene with one lit face: the percentile is 0, the brightest face is used.
  std::vector<Rgb> mostlyBlack(99, Rgb{});
  mostlyBlack.push_back(Rgb::grey(2 * kPi));
  EXPECT_NEAR(DisplayMapping::automatic(mostlyBlack, {}).exposure, 0.5, 1e-14);
  // NaN faces are skipped, not ranked.
  const std::vector<Rgb> mixed{Rgb::grey(nan), Rgb::grey(kPi * 4)};
  EXPECT_NEAR(DisplayMapping::automatic(mixed, {}, 1.0).exposure, 0.25, 1e-14);
}

TEST(DisplayMapping, AutomaticRejectsBadArguments) {
  const std::vector<Rgb> radiosity{Rgb::grey(1), Rgb::grey(2)};
  EXPECT_THROW(DisplayMapping::automatic(radiosity, {}, 1.5), InputError);
  EXPECT_THROW(DisplayMapping::automatic(radiosity, {}, -0.1), InputError);
  EXPECT_THROW(DisplayMapping::automatic(radiosity, {}, std::numeric_limits<double>::quiet_NaN()), InputError);
  const bool oneFlag[] = {false};
  EXPECT_THROW(DisplayMapping::automatic(radiosity, oneFlag), std::invalid_argument);
  try {
    DisplayMapping::automatic(radiosity, {}, 2.0);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("between 0 and 1"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// Tone curves

constexpr double kKnee = kShoulderKnee;

TEST(Shoulder, IdentityBelowTheKneeAndClosedFormAbove) {
  for (double x : {0.0, 1e-9, 0.1, 0.25, kKnee}) EXPECT_EQ(shoulder(x), x);
  // y = (x − k)/(1 − k) and s = k + (1 − k)·y/(1 + y); with k = 0.5: s(1) = 0.75, s(2) = 0.875.
  ASSERT_EQ(kKnee, 0.5) << "the closed-form values below assume the knee 0.5";
  EXPECT_NEAR(shoulder(1.0), 0.75, 1e-15);
  EXPECT_NEAR(shoulder(2.0), 0.875, 1e-15);
  // 1 − s(x) = (1 − k)²/(x + 1 − 2k) = 0.25/x for k = 0.5: the tail approaches 1 without
  // reaching it. s is a double near 1, so 1 − s is exact only to 1 ulp of 1 (2.2e-16) plus the
  // rounding of s itself (another ulp).
  for (double x : {3.0, 56.0, 1e3, 1e6}) EXPECT_NEAR(1 - shoulder(x), 0.25 / x, 4.5e-16) << x;
  EXPECT_LT(shoulder(1e6), 1.0);
}

TEST(Shoulder, MonotoneBoundedAndDefinedEverywhere) {
  double previous = shoulder(0.0);
  for (int i = 1; i <= 200000; ++i) {
    const double x = i * 1e-4;  // 0 .. 20
    const double value = shoulder(x);
    ASSERT_GT(value, previous) << "at " << x;  // strictly increasing
    ASSERT_LT(value, 1.0) << "at " << x;
    ASSERT_LE(value, x) << "at " << x;  // never brightens
    previous = value;
  }
  EXPECT_EQ(shoulder(-1.0), 0.0);
  EXPECT_EQ(shoulder(std::numeric_limits<double>::quiet_NaN()), 0.0);
  EXPECT_EQ(shoulder(std::numeric_limits<double>::infinity()), 1.0);
  EXPECT_LE(shoulder(std::numeric_limits<double>::max()), 1.0);
}

TEST(Shoulder, ContinuousWithAContinuousSlopeAtTheKnee) {
  // Value: the pieces meet exactly (y = 0 gives k).
  EXPECT_NEAR(shoulder(std::nextafter(kKnee, 1.0)), kKnee, 1e-15);
  // Slope: one-sided differences of step h either side. Above the knee s'' = −2/((1−k)(1+y)³),
  // at most 2/(1−k) = 4 in magnitude, so a difference quotient is off the slope at the knee by at
  // most 4·h/2 = 2e-6 for h = 1e-6, plus rounding ~1e-16/h = 1e-10; below, the slope is exactly
  // 1. A kink (e.g. the tail scaled by 1 instead of 1 − k) would give a slope of 2 above.
  const double h = 1e-6;
  const double below = (shoulder(kKnee) - shoulder(kKnee - h)) / h;
  const double above = (shoulder(kKnee + h) - shoulder(kKnee)) / h;
  EXPECT_NEAR(below, 1.0, 1e-9);
  EXPECT_NEAR(above, 1.0, 3e-6);
}

TEST(ToneCurve, NamesRoundTrip) {
  ASSERT_EQ(toneCurveNames().size(), 2u);
  for (ToneCurve c : {ToneCurve::Shoulder, ToneCurve::Clip}) EXPECT_EQ(toneCurveFromName(toneCurveName(c)), c);
  EXPECT_EQ(toneCurveName(ToneCurve::Shoulder), "shoulder");
  EXPECT_EQ(toneCurveName(ToneCurve::Clip), "clip");
  EXPECT_FALSE(toneCurveFromName("reinhard").has_value());
  EXPECT_EQ(DisplayMapping{}.curve, ToneCurve::Shoulder);
}

// Display values (exposure π: display = B) with a spread of hues and brightnesses: grey, the
// Cornell box's red and green walls lit by its yellowish light, pure primaries, near-black.
std::vector<Rgb> testColours() {
  std::vector<Rgb> colours;
  const Rgb hues[] = {{1, 1, 1}, {0.63, 0.065, 0.05}, {0.14, 0.45, 0.09}, {1, 0.7, 0.24}, {1, 0, 0},
                      {0, 1, 0}, {0, 0, 1},           {0.2, 0.5, 0.9},    {0.9, 0.9, 0.1}};
  for (const Rgb& hue : hues)
    for (double level = 1e-3; level < 200; level *= 1.07) colours.push_back(hue * (level / hue.luminance()));
  return colours;
}

TEST(DisplayMapping, ShoulderKeepsLuminanceThroughTheCurveAndNoChannelReaches1) {
  const DisplayMapping display{kPi, ToneCurve::Shoulder};
  for (const Rgb& d : testColours()) {
    const auto c = display.toLinear(d);
    const double luminance = Rgb(c[0], c[1], c[2]).luminance();
    // Scaling and desaturating toward grey both keep the luminance exactly up to rounding (a few
    // ulp of values below 1).
    ASSERT_NEAR(luminance, shoulder(d.luminance()), 1e-14) << d.r << " " << d.g << " " << d.b;
    for (double v : c) {
      ASSERT_GE(v, 0.0);
      ASSERT_LT(v, 1.0) << d.r << " " << d.g << " " << d.b;
    }
  }
}

TEST(DisplayMapping, ShoulderPreservesChannelRatiosWhereItDoesNotDesaturate) {
  // Where the scaled colour's largest channel stays within the knee of the headroom above grey,
  // u = (max − grey)/(1 − grey) ≤ k (computed here from the definition), the mapping is the
  // scale factor s(L)/L alone: every channel ratio is kept to rounding (1e-12 relative).
  const DisplayMapping display{kPi, ToneCurve::Shoulder};
  int kept = 0, desaturated = 0;
  for (const Rgb& d : testColours()) {
    const double grey = shoulder(d.luminance());
    const double largest = d.maxComponent() * grey / d.luminance();
    const auto c = display.toLinear(d);
    const double scale = grey / d.luminance();
    if ((largest - grey) / (1 - grey) <= kKnee) {
      ++kept;
      EXPECT_NEAR(c[0], d.r * scale, 1e-12 * (1 + d.r * scale));
      EXPECT_NEAR(c[1], d.g * scale, 1e-12 * (1 + d.g * scale));
      EXPECT_NEAR(c[2], d.b * scale, 1e-12 * (1 + d.b * scale));
    } else {
      ++desaturated;
      // Desaturated toward grey along a straight line: c − grey is a positive multiple t < 1 of
      // the scaled colour minus grey, the same t for every channel (the hue angle is kept).
      const double scaled[3] = {d.r * scale, d.g * scale, d.b * scale};
      int reference = 0;
      for (int i = 1; i < 3; ++i)
        if (std::fabs(scaled[i] - grey) > std::fabs(scaled[reference] - grey)) reference = i;
      const double t = (c[reference] - grey) / (scaled[reference] - grey);
      EXPECT_GT(t, 0.0);
      EXPECT_LT(t, 1.0);
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(c[i] - grey, t * (scaled[i] - grey), 1e-12);
    }
  }
  // Both branches ran (a test over colours that never desaturate would prove half).
  EXPECT_GT(kept, 100);
  EXPECT_GT(desaturated, 100);
}

TEST(DisplayMapping, ShoulderIsContinuousInExposure) {
  // A sweep of exposure in relative steps of 1e-5 across the luminance knee, the desaturation
  // knee and far beyond, for the red wall's colour (channel ratios up to 3.4 times its luminance).
  // Every piece is Lipschitz in log-exposure: the scale factor and the desaturation both have
  // slopes of order max/L · 1/(1 − grey) ≤ 3.4 · 1/(1 − 0.99) ≈ 340 over this range (grey stays
  // below 0.99 up to display luminance 25), so one step moves a channel by at most ~3.4e-3. A jump
  // at a knee (t = s(u) instead of s(u)/u) would move it by more than 0.1.
  const Rgb red{0.63, 0.065, 0.05};
  std::array<double, 3> previous = DisplayMapping{0.01 * kPi / red.luminance(), ToneCurve::Shoulder}.toLinear(red);
  double largestStep = 0;
  for (double level = 0.01; level < 25; level *= 1 + 1e-5) {
    const auto c = DisplayMapping{level * kPi / red.luminance(), ToneCurve::Shoulder}.toLinear(red);
    for (int i = 0; i < 3; ++i) largestStep = std::max(largestStep, std::fabs(c[i] - previous[i]));
    previous = c;
  }
  EXPECT_LT(largestStep, 3.4e-3);
}

TEST(DisplayMapping, ClipGivesTheMappingOfBeforeTheToneCurve) {
  // The mapping radmesh had before (and its glTF writer's): per channel srgbEncode(exposure·B/π),
  // which clamps; linear min(max(exposure·B/π, 0), 1) with NaN as 0.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double exposure : {0.3, 1.0, kPi, 17.0}) {
    const DisplayMapping clip{exposure, ToneCurve::Clip};
    std::vector<Rgb> colours = testColours();
    colours.push_back(Rgb(nan, -2, std::numeric_limits<double>::infinity()));
    for (const Rgb& b : colours) {
      const auto bytes = clip.toSrgb8(b);
      const auto linear = clip.toLinear(b);
      const double channels[3] = {b.r, b.g, b.b};
      for (int i = 0; i < 3; ++i) {
        const double v = exposure / kPi * channels[i];
        ASSERT_EQ(bytes[i], std::lround(255 * srgbEncode(v)));
        ASSERT_EQ(linear[i], std::isnan(v) || v < 0 ? 0.0 : std::min(v, 1.0));
      }
    }
  }
}

TEST(DisplayMapping, ShoulderHandlesDegenerateInputs) {
  const DisplayMapping display{1.0, ToneCurve::Shoulder};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(display.toLinear(Rgb{}), (std::array<double, 3>{0, 0, 0}));
  EXPECT_EQ(display.toLinear(Rgb(nan, -1, 0)), (std::array<double, 3>{0, 0, 0}));
  EXPECT_EQ(display.toLinear(Rgb(inf, 0, 0)), (std::array<double, 3>{1, 1, 1}));
  EXPECT_EQ(display.toSrgb8(Rgb(1e300, 1e300, 1e300)), (std::array<std::uint8_t, 3>{255, 255, 255}));
  // A NaN channel beside real ones counts as 0, as clip does: pure red of the same red value.
  EXPECT_EQ(display.toLinear(Rgb(2, nan, 0)), display.toLinear(Rgb(2, 0, 0)));
}

// ---------------------------------------------------------------------------------------------
// clippedAreaFraction

// Face 0: unit square at z = 0 with a T-vertex on its bottom edge (5 corners, area 1); face 1:
// right triangle of legs 2 and 2 (area 2); face 2: a 2 × 2 square (area 4), the emitter.
ExportMesh clippedAreaMesh(const Rgb& bright, const Rgb& dim) {
  ExportMesh m;
  m.positions = {Vec3(0, 0, 0), Vec3(0.5, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0), Vec3(2, 0, 0),
                 Vec3(4, 0, 0), Vec3(2, 2, 0),   Vec3(0, 0, 1), Vec3(2, 0, 1), Vec3(2, 2, 1), Vec3(0, 2, 1)};
  m.vertexRadiosity.assign(m.positions.size(), dim);
  m.faceVertices = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11};
  m.faceStart = {0, 5, 8, 12};
  m.faceRadiosity = {bright, dim, bright};
  return m;
}

TEST(ClippedAreaFraction, AreaOfFacesWithAChannelAt255OverNonEmitterArea) {
  // Exposure π: display value = B. bright = (2, 0.5, 0.1) clips red under clip; the shoulder
  // keeps it below 255 (L = 0.7855 → grey 0.61, largest channel ~0.93). dim is far from 1.
  const Rgb bright(2, 0.5, 0.1), dim(0.1, 0.1, 0.1);
  const ExportMesh mesh = clippedAreaMesh(bright, dim);
  const bool emitter[] = {false, false, true};
  const DisplayMapping clip{kPi, ToneCurve::Clip}, shoulderMapping{kPi, ToneCurve::Shoulder};
  ASSERT_EQ(clip.toSrgb8(bright)[0], 255);
  ASSERT_LT(shoulderMapping.toSrgb8(bright)[0], 255);
  // Clip: face 0 (area 1) of the non-emitter area 1 + 2.
  EXPECT_NEAR(clippedAreaFraction(mesh, emitter, clip), 1.0 / 3.0, 1e-15);
  EXPECT_EQ(clippedAreaFraction(mesh, emitter, shoulderMapping), 0.0);
  // No emitter flags: the emitter counts too, (1 + 4)/(1 + 2 + 4).
  EXPECT_NEAR(clippedAreaFraction(mesh, {}, clip), 5.0 / 7.0, 1e-15);
  // Beyond the shoulder's reach a grey of display value 1000 is at 255 even so (1 − 0.25/1000
  // is above 254.5/255 in sRGB): counted.
  EXPECT_NEAR(clippedAreaFraction(clippedAreaMesh(Rgb::grey(1000), dim), emitter, shoulderMapping), 1.0 / 3.0, 1e-15);
  // Only emitters: no area to measure.
  const bool allEmitters[] = {true, true, true};
  EXPECT_EQ(clippedAreaFraction(mesh, allEmitters, clip), 0.0);
  const bool twoFlags[] = {false, true};
  EXPECT_THROW(clippedAreaFraction(mesh, twoFlags, clip), std::invalid_argument);
  ExportMesh broken = mesh;
  broken.faceRadiosity.pop_back();
  EXPECT_THROW(clippedAreaFraction(broken, emitter, clip), std::runtime_error);
}

}  // namespace
}  // namespace radmesh
