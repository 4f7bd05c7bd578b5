// Display refinement: rounds of (gather new vertices, estimate new leaves, split the worst).
#include "solver/display_refine.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "core/threads.h"
#include "solver/vertex_fit.h"

namespace radmesh {

namespace {

constexpr double kUnknown = -std::numeric_limits<double>::infinity();
constexpr std::uint64_t kTestPointStream = 1ull << 63;  // test points' streams, apart from vertices'

/// Estimated squared display error of leaf e (area × mean squared luminance error at the
/// points its split would add, noise removed), from its corners' gathered values; −1 when it
/// may not be split.
double displayError(const RadiosityMesh& mesh, const PointGather& gather, const DisplayRefineOptions& options,
                    std::span<const GatherSample> vertex, ElementId e, std::uint64_t& rays) {
  if (mesh.depth(e) >= options.maxDepth || !mesh.childrenAtLeast(e, options.minChildArea)) return -1;
  const int n = mesh.cornerCount(e);
  std::array<Vec3, 4> corner;
  std::array<const GatherSample*, 4> value;
  for (int k = 0; k < n; ++k) {
    corner[k] = mesh.corner(e, k);
    value[k] = &vertex[static_cast<std::size_t>(mesh.cornerVertex(e, k))];
  }
  const Vec3 centroid = mesh.centroid(e);
  const std::uint32_t patch = mesh.patch(e);
  double sum = 0;
  int points = 0;
  auto test = [&](const Vec3& p, double interpolated, double interpolationVariance) {
    const GatherSample g =
        gather.radiosityAt(nudgedInside(p, centroid), patch, kTestPointStream | e, static_cast<std::uint64_t>(points), rays);
    const double d = g.radiosity.luminance() - interpolated;
    sum += std::max(0.0, d * d - g.luminanceVariance - interpolationVariance);
    ++points;
  };
  for (int k = 0; k < n; ++k) {
    const GatherSample& a = *value[k];
    const GatherSample& b = *value[(k + 1) % n];
    test((corner[k] + corner[(k + 1) % n]) * 0.5, 0.5 * (a.radiosity.luminance() + b.radiosity.luminance()),
         0.25 * (a.luminanceVariance + b.luminanceVariance));
  }
  if (n == 4) {
    double mean = 0, variance = 0;
    for (int k = 0; k < 4; ++k) {
      mean += 0.25 * value[k]->radiosity.luminance();
      variance += 0.0625 * value[k]->luminanceVariance;
    }
    test((corner[0] + corner[1] + corner[2] + corner[3]) * 0.25, mean, variance);
  }
  return mesh.area(e) * sum / points;
}

}  // namespace

std::vector<Rgb> refineForDisplay(RadiosityMesh& mesh, const Visibility& visibility, const DisplayRefineOptions& options,
                                  DisplayRefineStats* stats, const CancelToken* cancel) {
  const auto start = std::chrono::steady_clock::now();
  const PointGather gather(mesh, visibility, options.gather);
  DisplayRefineStats done;
  std::vector<GatherSample> vertex;
  std::vector<double> error;  // per element; kUnknown until estimated
  std::size_t gathered = 0;   // vertices [0, gathered) hold their values

  auto gatherNewVertices = [&] {
    const std::size_t count = mesh.surface().n_vertices();
    vertex.resize(count);
    std::vector<std::uint32_t> fresh(count - gathered);
    std::iota(fresh.begin(), fresh.end(), static_cast<std::uint32_t>(gathered));
    gatherVertices(mesh, gather, options.gather, fresh, vertex, done.rays, cancel);
    gathered = count;
  };

  const ElementId firstNew = static_cast<ElementId>(mesh.elementCount());
  tbb::task_arena arena(workerThreads(options.gather.threads));
  while (true) {
    gatherNewVertices();
    const std::size_t room = options.targetLeaves > mesh.leafCount() ? (options.targetLeaves - mesh.leafCount()) / 3 : 0;
    if (room == 0) break;
    const std::vector<ElementId> leaves = mesh.leaves();
    error.resize(mesh.elementCount(), kUnknown);
    std::vector<ElementId> unknown;
    for (ElementId e : leaves)
      if (error[e] == kUnknown) unknown.push_back(e);
    std::vector<std::uint64_t> rays(unknown.size(), 0);
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, unknown.size(), 16), [&](const auto& range) {
        for (std::size_t i = range.begin(); i != range.end(); ++i)
          error[unknown[i]] = displayError(mesh, gather, options, vertex, unknown[i], rays[i]);
      });
    });
    done.rays += std::accumulate(rays.begin(), rays.end(), std::uint64_t{0});
    if (cancel) cancel->check();

    // The largest estimates, ties by id (deterministic), at most a quarter of the leaves.
    std::vector<ElementId> candidates;
    for (ElementId e : leaves)
      if (error[e] > 0) candidates.push_back(e);
    if (candidates.empty()) {
      done.stop = DisplayRefineStop::NoneMeasurable;
      break;
    }
    const std::size_t take = std::min({room, candidates.size(), std::max<std::size_t>(1, leaves.size() / 4)});
    std::partial_sort(candidates.begin(), candidates.begin() + static_cast<std::ptrdiff_t>(take), candidates.end(),
                      [&](ElementId a, ElementId b) { return error[a] != error[b] ? error[a] > error[b] : a < b; });
    candidates.resize(take);
    std::sort(candidates.begin(), candidates.end());
    for (ElementId e : candidates) mesh.split(e);
    done.splits += take;
    ++done.rounds;
  }

  // The final mesh's vertex values: fitted to the radiosity gathered over its faces.
  if (options.gather.fitPointsPerFace > 0)
    fitVertexValuesByGather(mesh, gather, fitOptions(options.gather), vertex, done.rays, cancel);
  std::vector<Rgb> radiosity(vertex.size());
  for (std::size_t v = 0; v < vertex.size(); ++v) radiosity[v] = vertex[v].radiosity;
  // A leaf this pass made holds its parent's solved mean, which is not its own: give it the
  // mean of its gathered corners, so the flat (per-face) colours follow the refinement too.
  // (After every gather: the bounce rays read the solved values.)
  for (ElementId e = firstNew; e < mesh.elementCount(); ++e) {
    if (!mesh.isLeaf(e)) continue;
    Rgb mean;
    const int n = mesh.cornerCount(e);
    for (int k = 0; k < n; ++k) mean += radiosity[static_cast<std::size_t>(mesh.cornerVertex(e, k))];
    mesh.setFaceRadiosity(mesh.face(e), mean * (1.0 / n));
  }
  done.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (stats) *stats = done;
  return radiosity;
}

}  // namespace radmesh
