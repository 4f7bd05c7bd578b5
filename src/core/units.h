// Length units: the names a scene's `# radmesh units` line and the units settings accept.
#pragma once

#include <optional>
#include <span>
#include <string_view>

namespace radmesh {

/// A unit of length by its short name ("mm") and its size in metres (0.001).
struct LengthUnit {
  std::string_view name;
  double metres = 1;
};

/// Every unit radmesh knows, metres first: m, cm, mm, km, in, ft.
std::span<const LengthUnit> lengthUnits();
/// The unit with this short name, or nothing.
std::optional<LengthUnit> lengthUnitFromName(std::string_view name);

}  // namespace radmesh
