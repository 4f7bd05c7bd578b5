// Per-surface mean radiosity of a solved mesh against a path-traced reference: the check that
// catches a transport bias (a surface uniformly too dark), which the pointwise error metrics mix
// with discretisation error.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/rgb.h"
#include "eval/reference.h"
#include "mesh/radiosity_mesh.h"
#include "scene/scene.h"

namespace radmesh {

/// A planar surface of the scene: the patches of one material that lie in one plane (a ceiling
/// cut into quads around its lamp, a wall written as two triangles, one face of a block).
struct PlanarSurface {
  std::string name;  ///< material name, dominant normal axis and plane offset, e.g. "white +y 548.8"
  std::uint32_t material = 0;
  Vec3 normal = Vec3::Zero();  ///< the first patch's unit normal
  double area = 0;             ///< world units²
  std::vector<std::uint32_t> patches;
};

/// Groups the patches into planar surfaces: same material, normals within 1° (a wall that
/// is non-planar by 3 mm over 0.5 m, like the Cornell box's red wall written as two triangles 0.7° apart, stays one surface) and
/// plane offsets within 1e-3 of the bounding-box diagonal. Surfaces come in order of their
/// first patch. Cost O(patches) (a hash of normal and offset cells).
std::vector<PlanarSurface> planarSurfaces(const Scene& scene);

/// One surface's mean radiosity in the solution and in the reference.
struct SurfaceMean {
  std::string name;
  double area = 0;
  Rgb solution;   ///< area-weighted mean of the leaves' stored radiosity (exact for the mesh)
  Rgb reference;  ///< Σ a_k B_k / Σ a_k over the surface's probes
  /// Standard error of `reference`: sqrt(Σ (a_k/A)² σ_k²), the probes' path noise (independent
  /// walks). The stratified probe positions add a placement variance this leaves out; it falls
  /// with the cell size squared and is far below the path noise at the default probe counts.
  Rgb referenceStandardError;
  /// Standard error of the reference's luminance (the channels' errors taken as independent:
  /// sqrt(Σ w_c² σ_c²), Rec. 709 weights w).
  double referenceLuminanceStandardError = 0;
  /// (solution − reference)/reference in luminance (0 when the reference is 0).
  double relativeDifference = 0;
  /// |solution − reference| in luminance over referenceLuminanceStandardError.
  double standardErrors = 0;
  std::size_t probes = 0;
  /// The displayed (Gouraud) radiosity's mean over the surface's probes, Σ a_k G_k / Σ a_k,
  /// with the reference's weights (so the reference's placement noise cancels), and its
  /// (displayed − reference)/reference in luminance; present when surfaceMeans() was given
  /// the displayed values. What a viewer sees, beside `solution`, the solver's own values.
  std::optional<Rgb> displayed;
  double displayedRelativeDifference = 0;
  bool emitter = false;  ///< the surface's material emits (its radiosity is mostly its own E)
};

/// Mean radiosity per planar surface of the mesh's stored face radiosity (storeRadiosity) and of
/// the reference (whose probes must belong to mesh.scene()); with `displayedAtProbes` (one per
/// reference probe, e.g. MeshError::gouraudAtProbes) also of the displayed radiosity
/// (std::invalid_argument on a size mismatch). Surfaces without probes are left out.
/// Cost O(elements + probes + patches).
std::vector<SurfaceMean> surfaceMeans(const RadiosityMesh& mesh, const Reference& reference,
                                      std::span<const Rgb> displayedAtProbes = {});

}  // namespace radmesh
