// Rgb: a linear RGB triple (radiosity, reflectance, power) with the arithmetic the solver needs.
#pragma once

#include <algorithm>

namespace radmesh {

/// Linear RGB triple. Units depend on use: radiosity [W/m²-like], reflectance [0,1), power.
struct Rgb {
  double r = 0, g = 0, b = 0;

  constexpr Rgb() = default;
  constexpr Rgb(double red, double green, double blue) : r(red), g(green), b(blue) {}
  /// Grey triple with all three channels equal to v.
  static constexpr Rgb grey(double v) { return {v, v, v}; }

  constexpr Rgb& operator+=(const Rgb& o) {
    r += o.r;
    g += o.g;
    b += o.b;
    return *this;
  }
  constexpr Rgb& operator-=(const Rgb& o) {
    r -= o.r;
    g -= o.g;
    b -= o.b;
    return *this;
  }
  constexpr Rgb& operator*=(double s) {
    r *= s;
    g *= s;
    b *= s;
    return *this;
  }
  friend constexpr Rgb operator+(Rgb a, const Rgb& o) { return a += o; }
  friend constexpr Rgb operator-(Rgb a, const Rgb& o) { return a -= o; }
  friend constexpr Rgb operator*(Rgb a, double s) { return a *= s; }
  friend constexpr Rgb operator*(double s, Rgb a) { return a *= s; }
  /// Channel-wise product (reflectance × irradiance).
  friend constexpr Rgb operator*(const Rgb& a, const Rgb& o) { return {a.r * o.r, a.g * o.g, a.b * o.b}; }
  friend constexpr bool operator==(const Rgb&, const Rgb&) = default;

  /// Largest channel: the scalar RenderPark and radmesh use for oracles and ray budgets.
  constexpr double maxComponent() const { return std::max({r, g, b}); }
  /// Rec. 709 luminance of a linear triple.
  constexpr double luminance() const { return 0.2126 * r + 0.7152 * g + 0.0722 * b; }
  constexpr double sum() const { return r + g + b; }
};

}  // namespace radmesh
