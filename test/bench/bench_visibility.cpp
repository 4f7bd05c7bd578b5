// Benchmarks of shadow-ray throughput on a Cornell-box-sized scene: raw Embree 3 (single rays
// and 16-wide packets) against radmesh's Visibility wrapper, all tracing the same segments.
#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "core/random.h"
#include "scene/scene.h"
#include "visibility/visibility.h"

namespace radmesh {
namespace {

constexpr std::size_t kSegments = 1 << 16;  // traced per benchmark iteration

// Adds a planar quad (corners counter-clockwise about `towards`) with its normal and area.
void addQuad(Scene& s, Vec3 a, Vec3 b, Vec3 c, Vec3 d, const Vec3& towards) {
  if ((c - a).cross(d - b).dot(towards) < 0) std::swap(b, d);
  const Vec3 cross = (c - a).cross(d - b);
  Patch p;
  const auto base = static_cast<std::uint32_t>(s.positions.size());
  for (const Vec3& x : {a, b, c, d}) s.positions.push_back(x);
  p.corners = {base, base + 1, base + 2, base + 3};
  p.cornerCount = 4;
  p.normal = cross.normalized();
  p.area = 0.5 * cross.norm();
  s.patches.push_back(p);
}

// A wall split into 2×2 quads (coincident corners, as separate patches).
void addWall(Scene& s, const Vec3& origin, const Vec3& u, const Vec3& v, const Vec3& inward) {
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      const Vec3 o = origin + 0.5 * i * u + 0.5 * j * v;
      addQuad(s, o, o + 0.5 * u, o + 0.5 * u + 0.5 * v, o + 0.5 * v, inward);
    }
}

// Block: a top quad (FACTS.md Cornell data) and its four sides dropped to the floor.
void addBlock(Scene& s, const Vec3 (&top)[4]) {
  const Vec3 centre = 0.25 * (top[0] + top[1] + top[2] + top[3]);
  addQuad(s, top[0], top[1], top[2], top[3], Vec3::UnitY());
  for (int k = 0; k < 4; ++k) {
    const Vec3& a = top[k];
    const Vec3& b = top[(k + 1) % 4];
    const Vec3 out = 0.5 * (a + b) - centre;
    addQuad(s, a, b, Vec3(b.x(), 0, b.z()), Vec3(a.x(), 0, a.z()), Vec3(out.x(), 0, out.z()));
  }
}

// Closed, squared-up Cornell box (mm) with the light lowered 0.5 mm and both blocks: 35 quads.
Scene cornellBox() {
  Scene s;
  s.name = "cornell-bench";
  const double W = 556, H = 548.8, D = 559.2;
  addWall(s, {0, 0, 0}, {W, 0, 0}, {0, 0, D}, Vec3::UnitY());   // floor
  addWall(s, {0, H, 0}, {W, 0, 0}, {0, 0, D}, -Vec3::UnitY());  // ceiling
  addWall(s, {0, 0, D}, {W, 0, 0}, {0, H, 0}, -Vec3::UnitZ());  // back
  addWall(s, {0, 0, 0}, {W, 0, 0}, {0, H, 0}, Vec3::UnitZ());   // front (closes the box)
  addWall(s, {0, 0, 0}, {0, 0, D}, {0, H, 0}, Vec3::UnitX());   // green, x = 0
  addWall(s, {W, 0, 0}, {0, 0, D}, {0, H, 0}, -Vec3::UnitX());  // red, x = W
  const double y = H - 0.5;
  addQuad(s, {343, y, 227}, {343, y, 332}, {213, y, 332}, {213, y, 227}, -Vec3::UnitY());
  const Vec3 shortTop[4] = {{130, 165, 65}, {82, 165, 225}, {240, 165, 272}, {290, 165, 114}};
  const Vec3 tallTop[4] = {{423, 330, 247}, {265, 330, 296}, {314, 330, 456}, {472, 330, 406}};
  addBlock(s, shortTop);
  addBlock(s, tallTop);
  return s;
}

Vec3 randomPointOn(const Scene& s, const Patch& p, RandomStream& rng) {
  // Bilinear map of the unit square: uniform enough for rectangles and near-parallelograms.
  const double u = rng.uniform(), v = rng.uniform();
  return (1 - u) * (1 - v) * s.corner(p, 0) + u * (1 - v) * s.corner(p, 1) + u * v * s.corner(p, 2) +
         (1 - u) * v * s.corner(p, 3);
}

// Random segments between random points on random patches, fixed once for all benchmarks.
struct Workload {
  Scene scene = cornellBox();
  Visibility visibility{scene};
  std::vector<Segment> segments;
  // The same segments as prepared Embree rays (ends lifted by ε exactly as Visibility does).
  std::vector<RTCRay> rays;
  std::vector<RTCRay16> packets;
  RTCDevice device = nullptr;
  RTCScene rawScene = nullptr;

