// Scene: the input to radmesh — planar patches (triangles and quads), materials, cameras.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/rgb.h"
#include "core/units.h"
#include "core/vec.h"

namespace radmesh {

/// A diffuse material. Both values are per RGB channel.
struct Material {
  std::string name;
  /// Diffuse reflectance ρ, each channel in [0, 1).  (MTL `Kd`.)
  Rgb reflectance;
  /// Emitted radiosity E = π · Le, where Le is the MTL `Ke` emitted radiance.
  Rgb emission;
  bool isEmitter() const { return emission.maxComponent() > 0; }
};

/// One input patch: a planar triangle or convex planar quad, corners counter-clockwise seen
/// from the side the normal points to (the lit side). Corner indices point into
/// Scene::positions; two patches share a vertex exactly when they share an index (the reader
/// shares vertices only within one smooth surface of one material, never across a crease).
struct Patch {
  std::array<std::uint32_t, 4> corners{};
  std::uint8_t cornerCount = 0;  ///< 3 or 4
  std::uint32_t material = 0;    ///< index into Scene::materials
  Vec3 normal = Vec3::Zero();    ///< unit normal (right-hand rule over the corners)
  double area = 0;               ///< world units²
  std::uint32_t sourceLine = 0;  ///< line of the OBJ `f` statement it came from (0 if generated or not from an OBJ)
};

/// Pinhole camera for renders.
struct Camera {
  Vec3 position = Vec3::Zero();
  Vec3 direction = Vec3::UnitZ();  ///< unit view direction
  Vec3 up = Vec3::UnitY();
  double verticalFovDegrees = 40;
};

/// A whole scene, ready for meshing.
struct Scene {
  std::string name;  ///< file stem or built-in name
  std::vector<Vec3> positions;
  std::vector<Patch> patches;
  std::vector<Material> materials;
  std::vector<Camera> cameras;  ///< from `# radmesh camera` lines or the file's cameras; may be empty
  /// Uniform environment around the scene (`--sky`), as the radiosity-equivalent B_sky: a ray
  /// that leaves the scene sees radiance B_sky/π, so a point whose hemisphere is open receives
  /// irradiance H = B_sky. Zero (the default): nothing but the emitters lights the scene.
  Rgb sky;
  /// The length unit of the positions, from an OBJ's `# radmesh units NAME` line (lengthUnits()'s
  /// names) or the format (glTF: metres; see readAssimp); unset when the file does not say.
  std::optional<LengthUnit> unit;
  std::vector<std::string> warnings;  ///< aggregated reader warnings (one line each)
  /// Where the positions' origin lies in the file's coordinates: file position = position +
  /// origin. Zero unless moveNearOrigin() moved a scene modelled far from the origin; writers
  /// add it back so outputs keep the file's coordinates.
  Vec3 origin = Vec3::Zero();

  /// Sum of the patch areas, world units². Cost O(patches).
  double totalArea() const;
  /// Power (max RGB channel of E·A) of the strongest emitting patch: Φ_max for ε.
  double strongestEmitterPower() const;
  /// Emitted radiosity E (max RGB channel) of that same strongest-power patch: E_max.
  double strongestEmitterRadiosity() const;
  /// Corner position k of patch p.
  const Vec3& corner(const Patch& p, int k) const { return positions[p.corners[k]]; }
};

/// Translates a scene whose bounding-box centre lies farther from the origin than the box's
/// diagonal so that the centre becomes the origin (positions and cameras; Scene::origin records
/// the shift). Why: Embree and the mesh hold positions in float, whose rounding grows with the
/// coordinate magnitude — a Cornell box (0.5 m in mm) moved 1 km away has float steps of 0.06 mm,
/// six times the ray offset, so rays re-hit their own patch and sample points leave their plane
/// (issue 10: 2 % fewer leaves, surfaces 1–6 % off). Scenes around the origin are left untouched
/// (bit for bit). Cost O(positions).
void moveNearOrigin(Scene& scene);

}  // namespace radmesh
