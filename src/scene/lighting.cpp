// Emission overrides by material name, the sky, and whether a scene is lit (see lighting.h).
#include "scene/lighting.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <set>

#include "core/error.h"

namespace radmesh {

namespace {

std::string quoted(const std::string& name) { return "'" + name + "'"; }

/// "'a', 'b', 'c'": at most a dozen names, then how many in all, so the message stays readable
/// for a model of a thousand materials.
std::string materialList(const std::vector<Material>& materials) {
  constexpr std::size_t kShown = 12;
  std::string list;
  for (std::size_t i = 0; i < materials.size() && i < kShown; ++i) list += (i ? ", " : "") + quoted(materials[i].name);
  if (materials.size() > kShown) list += ", ... (" + std::to_string(materials.size()) + " in all)";
  return list;
}

}  // namespace

std::string lightValueProblem(const Rgb& v) {
  for (const double c : {v.r, v.g, v.b}) {
    if (std::isfinite(c) && c >= 0 && c <= kMaxLightValue) continue;
    char text[96];
    std::snprintf(text, sizeof text, "must have each channel between 0 and 1e20 (got %g,%g,%g)", v.r, v.g, v.b);
    return text;
  }
  return {};
}

void applyLighting(Scene& scene, const SceneLighting& lighting, const std::string& file) {
  if (const std::string problem = lightValueProblem(lighting.sky); !problem.empty()) throw SettingError("sky", problem);
  std::set<std::string> seen;
  for (const EmissionOverride& o : lighting.emission) {
    if (const std::string problem = lightValueProblem(o.radiance); !problem.empty())
      throw SettingError("emission", "for " + quoted(o.material) + " " + problem);
    if (!seen.insert(o.material).second) throw SettingError("emission", "names material " + quoted(o.material) + " twice");
    auto it =
        std::find_if(scene.materials.begin(), scene.materials.end(), [&](const Material& m) { return m.name == o.material; });
    // Scene::materials holds exactly the materials faces use: a name missing there is a typo or
    // a material defined but never used, and either way the override would light nothing.
    if (it == scene.materials.end())
      throw InputError(file, 0,
                       "--emission names material " + quoted(o.material) +
                           ", but no face uses a material of that name; the scene's materials are " +
                           materialList(scene.materials));
    it->emission = o.radiance * std::numbers::pi;  // as MTL Ke: a Lambertian emitter's exitance is π·Le
  }
  scene.sky = lighting.sky;
}

bool isLit(const Scene& scene) {
  if (scene.sky.maxComponent() > 0) return true;
  return std::any_of(scene.patches.begin(), scene.patches.end(),
                     [&](const Patch& p) { return scene.materials[p.material].isEmitter(); });
}

std::string howToLight() {
  return "add 'Ke r g b' to a material some faces use, make one emit with --emission NAME=R,G,B, or light the scene "
         "from outside with --sky R,G,B (a uniform sky)";
}

}  // namespace radmesh