  Workload() {
    for (std::size_t i = 0; i < kSegments; ++i) {
      RandomStream rng(2024, i);
      const Patch& a = scene.patches[rng.nextBits() % scene.patches.size()];
      const Patch& b = scene.patches[rng.nextBits() % scene.patches.size()];
      segments.push_back({randomPointOn(scene, a, rng), a.normal, randomPointOn(scene, b, rng), b.normal});
    }
    const double eps = visibility.epsilon();
    for (std::size_t i = 0; i < kSegments; ++i) {
      const Segment& s = segments[i];
      const Vec3 d = s.to - s.from;
      const Vec3 from = s.from + (d.dot(s.fromNormal) >= -eps ? eps : -eps) * s.fromNormal;
      const Vec3 to = s.to + (d.dot(s.toNormal) <= eps ? eps : -eps) * s.toNormal;
      const double length = (to - from).norm();
      const Vec3 dir = (to - from) / length;
      RTCRay r{};
      r.org_x = float(from.x()), r.org_y = float(from.y()), r.org_z = float(from.z());
      r.dir_x = float(dir.x()), r.dir_y = float(dir.y()), r.dir_z = float(dir.z());
      r.tnear = 0, r.tfar = float(length - eps), r.mask = 0xFFFFFFFFu;
      rays.push_back(r);
    }
    packets.resize(kSegments / 16);
    for (std::size_t i = 0; i < kSegments; ++i) {
      RTCRay16& p = packets[i / 16];
      const RTCRay& r = rays[i];
      const std::size_t k = i % 16;
      p.org_x[k] = r.org_x, p.org_y[k] = r.org_y, p.org_z[k] = r.org_z, p.tnear[k] = 0;
      p.dir_x[k] = r.dir_x, p.dir_y[k] = r.dir_y, p.dir_z[k] = r.dir_z, p.time[k] = 0;
      p.tfar[k] = r.tfar, p.mask[k] = r.mask, p.id[k] = unsigned(k), p.flags[k] = 0;
    }
    buildRawScene();
  }
  ~Workload() {
    if (rawScene) rtcReleaseScene(rawScene);
    if (device) rtcReleaseDevice(device);
  }

  // The Embree scene built directly (same flags as Visibility), so the raw benchmarks measure
  // Embree alone.
  void buildRawScene() {
    device = rtcNewDevice(nullptr);
    rawScene = rtcNewScene(device);
    rtcSetSceneFlags(rawScene, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(rawScene, RTC_BUILD_QUALITY_HIGH);
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v =
        static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 12, scene.positions.size()));
    auto* idx = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 12, 2 * scene.patches.size()));
    for (std::size_t i = 0; i < scene.positions.size(); ++i)
      for (int c = 0; c < 3; ++c) v[3 * i + c] = float(scene.positions[i][c]);
    std::size_t t = 0;
    for (const Patch& p : scene.patches) {
      const unsigned tri[2][3] = {{p.corners[0], p.corners[1], p.corners[2]}, {p.corners[0], p.corners[2], p.corners[3]}};
      for (const auto& tr : tri)
        for (int c = 0; c < 3; ++c) idx[t++] = tr[c];
    }
    rtcCommitGeometry(g);
    rtcAttachGeometry(rawScene, g);
    rtcReleaseGeometry(g);
    rtcCommitScene(rawScene);
    if (rtcGetDeviceError(device) != RTC_ERROR_NONE) throw std::runtime_error("bench: Embree scene build failed");
  }
};

const Workload& workload() {
  static const Workload w;  // built once, outside every timed loop
  return w;
}

// items_per_second = rays/s; `counted` (occluded or escaped rays) shows all variants agree.
void reportRays(benchmark::State& state, std::size_t counted, const char* what) {
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * kSegments);
  state.counters[what] = double(counted) / (double(state.iterations()) * double(kSegments));
}

void BM_EmbreeRawOcclusion1(benchmark::State& state) {
  const Workload& w = workload();
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  std::size_t occluded = 0;
  for (auto _ : state) {
    for (const RTCRay& prepared : w.rays) {
      RTCRay ray = prepared;  // Embree overwrites tfar
      rtcOccluded1(w.rawScene, &context, &ray);
      occluded += ray.tfar < 0;
    }
    benchmark::DoNotOptimize(occluded);
  }
  reportRays(state, occluded, "occluded_fraction");
}
BENCHMARK(BM_EmbreeRawOcclusion1)->Unit(benchmark::kMillisecond);

void BM_EmbreeRawOcclusion16(benchmark::State& state) {
  const Workload& w = workload();
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  alignas(64) int valid[16];
  for (int& v : valid) v = -1;
  alignas(64) RTCRay16 packet;
  std::size_t occluded = 0;
  for (auto _ : state) {
    for (const RTCRay16& prepared : w.packets) {
      packet = prepared;
      rtcOccluded16(valid, w.rawScene, &context, &packet);
      for (int k = 0; k < 16; ++k) occluded += packet.tfar[k] < 0;
    }
    benchmark::DoNotOptimize(occluded);
  }
  reportRays(state, occluded, "occluded_fraction");
}
BENCHMARK(BM_EmbreeRawOcclusion16)->Unit(benchmark::kMillisecond);

void BM_VisibilityVisible(benchmark::State& state) {
  const Workload& w = workload();
  std::vector<std::uint8_t> out(w.segments.size());
  std::size_t occluded = 0;
  for (auto _ : state) {
    w.visibility.visible(w.segments, out);
    for (std::uint8_t o : out) occluded += o == 0;
    benchmark::DoNotOptimize(out.data());
  }
  reportRays(state, occluded, "occluded_fraction");
}
BENCHMARK(BM_VisibilityVisible)->Unit(benchmark::kMillisecond);

// Closest hits (what radiosity rays use): random directions from the same segment origins.
void BM_VisibilityClosestHit(benchmark::State& state) {
  const Workload& w = workload();
  std::size_t escaped = 0;
  for (auto _ : state) {
    for (const Segment& s : w.segments) {
      const SurfaceHit hit = w.visibility.closestHit(s.from, s.fromNormal, (s.to - s.from).normalized());
      escaped += !hit.valid();
    }
    benchmark::DoNotOptimize(escaped);
  }
  reportRays(state, escaped, "escaped_fraction");  // in a closed box this fraction must be 0
}
BENCHMARK(BM_VisibilityClosestHit)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace radmesh
