// Visibility: builds one Embree 3 triangle scene over the input patches and answers closest-hit
// and shadow-ray queries on it; the only translation unit that includes Embree.
#include "visibility/visibility.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.h"

namespace radmesh {

namespace {

// Embree computes in float32 (unit roundoff u = 2^-24 ≈ 6e-8). Its triangle test reports hit
// distances with an error of a few ulps of the largest coordinate magnitude M involved, and the
// caller's double coordinates are themselves rounded to float (0.5 ulp of M). A ray end lifted
// by ε off its surface is safe from re-hitting that surface when ε is far above that error:
//  - 1e-5 × (scene diagonal) is ≈ 170 u × diagonal, which dominates whenever the scene sits
//    around the origin (the usual case: the Cornell box gives ε ≈ 0.0095 mm for a 950 mm
//    diagonal, against float rounding ≈ 3e-5 mm at 556 mm);
//  - 256 u × M covers scenes modelled far from the origin, where float rounding grows with M
//    rather than with the scene's size.
// The price is that gaps thinner than ε (1e-5 of the scene) are not resolved, which is far
// below any feature a radiosity mesh could represent.
constexpr double kRelativeEpsilon = 1e-5;
constexpr double kFloatUlpsOfMagnitude = 256.0 * 0x1.0p-24;

// Unit-direction cosines this close to 0 are tangent (double rounding is ~1e-16).
constexpr double kTangent = 1e-9;

constexpr unsigned kAllRays = 0xFFFFFFFFu;  // ray mask: our geometry uses the default mask

/// What the front-facing re-query's filter reads: the intersect context Embree passes through to
/// the filter unchanged, extended with the patch data (the usual Embree pattern).
struct FrontFacingContext {
  RTCIntersectContext context;  ///< first member: Embree sees a plain RTCIntersectContext
  const std::uint32_t* patchOfTriangle;
  const Vec3* patchNormal;
};

/// Context filter of the re-query: rejects every hit on the back side of its patch.
void rejectBackFacing(const RTCFilterFunctionNArguments* args) {
  const auto* self = reinterpret_cast<const FrontFacingContext*>(args->context);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    const unsigned prim = RTCHitN_primID(args->hit, args->N, i);
    const Vec3& n = self->patchNormal[self->patchOfTriangle[prim]];
    const double facing = RTCRayN_dir_x(args->ray, args->N, i) * n.x() + RTCRayN_dir_y(args->ray, args->N, i) * n.y() +
                          RTCRayN_dir_z(args->ray, args->N, i) * n.z();
    if (facing >= 0) args->valid[i] = 0;
  }
}

}  // namespace

struct Visibility::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<std::uint32_t> patchOfTriangle;  // Embree primID -> input patch index
  std::vector<Vec3> patchNormal;               // unit normal per input patch
  std::vector<double> patchPlaneOffset;        // n·x for x on the patch plane
  std::string firstError;                      // message from Embree's error callback

  Impl() = default;
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }

  // Turns a pending Embree error into an exception (build time only; hot calls check nothing).
  void check(const char* what) {
    const RTCError code = rtcGetDeviceError(device);
    if (code == RTC_ERROR_NONE) return;
    std::string message = std::string("Embree error during ") + what + " (code " + std::to_string(static_cast<int>(code)) + ")";
    if (!firstError.empty()) message += ": " + firstError;
    throw std::runtime_error(message);
  }

  static void onError(void* user, RTCError, const char* text) {
    auto* self = static_cast<Impl*>(user);
    if (self->firstError.empty() && text) self->firstError = text;
  }
};

