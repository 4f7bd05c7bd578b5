// Rules every scene reader shares: the default material, the reflectance clamp, coordinate and area limits.
#pragma once

#include "core/rgb.h"

namespace radmesh {

/// Reflectance of the default material, grey, no emission. Faces without a usable material (no
/// usemtl before them, a name no library defines, a mesh without a material) get it: mid grey
/// neither darkens nor brightens the interreflection much, so the lighting of an unfinished
/// model still looks plausible.
inline constexpr double kDefaultReflectance = 0.5;
/// Name of that default material (what --emission names it by).
inline constexpr const char* kDefaultMaterialName = "radmesh-default";

/// What a reflectance channel >= 1 becomes. Exporters write white as 1 (MTL Kd 1 1 1, glTF's
/// default base colour), which would not absorb: the solution of B = E + ρ·F·B diverges for
/// ρ = 1 in a closed scene. 0.95 is a bright white paint's reflectance and bounds the
/// interreflection gain 1/(1 - ρ) by 20. Values in [0.95, 1) stay as written.
inline constexpr double kMaxReflectance = 0.95;

/// Largest |coordinate| a scene position may have: it keeps areas (<= ~1e31), squared distances
/// and A·E in double range and positions within the PLY's float range (3.4e38, which a scene
/// scaled by 1e40 exceeds).
inline constexpr double kMaxCoordinate = 1e15;
/// A face whose area is at most this × its diameter² is degenerate (relative, so it does not
/// depend on the units) and is skipped.
inline constexpr double kDegenerateArea = 1e-12;

/// ρ with every channel >= 1 replaced by kMaxReflectance; `clamped` tells whether any was.
inline Rgb clampedReflectance(const Rgb& rho, bool& clamped) {
  auto clamp = [&](double c) {
    if (c < 1) return c;
    clamped = true;
    return kMaxReflectance;
  };
  return {clamp(rho.r), clamp(rho.g), clamp(rho.b)};
}

}  // namespace radmesh
