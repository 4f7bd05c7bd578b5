// Sky irradiance of elements by escaping rays, and the sources' scale for ε (see sky.h).
#include "solver/sky.h"

#include <algorithm>
#include <array>
#include <limits>
#include <numeric>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/random.h"
#include "core/sampling.h"

namespace radmesh::solver_detail {

namespace {
/// Salt of the sky's random streams, apart from every other stream of the solvers ("sky").
constexpr std::uint64_t kSkyStream = 0x736B79ull;
}  // namespace

SkyLight::SkyLight(const RadiosityMesh& mesh, const Visibility& visibility, const SolverOptions& options)
    : mesh_(mesh),
      visibility_(visibility),
      sky_(mesh.scene().sky),
      raysPerElement_(options.skyRays),
      seed_(options.seed),
      active_(mesh.scene().sky.maxComponent() > 0) {
  if (!active_) return;
  // A ray escapes when nothing blocks it out to a point beyond the scene: twice the bounding
  // box's diagonal from any point inside the box is outside it.
  Vec3 low = Vec3::Constant(std::numeric_limits<double>::infinity()), high = -low;
  for (const Vec3& p : mesh.scene().positions) {
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  }
  const double diagonal = (high - low).norm();
  reach_ = diagonal > 0 ? 2 * diagonal : 1;
}

Rgb SkyLight::estimateOne(ElementId e) const {
  const Vec3& n = mesh_.normal(e);
  // Escape tests as shadow rays in 16-wide packets (Visibility::visible), several times
  // faster than one closest hit each: only whether something is hit matters.
  constexpr int kChunk = 256;
  std::array<Segment, kChunk> segments;
  std::array<std::uint8_t, kChunk> open;
  int escaped = 0;
  for (int first = 0; first < raysPerElement_; first += kChunk) {
    const int count = std::min(kChunk, raysPerElement_ - first);
    for (int k = 0; k < count; ++k) {
      RandomStream rng(seed_ ^ kSkyStream, e, static_cast<std::uint64_t>(first + k));
      const double u1 = rng.uniform(), u2 = rng.uniform();
      const Vec3 origin = mesh_.samplePoint(e, u1, u2);
      const double d1 = rng.uniform(), d2 = rng.uniform();
      const Vec3 direction = cosineDirection(n, d1, d2);
      segments[k] = {origin, n, origin + reach_ * direction, -direction};
    }
    visibility_.visible(std::span(segments.data(), count), std::span(open.data(), count));
    for (int k = 0; k < count; ++k) escaped += open[k];
  }
  return sky_ * (static_cast<double>(escaped) / raysPerElement_);
}

void SkyLight::estimate(std::span<const ElementId> elements, std::vector<Rgb>& irradiance) {
  if (irradiance.size() < mesh_.elementCount()) irradiance.resize(mesh_.elementCount());
  if (!active_ || elements.empty()) return;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, elements.size(), 4), [&](const auto& range) {
    for (std::size_t k = range.begin(); k != range.end(); ++k) irradiance[elements[k]] = estimateOne(elements[k]);
  });
  rays_ += static_cast<std::uint64_t>(elements.size()) * static_cast<std::uint64_t>(raysPerElement_);
}

SourceScale strongestSource(const RadiosityMesh& mesh, std::span<const Rgb> skyIrradiance) {
  // The scene's patch areas, as Scene::strongestEmitterPower() takes them, so that without a
  // sky the threshold is bit for bit what it was.
  const Scene& scene = mesh.scene();
  SourceScale best;
  for (std::uint32_t p = 0; p < scene.patches.size(); ++p) {
    const Patch& patch = scene.patches[p];
    const Material& m = scene.materials[patch.material];
    Rgb source = m.emission;
    if (!skyIrradiance.empty()) source += m.reflectance * skyIrradiance[mesh.topElement(p)];
    const double power = (source * patch.area).maxComponent();
    if (power > best.power) best = {power, source.maxComponent()};
  }
  return best;
}

void SkyLight::estimateAll(std::vector<Rgb>& irradiance) {
  std::vector<ElementId> all(mesh_.elementCount());
  std::iota(all.begin(), all.end(), ElementId{0});
  estimate(all, irradiance);
}

}  // namespace radmesh::solver_detail
