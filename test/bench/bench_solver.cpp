// Benchmarks of the hierarchical Monte Carlo solver on the built-in Cornell box (power and mi
// oracles, 1 and 2 threads) next to raw Embree 3 shadow/closest-hit rates on the same scene, so
// "solver rays/s ÷ raw Embree rays/s" ratios come from one run. Also peak RSS and bytes/leaf.
#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "core/random.h"
#include "formfactor/formfactor.h"
#include "mesh/radiosity_mesh.h"
#include "oracle/oracle.h"
#include "scene/obj_reader.h"
#include "scene/scene.h"
#include "display/display_refine.h"
#include "solver/hierarchical_mc.h"
#include "display/vertex_gather.h"
#include "visibility/visibility.h"

namespace radmesh {
namespace {

constexpr std::size_t kCornellSegments = 1 << 17;  // raw rays traced per benchmark iteration

// Uniform point on a patch: exact for triangles (square-root warp); bilinear for quads, which is
// uniform for parallelograms and close to it for the Cornell box's near-rectangles.
Vec3 randomPointOn(const Scene& s, const Patch& p, RandomStream& rng) {
  const double u = rng.uniform(), v = rng.uniform();
  if (p.cornerCount == 3) {
    const double r = std::sqrt(u);
    return (1 - r) * s.corner(p, 0) + r * (1 - v) * s.corner(p, 1) + r * v * s.corner(p, 2);
  }
  return (1 - u) * (1 - v) * s.corner(p, 0) + u * (1 - v) * s.corner(p, 1) + u * v * s.corner(p, 2) +
         (1 - u) * v * s.corner(p, 3);
}

// The loaded Cornell box, its Visibility (shared by all solves: it is immutable and the solver
// takes it by const reference), and the same scene built directly in Embree with random
// segments between random points on random patches, all built once outside every timed loop.
struct CornellWorkload {
  Scene scene = readObj(std::string(RADMESH_DATA_DIR) + "/scenes/cornell_box.obj");
  Visibility visibility{scene};
  std::vector<Segment> segments;    // the unlifted segments (Visibility lifts them itself)
  std::vector<RTCRay> shadowRays;   // the same, ends lifted by ε exactly as Visibility does
  std::vector<RTCRay> closestRays;  // same origins and directions, tfar = ∞
  RTCDevice device = nullptr;
  RTCScene rawScene = nullptr;

  CornellWorkload() {
    const double eps = visibility.epsilon();
    for (std::size_t i = 0; i < kCornellSegments; ++i) {
      RandomStream rng(2025, i);
      const Patch& a = scene.patches[rng.nextBits() % scene.patches.size()];
      const Patch& b = scene.patches[rng.nextBits() % scene.patches.size()];
      Segment s{randomPointOn(scene, a, rng), a.normal, randomPointOn(scene, b, rng), b.normal};
      const Vec3 d = s.to - s.from;
      const Vec3 from = s.from + (d.dot(s.fromNormal) >= -eps ? eps : -eps) * s.fromNormal;
      const Vec3 to = s.to + (d.dot(s.toNormal) <= eps ? eps : -eps) * s.toNormal;
      const double length = (to - from).norm();
      if (!(length > 2 * eps)) continue;  // both points (nearly) coincide: no ray to trace
      const Vec3 dir = (to - from) / length;
      RTCRay r{};
      r.org_x = float(from.x()), r.org_y = float(from.y()), r.org_z = float(from.z());
      r.dir_x = float(dir.x()), r.dir_y = float(dir.y()), r.dir_z = float(dir.z());
      r.tnear = 0, r.tfar = float(length - eps), r.mask = 0xFFFFFFFFu;
      segments.push_back(s);
      shadowRays.push_back(r);
      r.tfar = std::numeric_limits<float>::infinity();
      closestRays.push_back(r);
    }
    buildRawScene();
  }
  ~CornellWorkload() {
    if (rawScene) rtcReleaseScene(rawScene);
    if (device) rtcReleaseDevice(device);
  }
  CornellWorkload(const CornellWorkload&) = delete;
  CornellWorkload& operator=(const CornellWorkload&) = delete;

