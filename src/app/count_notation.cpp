// Exponent notation for whole-number options: "2e5" becomes "200000" before CLI11 parses it.
#include "app/count_notation.h"

#include <charconv>
#include <cstdio>

namespace radmesh::app {

std::string expandCountNotation(const std::string& text) {
  if (text.find_first_of("eE") == std::string::npos) return text;
  double value = 0;
  const char* end = text.data() + text.size();
  const auto [stop, error] = std::from_chars(text.data(), end, value, std::chars_format::scientific);
  if (error != std::errc() || stop != end || !(value >= 0) || !isExactWholeNumber(value)) return text;
  char digits[32];
  std::snprintf(digits, sizeof digits, "%.0f", value);
  return digits;
}

}  // namespace radmesh::app
