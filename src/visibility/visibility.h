// Visibility: one Embree 3 scene over the input patches, built once, queried from many threads.
// Embree is included here only (visibility.cpp), so an Embree 4 port touches one module.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>

#include "core/vec.h"
#include "scene/scene.h"

namespace radmesh {

/// Closest hit of a ray against the input patches.
struct SurfaceHit {
  static constexpr std::uint32_t kNoPatch = 0xFFFFFFFFu;
  std::uint32_t patch = kNoPatch;  ///< hit input patch, kNoPatch when the ray escaped
  bool frontFacing = false;        ///< hit the side its normal points to (the lit side)
  Vec3 point = Vec3::Zero();       ///< hit point, on the patch's plane
  double distance = 0;
  bool valid() const { return patch != kNoPatch; }
};

/// A ray leaving a surface, for Visibility::closestHits().
struct SurfaceRay {
  Vec3 origin, originNormal;  ///< point on a surface and that surface's unit normal
  Vec3 direction;             ///< unit
};

/// A shadow-ray query between a point on a receiver and a point on a source.
struct Segment {
  Vec3 from, fromNormal;  ///< receiver point and its unit normal (for the self-hit offset)
  Vec3 to, toNormal;      ///< source point and its unit normal
};

/// Thread-safe visibility queries over an immutable scene. Self-hits are avoided by offsetting
/// ray ends along the surface normals by a scene-relative epsilon; shared edges do not leak
/// (watertight triangle test over shared vertices).
class Visibility {
 public:
  /// Builds the Embree scene (quads as two triangles). Cost: O(P log P), done once.
  explicit Visibility(const Scene& scene);
  ~Visibility();
  Visibility(const Visibility&) = delete;
  Visibility& operator=(const Visibility&) = delete;

  /// Closest hit from origin (on the surface with unit normal originNormal) along unit
  /// direction. The origin is lifted by epsilon() to the side the ray leaves into; a direction
  /// within 1e-9 of tangent counts as leaving into the lit side. distance is |point − origin|.
  /// Thread-safe.
  SurfaceHit closestHit(const Vec3& origin, const Vec3& originNormal, const Vec3& direction) const;

  /// closestHit() of each ray, traced in 16-wide packets (rtcIntersect16): out[k] is
  /// closestHit(rays[k].origin, rays[k].originNormal, rays[k].direction), the same rules
  /// (lift, back-side twins). out.size() == rays.size(). Thread-safe. Why: the gathers trace
  /// their bounce rays in batches, and a packet call costs less per ray than 16 single calls.
  void closestHits(std::span<const SurfaceRay> rays, std::span<SurfaceHit> out) const;

  /// Visibility of each segment: out[k] = 1 when nothing blocks segments[k], else 0.
  /// Uses 16-wide packet calls; out.size() == segments.size(). Thread-safe.
  void visible(std::span<const Segment> segments, std::span<std::uint8_t> out) const;

  /// Offset used to lift ray ends off their surface (world units).
  double epsilon() const { return epsilon_; }

  /// Number of triangles in the Embree scene: one per input triangle, two per input quad
  /// (split along the corner-0/corner-2 diagonal). Cost: O(1).
  std::size_t triangleCount() const;

 private:
  struct Impl;
  /// The hit of a traced ray (hit fields of a single-ray RTCRayHit, tfar its distance from
  /// `start`): the back-side twin re-query, the point put back on its patch's plane.
  SurfaceHit finishHit(const Vec3& origin, const Vec3& start, const Vec3& direction, float tfar, unsigned primID) const;
  std::unique_ptr<Impl> impl_;
  double epsilon_ = 0;
};

}  // namespace radmesh