  // Same flags as Visibility (robust, high-quality BVH), quads as two triangles.
  void buildRawScene() {
    device = rtcNewDevice(nullptr);
    rawScene = rtcNewScene(device);
    rtcSetSceneFlags(rawScene, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(rawScene, RTC_BUILD_QUALITY_HIGH);
    std::vector<unsigned> triangles;
    for (const Patch& p : scene.patches) {
      triangles.insert(triangles.end(), {p.corners[0], p.corners[1], p.corners[2]});
      if (p.cornerCount == 4) triangles.insert(triangles.end(), {p.corners[0], p.corners[2], p.corners[3]});
    }
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v =
        static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 12, scene.positions.size()));
    auto* idx =
        static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 12, triangles.size() / 3));
    for (std::size_t i = 0; i < scene.positions.size(); ++i)
      for (int c = 0; c < 3; ++c) v[3 * i + c] = float(scene.positions[i][c]);
    std::copy(triangles.begin(), triangles.end(), idx);
    rtcCommitGeometry(g);
    rtcAttachGeometry(rawScene, g);
    rtcReleaseGeometry(g);
    rtcCommitScene(rawScene);
    if (rtcGetDeviceError(device) != RTC_ERROR_NONE) throw std::runtime_error("bench: Embree Cornell scene build failed");
  }
};

const CornellWorkload& cornell() {
  static const CornellWorkload w;
  return w;
}

// CPU seconds (user + system) used so far by all threads of the process. Divided by a wall time
// it gives the cores actually used: ≈ 2 for two busy threads on an idle 2-core machine, ≈ 1
// when the work is serial or the other core is taken by someone else's job.
double processCpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  auto seconds = [](const timeval& t) { return double(t.tv_sec) + 1e-6 * double(t.tv_usec); };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

// Traces rays[begin, end) with rtcOccluded1 (closest = false) or rtcIntersect1; returns the
// number of occluded (resp. escaped) rays, so the work cannot be optimised away.
std::size_t traceRange(RTCScene scene, const std::vector<RTCRay>& rays, std::size_t begin, std::size_t end, bool closest) {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  std::size_t counted = 0;
  for (std::size_t i = begin; i < end; ++i) {
    if (closest) {
      RTCRayHit rh{};
      rh.ray = rays[i];
      rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      rtcIntersect1(scene, &context, &rh);
      counted += rh.hit.geomID == RTC_INVALID_GEOMETRY_ID;
    } else {
      RTCRay ray = rays[i];  // Embree overwrites tfar
      rtcOccluded1(scene, &context, &ray);
      counted += ray.tfar < 0;
    }
  }
  return counted;
}

// Raw Embree on the Cornell box with state.range(0) threads (own std::thread split into
// contiguous halves; thread start-up, ~50 µs, is < 1% of an iteration). Wall-clock rate.
void rawCornell(benchmark::State& state, bool closest, const char* what) {
  const CornellWorkload& w = cornell();
  const auto& rays = closest ? w.closestRays : w.shadowRays;
  const auto threads = static_cast<std::size_t>(state.range(0));
  std::vector<std::size_t> counted(threads, 0);
  double cpu = 0, wall = 0;
  for (auto _ : state) {
    const double cpu0 = processCpuSeconds();
    const auto wall0 = std::chrono::steady_clock::now();
    std::vector<std::thread> pool;
    for (std::size_t t = 1; t < threads; ++t)
      pool.emplace_back([&, t] {
        counted[t] += traceRange(w.rawScene, rays, rays.size() * t / threads, rays.size() * (t + 1) / threads, closest);
      });
    counted[0] += traceRange(w.rawScene, rays, 0, rays.size() / threads, closest);
    for (std::thread& th : pool) th.join();
    benchmark::DoNotOptimize(counted.data());
    cpu += processCpuSeconds() - cpu0;
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  }
  state.counters["cores_used"] = cpu / wall;
  std::size_t total = 0;
  for (std::size_t c : counted) total += c;
  const double traced = double(state.iterations()) * double(rays.size());
  state.SetItemsProcessed(static_cast<std::int64_t>(traced));  // items_per_second = rays/s
  state.counters[what] = double(total) / traced;
  state.counters["triangles"] = double(w.visibility.triangleCount());
}

void BM_EmbreeRawCornell(benchmark::State& state) { rawCornell(state, false, "occluded_fraction"); }
BENCHMARK(BM_EmbreeRawCornell)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_EmbreeRawClosestCornell(benchmark::State& state) { rawCornell(state, true, "escaped_fraction"); }
BENCHMARK(BM_EmbreeRawClosestCornell)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