Visibility::Visibility(const Scene& scene) : impl_(std::make_unique<Impl>()) {
  Impl& im = *impl_;
  const std::string& file = scene.name;

  // Validate first so bad input never reaches Embree.
  if (scene.positions.size() >= std::numeric_limits<std::uint32_t>::max())
    throw InputError(file, 0, "too many vertices for 32-bit indices");
  Eigen::AlignedBox3d bounds;
  std::size_t triangles = 0;
  for (const Patch& p : scene.patches) {
    if (p.cornerCount != 3 && p.cornerCount != 4)
      throw InputError(file, p.sourceLine,
                       "patch has " + std::to_string(p.cornerCount) + " corners; only triangles (3) and quads (4) are allowed");
    for (int k = 0; k < p.cornerCount; ++k) {
      if (p.corners[k] >= scene.positions.size())
        throw InputError(file, p.sourceLine,
                         "patch corner index " + std::to_string(p.corners[k]) + " is out of range (scene has " +
                             std::to_string(scene.positions.size()) + " vertices)");
      const Vec3& x = scene.positions[p.corners[k]];
      if (!x.allFinite()) throw InputError(file, p.sourceLine, "patch corner has a non-finite coordinate");
      bounds.extend(x);
    }
    triangles += p.cornerCount == 4 ? 2 : 1;
  }

  if (bounds.isEmpty()) {
    epsilon_ = std::numeric_limits<double>::min();
  } else {
    const double diagonal = bounds.diagonal().norm();
    const double magnitude = std::max(bounds.min().cwiseAbs().maxCoeff(), bounds.max().cwiseAbs().maxCoeff());
    epsilon_ = std::max({kRelativeEpsilon * diagonal, kFloatUlpsOfMagnitude * magnitude, std::numeric_limits<double>::min()});
  }

  im.device = rtcNewDevice(nullptr);
  if (!im.device)
    throw std::runtime_error("Embree error: rtcNewDevice failed (code " +
                             std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))) + ")");
  rtcSetDeviceErrorFunction(im.device, &Impl::onError, &im);

  im.scene = rtcNewScene(im.device);
  im.check("rtcNewScene");
  // ROBUST: no traversal shortcuts that let rays slip between neighbouring triangles. It costs
  // ~25% of shadow-ray throughput, but without it the shared-edge and closed-cube tests leak
  // (tens of rays per 4000 aimed at edges and corners).
  // CONTEXT_FILTER_FUNCTION: closestHit's front-facing re-query (back-to-back coincident
  // polygons); queries whose context has no filter are not affected.
  rtcSetSceneFlags(im.scene, RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);
  // Built once, queried by millions of rays: the slower SAH + spatial-split build pays off.
  rtcSetSceneBuildQuality(im.scene, RTC_BUILD_QUALITY_HIGH);
  im.check("scene setup");

  im.patchNormal.reserve(scene.patches.size());
  im.patchPlaneOffset.reserve(scene.patches.size());
  for (const Patch& p : scene.patches) {
    im.patchNormal.push_back(p.normal);
    // Plane through the corner average: for a slightly non-planar quad this is the best plane.
    Vec3 centre = Vec3::Zero();
    for (int k = 0; k < p.cornerCount; ++k) centre += scene.positions[p.corners[k]];
    centre /= p.cornerCount;
    im.patchPlaneOffset.push_back(p.normal.dot(centre));
  }

  if (triangles > 0) {
    RTCGeometry geometry = rtcNewGeometry(im.device, RTC_GEOMETRY_TYPE_TRIANGLE);
    im.check("rtcNewGeometry");
    // One shared vertex buffer, indexed exactly as the scene is: triangles that share an edge
    // in the scene share the same float vertices, which Embree's edge tests need to be
    // watertight.
    auto* vertices =
        static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                    std::max<std::size_t>(scene.positions.size(), 1)));
    auto* indices = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), triangles));
    if (!vertices || !indices) {
      rtcReleaseGeometry(geometry);
      im.check("buffer allocation");
      throw std::runtime_error("Embree error: buffer allocation failed");
    }
    for (std::size_t i = 0; i < scene.positions.size(); ++i)
      for (int c = 0; c < 3; ++c) vertices[3 * i + c] = static_cast<float>(scene.positions[i][c]);

    im.patchOfTriangle.reserve(triangles);
    std::size_t t = 0;
    auto addTriangle = [&](std::uint32_t patch, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
      indices[3 * t + 0] = a;
      indices[3 * t + 1] = b;
      indices[3 * t + 2] = c;
      im.patchOfTriangle.push_back(patch);
      ++t;
    };
    for (std::size_t i = 0; i < scene.patches.size(); ++i) {
      const Patch& p = scene.patches[i];
      const auto id = static_cast<std::uint32_t>(i);
      // Quads split along the 0–2 diagonal; both halves keep the patch's winding.
      addTriangle(id, p.corners[0], p.corners[1], p.corners[2]);
      if (p.cornerCount == 4) addTriangle(id, p.corners[0], p.corners[2], p.corners[3]);
    }

    rtcCommitGeometry(geometry);
    rtcAttachGeometry(im.scene, geometry);  // geomID 0, the only geometry
    rtcReleaseGeometry(geometry);           // the scene keeps its own reference
    im.check("geometry setup");
  }

  rtcCommitScene(im.scene);  // parallel BVH build on Embree's TBB threads
  im.check("rtcCommitScene");
  // Queries run on many threads and never raise errors worth reporting; drop the callback so
  // no thread could ever write firstError concurrently.
  rtcSetDeviceErrorFunction(im.device, nullptr, nullptr);
}

