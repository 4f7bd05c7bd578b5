// Scene-wide quantities: total area and the strongest emitter's power (the scale for ε).
#include "scene/scene.h"

#include <algorithm>

namespace radmesh {

void moveNearOrigin(Scene& scene) {
  if (scene.positions.empty()) return;
  Vec3 lo = scene.positions.front(), hi = lo;
  for (const Vec3& p : scene.positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Vec3 centre = 0.5 * (lo + hi);
  if (!(centre.norm() > (hi - lo).norm())) return;
  for (Vec3& p : scene.positions) p -= centre;
  for (Camera& c : scene.cameras) c.position -= centre;
  scene.origin += centre;
}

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
