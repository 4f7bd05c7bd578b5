// The sky (Scene::sky) as a first-bounce source for both solvers: each element's sky irradiance
// H_sky, estimated by the fraction of cosine-distributed rays from the element that escape.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/rgb.h"
#include "mesh/radiosity_mesh.h"
#include "solver/options.h"
#include "visibility/visibility.h"

namespace radmesh::solver_detail {

/// Sky irradiance of elements. A uniform environment of radiosity-equivalent B_sky sends
/// radiance B_sky/π along every escaping direction, so the irradiance at a point is
/// H = ∫ (B_sky/π)·V(ω)·cosθ dω = B_sky · P(a cosine-distributed ray escapes), and an element's
/// mean irradiance is B_sky times the escaping fraction of rays from uniform points on it with
/// cosine-distributed directions. The element then has the source radiosity E + ρ·H_sky: the
/// light the sky brings is emitted, in effect, by the surfaces it first falls on, and the
/// solvers propagate it like emitted power. A ray that hits anything (a back face included) does
/// not escape, so a closed scene gets H_sky = 0 exactly, and area hidden under other geometry
/// gets none.
class SkyLight {
 public:
  SkyLight(const RadiosityMesh& mesh, const Visibility& visibility, const SolverOptions& options);

  /// Whether the scene has a sky (a channel of Scene::sky above 0). Without one, estimate()
  /// does nothing and costs nothing.
  bool active() const { return active_; }

  /// Estimates H_sky for each element of `elements` with options.skyRays rays each and stores
  /// it in irradiance[e] (irradiance is grown to the mesh's element count, new entries 0).
  /// Ray k of element e is a pure function of (seed, e, k), and the elements are estimated in
  /// parallel in the caller's task arena, so the result does not depend on the thread count.
  /// Cost: skyRays shadow rays per element (traced in 16-wide packets).
  void estimate(std::span<const ElementId> elements, std::vector<Rgb>& irradiance);
  /// estimate() of every element of the mesh, in id order (the solvers' initial sources).
  void estimateAll(std::vector<Rgb>& irradiance);

  /// Rays traced so far.
  std::uint64_t rays() const { return rays_; }

 private:
  Rgb estimateOne(ElementId e) const;

  const RadiosityMesh& mesh_;
  const Visibility& visibility_;
  Rgb sky_;
  int raysPerElement_;
  std::uint64_t seed_;
  bool active_;
  double reach_ = 0;  ///< length of an escape test: from inside the scene's box to beyond it
  std::uint64_t rays_ = 0;
};

/// The scale ε multiplies (DESIGN.md: Φ_max, "the power of the strongest emitting input
/// patch"), where a patch's source radiosity is E + ρ·H_sky: with a sky, the patches it lights
/// are sources too, so an open scene without emitters still has a scale. Without a sky
/// (skyIrradiance empty) these are exactly Scene::strongestEmitterPower() and
/// strongestEmitterRadiosity().
struct SourceScale {
  double power = 0;      ///< max over patches of (source · A), max channel
  double radiosity = 0;  ///< that patch's source radiosity, max channel
};
/// skyIrradiance: per element (at least the top elements), or empty for no sky.
SourceScale strongestSource(const RadiosityMesh& mesh, std::span<const Rgb> skyIrradiance);

}  // namespace radmesh::solver_detail
