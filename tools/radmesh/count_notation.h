// Whole-number options given in exponent notation ("--rays 1e6"), as scripts and users write them.
#pragma once

#include <string>

namespace radmesh::cli {

/// "1e6" -> "1000000" when `text` is a number in exponent notation whose value is a whole number
/// in [0, 2^53] (so a double holds it exactly); every other text comes back unchanged, to be
/// parsed, and if need be refused, by the option itself ("1.5e0" stays and is refused as an
/// integer; "-1" and "20000" are untouched).
std::string expandCountNotation(const std::string& text);

}  // namespace radmesh::cli