// radmesh's Visibility::visible on the same segments in batches of state.range(0), one thread:
// batch 10 is what one mi-oracle evaluation with N = 10 asks for (one partly filled packet).
void BM_VisibilityVisibleCornell(benchmark::State& state) {
  const CornellWorkload& w = cornell();
  const auto batch = static_cast<std::size_t>(state.range(0));
  const std::vector<Segment>& segments = w.segments;
  std::vector<std::uint8_t> out(segments.size());
  for (auto _ : state) {
    for (std::size_t i = 0; i < segments.size(); i += batch) {
      const std::size_t n = std::min(batch, segments.size() - i);
      w.visibility.visible(std::span(segments.data() + i, n), std::span(out.data() + i, n));
    }
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * std::int64_t(segments.size()));
}
BENCHMARK(BM_VisibilityVisibleCornell)->ArgName("batch")->Arg(10)->Arg(1 << 16)->UseRealTime()->Unit(benchmark::kMillisecond);

// The body of one mi-oracle evaluation, as the solver does it (N stratified point pairs on two
// top elements, one Visibility::visible call, N point kernels, MiOracle::error), one thread,
// over random pairs of top elements. Its rate is what the solver's oracle phase would reach
// with no per-round overhead; the gap down to BM_SolverMi's oracle_rays_per_s_in_oracle (same
// thread count) is that overhead.
void BM_OracleBodyCornell(benchmark::State& state) {
  const CornellWorkload& w = cornell();
  const RadiosityMesh mesh(w.scene);
  const int n = static_cast<int>(state.range(0));
  const auto patches = static_cast<std::uint32_t>(w.scene.patches.size());
  std::vector<Segment> segments(n);
  std::vector<std::uint8_t> visible(n);
  std::vector<double> kernel(n);
  constexpr std::uint64_t kPairs = 1 << 14;  // evaluations per benchmark iteration
  double errors = 0;
  std::uint64_t salt = 0;
  for (auto _ : state) {
    ++salt;
    for (std::uint64_t i = 0; i < kPairs; ++i) {
      RandomStream rng(7, salt, i);
      const ElementId receiver = mesh.topElement(std::uint32_t(rng.nextBits() % patches));
      const ElementId source = mesh.topElement(std::uint32_t(rng.nextBits() % patches));
      const Vec3& nr = mesh.normal(receiver);
      const Vec3& ns = mesh.normal(source);
      for (int k = 0; k < n; ++k)
        segments[k] = {mesh.samplePoint(receiver, (k + rng.uniform()) / n, rng.uniform()), nr,
                       mesh.samplePoint(source, (n - 1 - k + rng.uniform()) / n, rng.uniform()), ns};
      w.visibility.visible(segments, visible);
      for (int k = 0; k < n; ++k) kernel[k] = visible[k] ? pointKernel(segments[k].from, nr, segments[k].to, ns) : 0.0;
      OracleQuery q;
      q.receiverArea = mesh.area(receiver), q.sourceArea = mesh.area(source);
      q.receiverReflectance = mesh.material(receiver).reflectance.maxComponent();
      q.sourceRadiosity = 1.0;
      q.kernel = kernel;
      errors += MiOracle{}.error(q);
    }
    benchmark::DoNotOptimize(errors);
  }
  const double evaluations = double(state.iterations()) * double(kPairs);
  state.SetItemsProcessed(static_cast<std::int64_t>(evaluations));  // items_per_second = evaluations/s
  state.counters["shadow_rays_per_s"] = benchmark::Counter(evaluations * n, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_OracleBodyCornell)->ArgName("samples")->Arg(10)->Arg(4)->UseRealTime()->Unit(benchmark::kMillisecond);

// Sums of the solver's stats over the iterations of one benchmark run.
struct StatsSum {
  double iterations = 0, solverIterations = 0, radiosityRays = 0, oracleEvaluations = 0, oracleShadowRays = 0;
  double splits = 0, leaves = 0, bytesPerLeaf = 0, solverBytesPerLeaf = 0;
  double trace = 0, oracle = 0, refine = 0, total = 0, cpu = 0;
  void add(const SolverStats& s, const RadiosityMesh& mesh, double cpuSeconds) {
    cpu += cpuSeconds;
    iterations += 1;
    solverIterations += s.iterations;
    radiosityRays += double(s.radiosityRays);
    oracleEvaluations += double(s.oracleEvaluations);
    oracleShadowRays += double(s.oracleShadowRays);
    splits += double(s.splits);
    leaves += double(s.leaves);
    bytesPerLeaf += mesh.bytesPerLeaf();
    solverBytesPerLeaf += s.bytesPerLeaf;
    trace += s.secondsTrace, oracle += s.secondsOracle, refine += s.secondsRefine, total += s.secondsTotal;
  }
};

// Rates are computed from the solver's own clocks (not Google Benchmark's): rays/s over the
// whole solve, and the per-phase times (averaged per solve) show where the time goes.
void reportSolver(benchmark::State& state, const StatsSum& s, bool withOracle) {
  const double n = std::max(1.0, s.iterations);
  state.counters["radiosity_rays_per_s"] = s.radiosityRays / s.total;
  state.counters["radiosity_rays"] = s.radiosityRays / n;
  state.counters["leaves"] = s.leaves / n;
  state.counters["solver_iterations"] = s.solverIterations / n;
  state.counters["splits"] = s.splits / n;
  state.counters["bytes_per_leaf"] = s.bytesPerLeaf / n;               // mesh.bytesPerLeaf(): mesh only
  state.counters["solver_bytes_per_leaf"] = s.solverBytesPerLeaf / n;  // stats: mesh + solver arrays
  state.counters["s_total"] = s.total / n;
  state.counters["s_trace"] = s.trace / n;
  state.counters["s_oracle"] = s.oracle / n;
  state.counters["s_refine"] = s.refine / n;
  state.counters["cores_used"] = s.cpu / s.total;  // process CPU seconds per solver second
  state.counters["s_other"] = (s.total - s.trace - s.oracle - s.refine) / n;
  if (withOracle) {
    state.counters["oracle_evals"] = s.oracleEvaluations / n;
    state.counters["oracle_shadow_rays"] = s.oracleShadowRays / n;
    state.counters["oracle_rays_per_s_in_oracle"] = s.oracle > 0 ? s.oracleShadowRays / s.oracle : 0;
    state.counters["oracle_rays_per_s_total"] = s.oracleShadowRays / s.total;
  }
}

// One solve per iteration on a fresh RadiosityMesh; the iteration time is the solver's own
// secondsTotal, so the mesh construction (outside run()) is not counted.
StatsSum runSolves(benchmark::State& state, const SolverOptions& options) {
  const CornellWorkload& w = cornell();
  StatsSum sum;
  for (auto _ : state) {
    RadiosityMesh mesh(w.scene);
    const double cpu0 = processCpuSeconds();
    const Solution solution = solveHierarchicalMonteCarlo(mesh, w.visibility, options);
    const double cpu = processCpuSeconds() - cpu0;
    benchmark::DoNotOptimize(solution.radiosity.data());
    state.SetIterationTime(solution.stats.secondsTotal);
    sum.add(solution.stats, mesh, cpu);
  }
  return sum;
}

void BM_SolverPower(benchmark::State& state) {
  SolverOptions o;
  o.oracle = PowerOracle{};
  o.epsilon = 5e-4;
  o.monteCarlo.rays = 200000;
  o.monteCarlo.averagingIterations = 2;
  o.threads = static_cast<int>(state.range(0));
  reportSolver(state, runSolves(state, o), false);
}
BENCHMARK(BM_SolverPower)->ArgName("threads")->Arg(1)->Arg(2)->Iterations(3)->UseManualTime()->Unit(benchmark::kMillisecond);

void BM_SolverMi(benchmark::State& state) {
  SolverOptions o;
  o.oracle = MiOracle{};
  o.epsilon = 5e-4;
  o.kernelSamples = static_cast<int>(state.range(0));
  o.monteCarlo.rays = 200000;
  o.monteCarlo.averagingIterations = 2;
  o.threads = static_cast<int>(state.range(1));
  reportSolver(state, runSolves(state, o), true);
}
BENCHMARK(BM_SolverMi)
    ->ArgNames({"samples", "threads"})
    ->ArgsProduct({{10, 4}, {1, 2}})
    ->Iterations(3)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

// Peak resident set size of the process so far (Linux ru_maxrss is in KiB), in bytes.
double peakRssBytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_maxrss) * 1024.0;
}

