// Light for a scene without editing its file: emission given per material name and a uniform
// sky around the scene (what --emission and --sky ask for), and the check that a scene is lit.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "core/rgb.h"
#include "scene/scene.h"

namespace radmesh {

/// A material made an emitter by name, as if its MTL said `Ke r g b`.
struct EmissionOverride {
  std::string material;  ///< the material's name as `usemtl` gives it (may be empty)
  Rgb radiance;          ///< emitted radiance Le, each channel in [0, kMaxLightValue]; E = π·Le
};

/// Light the user adds to a scene when reading it.
struct SceneLighting {
  /// Replaces the emission of the named materials (each name at most once).
  std::vector<EmissionOverride> emission;
  /// Scene::sky: the uniform environment's radiosity-equivalent B_sky (see Scene::sky), each
  /// channel in [0, kMaxLightValue]. Zero: no sky.
  Rgb sky;
};

/// Largest channel of an emission override's radiance or of the sky: MTL Ke's own limit (it
/// keeps every radiosity far inside the float range of the outputs).
inline constexpr double kMaxLightValue = 1e20;

/// What is wrong with a colour for a light (a channel negative, not finite or above
/// kMaxLightValue), empty when it is fine.
std::string lightValueProblem(const Rgb& value);

/// Applies lighting to a scene just read from `file`: sets the named materials' emission
/// (π·radiance) and Scene::sky. Throws SettingError("emission" / "sky") for a bad value or a
/// name given twice, InputError(file) for a name no face's material has (the message lists the
/// scene's materials). Cost O(materials · overrides).
void applyLighting(Scene& scene, const SceneLighting& lighting, const std::string& file);

/// Whether anything lights the scene: an emitting material used by a face, or a sky.
bool isLit(const Scene& scene);

/// What the "scene has no emitter" error says a user can do, naming both options.
std::string howToLight();

}  // namespace radmesh
