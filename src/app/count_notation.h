// Whole-number options given in exponent notation ("--rays 1e6"), as scripts and users write them.
#pragma once

#include <cmath>
#include <string>

namespace radmesh::app {

/// True when x is a whole number a double holds exactly: finite, integral, |x| <= 2^53 (beyond it
/// not every whole number is a double, so "the integer it names" is no longer one number).
inline bool isExactWholeNumber(double x) {
  constexpr double kExact = 9007199254740992.0;  // 2^53
  return std::isfinite(x) && x == std::floor(x) && std::fabs(x) <= kExact;
}

/// "1e6" -> "1000000" when `text` is a number in exponent notation whose value is a whole number
/// >= 0 that a double holds exactly (isExactWholeNumber); every other text comes back unchanged, to be
/// parsed, and if need be refused, by the option itself ("1.5e0" stays and is refused as an
/// integer; "-1" and "20000" are untouched).
std::string expandCountNotation(const std::string& text);

}  // namespace radmesh::app
