// Scene-wide quantities: total area and the strongest emitter's power (the scale for ε).
#include "scene/scene.h"

#include <algorithm>

namespace radmesh {

double Scene::totalArea() const {
  double sum = 0;
  for (const Patch& p : patches) sum += p.area;
  return sum;
}

double Scene::strongestEmitterPower() const {
  double best = 0;
  for (const Patch& p : patches) {
    const Material& m = materials[p.material];
    if (m.isEmitter()) best = std::max(best, (m.emission * p.area).maxComponent());
  }
  return best;
}

double Scene::strongestEmitterRadiosity() const {
  double bestPower = 0, radiosity = 0;
  for (const Patch& p : patches) {
    const Rgb& e = materials[p.material].emission;
    if ((e * p.area).maxComponent() > bestPower) {
      bestPower = (e * p.area).maxComponent();
      radiosity = e.maxComponent();
    }
  }
  return radiosity;
}

}  // namespace radmesh
