// The table of length units (see units.h).
#include "core/units.h"

namespace radmesh {

namespace {

// International inch and foot (exact by definition since 1959).
constexpr LengthUnit kUnits[] = {{"m", 1.0}, {"cm", 0.01}, {"mm", 0.001}, {"km", 1000.0}, {"in", 0.0254}, {"ft", 0.3048}};

}  // namespace

std::span<const LengthUnit> lengthUnits() { return kUnits; }

std::optional<LengthUnit> lengthUnitFromName(std::string_view name) {
  for (const LengthUnit& unit : kUnits)
    if (unit.name == name) return unit;
  return std::nullopt;
}

}  // namespace radmesh