Visibility::~Visibility() = default;

std::size_t Visibility::triangleCount() const { return impl_->patchOfTriangle.size(); }

SurfaceHit Visibility::closestHit(const Vec3& origin, const Vec3& originNormal, const Vec3& direction) const {
  // Lift the origin to the side of its surface the ray leaves into, so that even a grazing ray
  // runs at height ε above its own patch and cannot hit it. A direction within kTangent of the
  // plane (rounding of a direction meant to be tangent, e.g. toward a point on the same
  // patch) counts as leaving into the lit side; lifted there, it needs eps/kTangent = 1e4
  // scene diagonals to sink back to its plane, so it cannot re-hit its own patch either.
  const double side = direction.dot(originNormal) >= -kTangent ? 1.0 : -1.0;
  const Vec3 start = origin + (side * epsilon_) * originNormal;

  RTCRayHit rh;
  rh.ray.org_x = static_cast<float>(start.x());
  rh.ray.org_y = static_cast<float>(start.y());
  rh.ray.org_z = static_cast<float>(start.z());
  rh.ray.tnear = 0.0f;
  rh.ray.dir_x = static_cast<float>(direction.x());
  rh.ray.dir_y = static_cast<float>(direction.y());
  rh.ray.dir_z = static_cast<float>(direction.z());
  rh.ray.time = 0.0f;
  rh.ray.tfar = std::numeric_limits<float>::infinity();
  rh.ray.mask = kAllRays;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;

  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  rtcIntersect1(impl_->scene, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return SurfaceHit{};
  return finishHit(origin, start, direction, rh.ray.tfar, rh.hit.primID);
}

SurfaceHit Visibility::finishHit(const Vec3& origin, const Vec3& start, const Vec3& direction, float tfar,
                                 unsigned primID) const {
  if (direction.dot(impl_->patchNormal[impl_->patchOfTriangle[primID]]) >= 0) {
    // A back side. A two-sided lamp or panel modelled as two opposite polygons in one place
    // has a front-facing twin at the same distance, and which of the two Embree reports is
    // arbitrary; the ray meets the twin's front, so that is the hit (issue 10: with the back
    // one, the reference lost a quarter of the direct light behind such a lamp). Re-query a
    // window of ±4ε around the hit with back sides filtered out; a back side with no twin
    // keeps its hit. Costs one more ray per back-side hit only, which closed scenes rarely have.
    const float t = tfar, window = static_cast<float>(4 * epsilon_);
    RTCRayHit twin;
    twin.ray.org_x = static_cast<float>(start.x());
    twin.ray.org_y = static_cast<float>(start.y());
    twin.ray.org_z = static_cast<float>(start.z());
    twin.ray.dir_x = static_cast<float>(direction.x());
    twin.ray.dir_y = static_cast<float>(direction.y());
    twin.ray.dir_z = static_cast<float>(direction.z());
    twin.ray.time = 0.0f;
    twin.ray.mask = kAllRays;
    twin.ray.id = 0;
    twin.ray.flags = 0;
    twin.ray.tnear = std::max(0.0f, t - window);
    twin.ray.tfar = t + window;
    twin.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    twin.hit.primID = RTC_INVALID_GEOMETRY_ID;
    twin.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    FrontFacingContext front;
    rtcInitIntersectContext(&front.context);
    front.context.filter = &rejectBackFacing;
    front.patchOfTriangle = impl_->patchOfTriangle.data();
    front.patchNormal = impl_->patchNormal.data();
    rtcIntersect1(impl_->scene, &front.context, &twin);
    if (twin.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
      // Only a true twin: opposite normal, and its plane through the back hit. Near a box's
      // edge the ray's next hit, the inner side of the adjacent face, also falls inside the
      // window; taking it would let light through the edge (Watertight test).
      const std::uint32_t back = impl_->patchOfTriangle[primID];
      const std::uint32_t other = impl_->patchOfTriangle[twin.hit.primID];
      const Vec3& nb = impl_->patchNormal[back];
      const Vec3& nw = impl_->patchNormal[other];
      const Vec3 backPoint = start + static_cast<double>(t) * direction;
      if (nw.dot(nb) < -(1 - 1e-6) && std::abs(nw.dot(backPoint) - impl_->patchPlaneOffset[other]) <= 2 * epsilon_) {
        tfar = twin.ray.tfar;
        primID = twin.hit.primID;
      }
    }
  }
  SurfaceHit hit;
  hit.patch = impl_->patchOfTriangle[primID];
  const Vec3& n = impl_->patchNormal[hit.patch];
  Vec3 point = start + static_cast<double>(tfar) * direction;
  // The float hit point is off the plane by float rounding; put it back on the plane so the
  // caller's (u, v) lookup on the patch is exact up to double rounding.
  point -= (n.dot(point) - impl_->patchPlaneOffset[hit.patch]) * n;
  hit.point = point;
  hit.distance = (point - origin).norm();
  hit.frontFacing = direction.dot(n) < 0;
  return hit;
}

void Visibility::closestHits(std::span<const SurfaceRay> rays, std::span<SurfaceHit> out) const {
  if (out.size() != rays.size()) throw std::invalid_argument("Visibility::closestHits: out.size() must equal rays.size()");
  constexpr std::size_t kPacket = 16;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  alignas(64) RTCRayHit16 packet;
  alignas(64) int valid[kPacket];
  std::array<Vec3, kPacket> start;
  for (std::size_t base = 0; base < rays.size(); base += kPacket) {
    const std::size_t count = std::min(kPacket, rays.size() - base);
    for (std::size_t k = 0; k < kPacket; ++k) {
      valid[k] = 0;  // 0 = lane ignored by Embree, -1 = lane traced
      if (k >= count) continue;
      const SurfaceRay& r = rays[base + k];
      // As closestHit: lift to the side the ray leaves into.
      const double side = r.direction.dot(r.originNormal) >= -kTangent ? 1.0 : -1.0;
      start[k] = r.origin + (side * epsilon_) * r.originNormal;
      packet.ray.org_x[k] = static_cast<float>(start[k].x());
      packet.ray.org_y[k] = static_cast<float>(start[k].y());
      packet.ray.org_z[k] = static_cast<float>(start[k].z());
      packet.ray.dir_x[k] = static_cast<float>(r.direction.x());
      packet.ray.dir_y[k] = static_cast<float>(r.direction.y());
      packet.ray.dir_z[k] = static_cast<float>(r.direction.z());
      packet.ray.tnear[k] = 0.0f;
      packet.ray.tfar[k] = std::numeric_limits<float>::infinity();
      packet.ray.time[k] = 0.0f;
      packet.ray.mask[k] = kAllRays;
      packet.ray.id[k] = static_cast<unsigned>(k);
      packet.ray.flags[k] = 0;
      packet.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
      packet.hit.primID[k] = RTC_INVALID_GEOMETRY_ID;
      packet.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
      valid[k] = -1;
    }
    rtcIntersect16(valid, impl_->scene, &context, &packet);
    for (std::size_t k = 0; k < count; ++k)
      out[base + k] = packet.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID
                          ? SurfaceHit{}
                          : finishHit(rays[base + k].origin, start[k], rays[base + k].direction, packet.ray.tfar[k],
                                      packet.hit.primID[k]);
  }
}

void Visibility::visible(std::span<const Segment> segments, std::span<std::uint8_t> out) const {
  if (out.size() != segments.size()) throw std::invalid_argument("Visibility::visible: out.size() must equal segments.size()");

  constexpr std::size_t kPacket = 16;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  alignas(64) RTCRay16 rays;
  alignas(64) int valid[kPacket];
  const float eps = static_cast<float>(epsilon_);

  for (std::size_t base = 0; base < segments.size(); base += kPacket) {
    const std::size_t count = std::min(kPacket, segments.size() - base);
    bool any = false;
    for (std::size_t k = 0; k < kPacket; ++k) {
      valid[k] = 0;  // 0 = lane ignored by Embree, -1 = lane traced
      if (k >= count) continue;
      const Segment& s = segments[base + k];
      const Vec3 d = s.to - s.from;
      // Each end is lifted by ε toward the side of its surface the other end lies on. An end
      // within ε of the other's plane (e.g. both on one patch) counts as on the lit side: with
      // a strict sign test, rounding could lift the two ends to opposite sides of a shared
      // plane and the segment would cross its own patch.
      const Vec3 from = s.from + (d.dot(s.fromNormal) >= -epsilon_ ? epsilon_ : -epsilon_) * s.fromNormal;
      const Vec3 to = s.to + (d.dot(s.toNormal) <= epsilon_ ? epsilon_ : -epsilon_) * s.toNormal;
      Vec3 dir = to - from;
      const double length = dir.norm();
      if (!(length > epsilon_)) {
        // Ends closer than the offset: nothing resolvable fits between them.
        out[base + k] = 1;
        continue;
      }
      dir /= length;
      rays.org_x[k] = static_cast<float>(from.x());
      rays.org_y[k] = static_cast<float>(from.y());
      rays.org_z[k] = static_cast<float>(from.z());
      rays.dir_x[k] = static_cast<float>(dir.x());
      rays.dir_y[k] = static_cast<float>(dir.y());
      rays.dir_z[k] = static_cast<float>(dir.z());
      rays.tnear[k] = 0.0f;
      // Stop ε short of the lifted end as well, so the source patch itself is never reported.
      rays.tfar[k] = static_cast<float>(length) - eps;
      rays.time[k] = 0.0f;
      rays.mask[k] = kAllRays;
      rays.id[k] = static_cast<unsigned>(k);
      rays.flags[k] = 0;
      valid[k] = -1;
      any = true;
    }
    if (!any) continue;
    rtcOccluded16(valid, impl_->scene, &context, &rays);
    // Embree sets tfar to -inf on an occluded lane and leaves it untouched otherwise.
    for (std::size_t k = 0; k < count; ++k)
      if (valid[k]) out[base + k] = rays.tfar[k] >= 0.0f ? 1 : 0;
  }
}

}  // namespace radmesh