// Memory after a big run (ε = 2e-6 gives ≈ 15k leaves on the Cornell box). The peak RSS is
// process-wide, so it is reported before and after these solves: in a full-suite run the
// earlier benchmarks may already have set it; run this one alone (--benchmark_filter=Memory)
// for the solver's own growth.
// The vertex gather and the display refinement after one power solve (solved once, outside the
// timing): gather rays per second, to hold against BM_EmbreeRawCornell's raw ray rate in the
// same run (a shadow ray and a closest-hit ray per two gather rays).
struct SolvedCornell {
  RadiosityMesh mesh;
  explicit SolvedCornell(const CornellWorkload& w) : mesh(w.scene) {
    SolverOptions o;
    o.oracle = PowerOracle{};
    o.epsilon = 5e-4;
    o.monteCarlo.rays = 200000;
    const Solution solution = solveHierarchicalMonteCarlo(mesh, w.visibility, o);
    mesh.storeRadiosity(solution.radiosity);
  }
};

void BM_VertexGatherCornell(benchmark::State& state) {
  const CornellWorkload& w = cornell();
  static const SolvedCornell solved(w);
  // The plain gather at --vertex-rays 256: no near hits, no fit, no extra vertex bounce rays.
  VertexGatherOptions options;
  options.lightSamples = options.bounceRays = 128;
  options.nearHitRadius = 0;
  options.fitPointsPerFace = 0;
  options.vertexBounceFactor = 1;
  options.threads = static_cast<int>(state.range(0));
  std::uint64_t rays = 0;
  for (auto _ : state) {
    VertexGatherStats stats;
    const std::vector<Rgb> b = gatherVertexRadiosity(solved.mesh, w.visibility, options, &stats);
    benchmark::DoNotOptimize(b.data());
    rays += stats.rays;
  }
  state.counters["vertices"] = static_cast<double>(solved.mesh.surface().n_vertices());
  state.counters["gather_rays_per_s"] = benchmark::Counter(static_cast<double>(rays), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_VertexGatherCornell)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

/// refineForDisplay on a fresh copy of the solved Cornell box per iteration (the copy untimed),
/// doubling its leaves (--display-share 0.5) with `gather` and state.range(0) threads; sets the
/// gather's rays per second and, per iteration, its rays at each stage.
void displayRefineCornell(benchmark::State& state, VertexGatherOptions gather) {
  const CornellWorkload& w = cornell();
  static const SolvedCornell solved(w);
  DisplayRefineOptions options;
  options.gather = gather;
  options.gather.threads = static_cast<int>(state.range(0));
  options.targetLeaves = 2 * solved.mesh.leafCount();
  options.minChildArea = 1e-5 * w.scene.totalArea();
  DisplayRefineStats total;
  for (auto _ : state) {
    state.PauseTiming();
    RadiosityMesh mesh = solved.mesh;
    state.ResumeTiming();
    DisplayRefineStats stats;
    const std::vector<Rgb> b = refineForDisplay(mesh, w.visibility, options, &stats);
    benchmark::DoNotOptimize(b.data());
    total.rays += stats.rays;
    total.vertexRays += stats.vertexRays;
    total.testPointRays += stats.testPointRays;
    total.fitPointRays += stats.fitPointRays;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["gather_rays_per_s"] = benchmark::Counter(static_cast<double>(total.rays), benchmark::Counter::kIsRate);
  state.counters["vertex_rays"] = static_cast<double>(total.vertexRays) / n;
  state.counters["test_point_rays"] = static_cast<double>(total.testPointRays) / n;
  state.counters["fit_point_rays"] = static_cast<double>(total.fitPointRays) / n;
}

void BM_DisplayRefineCornell(benchmark::State& state) {
  VertexGatherOptions gather;  // the plain gather at --vertex-rays 256, as BM_VertexGatherCornell
  gather.lightSamples = gather.bounceRays = 128;
  gather.nearHitRadius = 0;
  gather.fitPointsPerFace = 0;
  gather.vertexBounceFactor = 1;
  displayRefineCornell(state, gather);
}
BENCHMARK(BM_DisplayRefineCornell)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

// The whole display pass at refine's defaults, which are the library's (VertexGatherOptions{}:
// --vertex-rays 512, near-hit radius 4, --vertex-bounce-factor 4, 16 fit points per face, the
// fit's near hits read off the vertices): gather rays per second and per stage, against
// BM_EmbreeRawClosestCornell.
void BM_DisplayPassDefaultsCornell(benchmark::State& state) { displayRefineCornell(state, VertexGatherOptions{}); }
BENCHMARK(BM_DisplayPassDefaultsCornell)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_SolverMemory(benchmark::State& state) {
  SolverOptions o;
  o.oracle = PowerOracle{};
  o.epsilon = 2e-6;
  o.monteCarlo.rays = 200000;
  o.monteCarlo.averagingIterations = 2;
  o.threads = 2;
  cornell();  // load the scene first, so "before" includes it
  const double before = peakRssBytes();
  const StatsSum s = runSolves(state, o);
  reportSolver(state, s, false);
  state.counters["peak_rss_MiB_before"] = before / (1024.0 * 1024.0);
  state.counters["peak_rss_MiB"] = peakRssBytes() / (1024.0 * 1024.0);
}
BENCHMARK(BM_SolverMemory)->Iterations(3)->UseManualTime()->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace radmesh
