// Tests of the display mapping: sRGB curve values, 8-bit rounding, automatic exposure.
#include "surface/display.h"

#include <gtest/gtest.h>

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
  const DisplayMapping display{kPi};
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
  const DisplayMapping display{kPi};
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
  EXPECT_EQ(DisplayMapping{}.toSrgb8(Rgb::grey(kPi))[0], 255);
  EXPECT_EQ(DisplayMapping{}.toSrgb8(Rgb::grey(kPi * 0.5))[0], 188);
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
  const auto display = DisplayMapping::automatic(radiosity, std::span<const bool>(isEmitter.get(), kFaces), 0.95);
  // Grey luminance is 0.2126v + 0.7152v + 0.0722v, equal to v within a few ulp.
  EXPECT_NEAR(display.exposure, 1.0 / 95.0, 1e-14);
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

}  // namespace
}  // namespace radmesh
