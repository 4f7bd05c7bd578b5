// Display refinement: rounds of (gather new vertices, estimate new leaves, split the worst).
#include "display/display_refine.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>

#include <tbb/task_arena.h>

#include "core/threads.h"
#include "display/parallel_blocks.h"
#include "display/vertex_fit.h"

namespace radmesh {

namespace {

constexpr double kUnknown = -std::numeric_limits<double>::infinity();
constexpr std::uint64_t kTestPointStream = 1ull << 63;  // test points' streams, apart from vertices'

constexpr int kMaxTestPoints = 5;  // a quad's four edge midpoints and its centre

/// The points a leaf's split would add (edge midpoints, a quad's centre), nudged inside, with
/// the Gouraud surface's luminance there (the mean of the corners it blends) and that value's
/// noise variance (from the corners' gathered variances). A midpoint a finer neighbour has
/// already made (a T-vertex of the leaf) has been gathered: `existing` names that vertex, and
/// its value is the point's, with no rays; -1 elsewhere.
struct TestPoints {
  int count = 0;
  std::array<Vec3, kMaxTestPoints> point;
  std::array<double, kMaxTestPoints> interpolated, interpolationVariance;
  std::array<int, kMaxTestPoints> existing{};
};

/// Whether leaf b's value can stand for leaf a's: one plane (kSamePlaneCosine), one material.
bool sameSurface(const RadiosityMesh& mesh, ElementId a, ElementId b) {
  const Scene& scene = mesh.scene();
  return mesh.normal(a).dot(mesh.normal(b)) >= kSamePlaneCosine &&
         scene.patches[mesh.patch(a)].material == scene.patches[mesh.patch(b)].material;
}

/// The half-edge of leaf e's face leaving its corner k (invalid if none: never, for a leaf).
SurfaceMesh::HalfedgeHandle outOfCorner(const RadiosityMesh& mesh, ElementId e, int k) {
  const SurfaceMesh& surface = mesh.surface();
  const int from = mesh.cornerVertex(e, k);
  for (auto he : surface.fh_range(mesh.face(e)))
    if (surface.from_vertex_handle(he).idx() == from) return he;
  return SurfaceMesh::HalfedgeHandle();
}

/// The OpenMesh vertex on leaf e's boundary between corners k and k + 1 at exactly their
/// midpoint (a finer neighbour's split made it; OpenMesh's double points make midpoints from
/// either side bit-identical), when every face around it is e's surface (sameSurface), so
/// its gathered value is the value of e's surface there; else -1.
int existingMidpoint(const RadiosityMesh& mesh, ElementId e, int k) {
  const SurfaceMesh& surface = mesh.surface();
  const auto to = surface.vertex_handle(static_cast<unsigned>(mesh.cornerVertex(e, (k + 1) % mesh.cornerCount(e))));
  const SurfaceMesh::Point mid =
      (surface.point(surface.vertex_handle(static_cast<unsigned>(mesh.cornerVertex(e, k)))) + surface.point(to)) * 0.5;
  auto h = outOfCorner(mesh, e, k);
  if (!h.is_valid()) return -1;
  for (auto v = surface.to_vertex_handle(h); v != to; h = surface.next_halfedge_handle(h), v = surface.to_vertex_handle(h)) {
    if (surface.point(v) != mid) continue;
    for (auto f : surface.vf_range(v))
      if (!sameSurface(mesh, e, mesh.elementOfFace(f))) return -1;
    return v.idx();
  }
  return -1;
}

/// The leaf across leaf e's edge k (corners k → k + 1) when that edge is a whole edge of it too
/// (no T-vertex on either side) and it is e's surface (sameSurface), with the index of that
/// edge among its own corners: the two leaves' test points there are one point.
/// {kNoElement, -1} else.
std::pair<ElementId, int> twinEdge(const RadiosityMesh& mesh, ElementId e, int k) {
  const SurfaceMesh& surface = mesh.surface();
  const int a = mesh.cornerVertex(e, k), b = mesh.cornerVertex(e, (k + 1) % mesh.cornerCount(e));
  const auto he = outOfCorner(mesh, e, k);
  if (!he.is_valid() || surface.to_vertex_handle(he).idx() != b) return {kNoElement, -1};  // a T-vertex between
  const auto opposite = surface.opposite_halfedge_handle(he);
  if (surface.is_boundary(opposite)) return {kNoElement, -1};
  const ElementId other = mesh.elementOfFace(surface.face_handle(opposite));
  if (!sameSurface(mesh, e, other)) return {kNoElement, -1};
  const int m = mesh.cornerCount(other);
  for (int j = 0; j < m; ++j)
    if (mesh.cornerVertex(other, j) == b && mesh.cornerVertex(other, (j + 1) % m) == a) return {other, j};
  return {kNoElement, -1};
}

TestPoints testPointsOf(const RadiosityMesh& mesh, std::span<const GatherSample> vertex, ElementId e) {
  TestPoints t;
  t.existing.fill(-1);
  const int n = mesh.cornerCount(e);
  std::array<Vec3, 4> corner;
  std::array<const GatherSample*, 4> value;
  for (int k = 0; k < n; ++k) {
    corner[k] = mesh.corner(e, k);
    value[k] = &vertex[static_cast<std::size_t>(mesh.cornerVertex(e, k))];
  }
  const Vec3 centroid = mesh.centroid(e);
  auto add = [&](const Vec3& p, double interpolated, double variance) {
    t.point[t.count] = nudgedInside(p, centroid);
    t.interpolated[t.count] = interpolated;
    t.interpolationVariance[t.count++] = variance;
  };
  // More than n corners on the face: it has T-vertices.
  const bool hasTVertices = mesh.surface().valence(mesh.face(e)) > static_cast<unsigned>(n);
  for (int k = 0; k < n; ++k) {
    const GatherSample& a = *value[k];
    const GatherSample& b = *value[(k + 1) % n];
    if (hasTVertices) t.existing[t.count] = existingMidpoint(mesh, e, k);
    add((corner[k] + corner[(k + 1) % n]) * 0.5, 0.5 * (a.radiosity.luminance() + b.radiosity.luminance()),
        0.25 * (a.luminanceVariance + b.luminanceVariance));
  }
  if (n == 4) {
    double mean = 0, variance = 0;
    for (int k = 0; k < 4; ++k) {
      mean += 0.25 * value[k]->radiosity.luminance();
      variance += 0.0625 * value[k]->luminanceVariance;
    }
    add((corner[0] + corner[1] + corner[2] + corner[3]) * 0.25, mean, variance);
  }
  return t;
}

/// Estimated squared display error of a leaf of area `area` from its test points and the
/// radiosity gathered there: area × mean squared luminance error, noise removed.
double displayError(double area, const TestPoints& t, std::span<const GatherSample> gathered) {
  double sum = 0;
  for (int k = 0; k < t.count; ++k) {
    const double d = gathered[k].radiosity.luminance() - t.interpolated[k];
    sum += std::max(0.0, d * d - gathered[k].luminanceVariance - t.interpolationVariance[k]);
  }
  return area * sum / t.count;
}

}  // namespace

std::vector<Rgb> refineForDisplay(RadiosityMesh& mesh, const Visibility& visibility, const DisplayRefineOptions& options,
                                  DisplayRefineStats* stats, const CancelToken* cancel) {
  const auto start = std::chrono::steady_clock::now();
  const PointGather gather(mesh, visibility, options.gather);
  DisplayRefineStats done;
  std::vector<GatherSample> vertex;
  std::vector<IndirectRecord> records;  // per vertex, for the caching (gather.indirectReuse > 0)
  std::vector<double> error;  // per element; kUnknown until estimated
  std::size_t verticesGathered = 0;  // vertices [0, verticesGathered) hold their values

  auto gatherNewVertices = [&] {
    const std::size_t count = mesh.surface().n_vertices();
    vertex.resize(count);
    if (options.gather.indirectReuse > 0) records.resize(count);
    std::vector<std::uint32_t> fresh(count - verticesGathered);
    std::iota(fresh.begin(), fresh.end(), static_cast<std::uint32_t>(verticesGathered));
    done.verticesInterpolated += gatherVertices(mesh, gather, options.gather, fresh, vertex, done.vertexRays, cancel, records);
    done.vertices += fresh.size();
    verticesGathered = count;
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
    // The splittable leaves' test points, gathered (then the precision pass over them).
    std::vector<ElementId> tested;
    for (ElementId e : unknown) {
      if (mesh.depth(e) >= options.maxDepth || !mesh.childrenAtLeast(e, options.minChildArea))
        error[e] = -1;
      else
        tested.push_back(e);
    }
    std::vector<TestPoints> points(tested.size());
    std::vector<std::size_t> first(tested.size() + 1, 0);  // leaf i's samples: [first[i], first[i + 1])
    for (std::size_t i = 0; i < tested.size(); ++i) {
      points[i] = testPointsOf(mesh, vertex, tested[i]);
      first[i + 1] = first[i] + static_cast<std::size_t>(points[i].count);
    }
    for (const TestPoints& t : points) {
      done.testPoints += static_cast<std::size_t>(t.count);
      for (int k = 0; k < t.count; ++k) done.testPointsAtVertices += t.existing[k] >= 0;
    }
    // A midpoint two tested leaves share (a whole edge of both, one plane and material) is
    // gathered once, by the leaf of the smaller id, and read by the other: in a conforming
    // region every inner edge's midpoint was gathered twice, a few thousandths of the leaf
    // apart.
    constexpr std::size_t kOwn = std::numeric_limits<std::size_t>::max();
    std::vector<std::size_t> copyFrom(first.back(), kOwn);
    {
      std::vector<std::size_t> indexOf(mesh.elementCount(), kOwn);
      for (std::size_t i = 0; i < tested.size(); ++i) indexOf[tested[i]] = i;
      for (std::size_t i = 0; i < tested.size(); ++i) {
        const int n = mesh.cornerCount(tested[i]);
        for (int k = 0; k < n; ++k) {
          if (points[i].existing[k] >= 0) continue;
          const auto [other, j] = twinEdge(mesh, tested[i], k);
          if (other == kNoElement || other > tested[i] || indexOf[other] == kOwn) continue;
          copyFrom[first[i] + static_cast<std::size_t>(k)] = first[indexOf[other]] + static_cast<std::size_t>(j);
          ++done.testPointsShared;
        }
      }
    }
    std::vector<GatherSample> gathered(first.back());
    std::vector<int> factor(gathered.size(), 1);
    std::vector<std::uint64_t> rays(tested.size(), 0);
    // On a leaf whose corners' indirect light may be reused within kNearbyReuseShare ×
    // gather.indirectReuse × their harmonic distance the test points take it from them: what
    // is left to test there is the direct light, where the indirect is as linear as the
    // display. At the fit's full radius the Cornell box's raw Gouraud rose 5.6 % in seed 3
    // (0.00863 → 0.00911); at 0.4 of it seeds 1-3 and the cube room's are as without, and
    // WusonOBJ under a sky stops at 18 015 faces instead of 23 796, raw Gouraud 0.0229
    // instead of 0.0231, for 88.0 M rays instead of 94.6 M.
    PointGather testGather = gather;
    if (options.gather.indirectReuse > 0)
      testGather.reuseIndirectFromVertices(records, kNearbyReuseShare * options.gather.indirectReuse);
    auto pass = [&](std::uint64_t streamTag) {
      parallelBlocks(arena, tested.size(), 16, cancel, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i != end; ++i) {
          const ElementId e = tested[i];
          for (int k = 0; k < points[i].count; ++k) {
            const std::size_t p = first[i] + static_cast<std::size_t>(k);
            if (points[i].existing[k] >= 0) {
              // A T-vertex gathered with more rays than a test point gets: read it.
              gathered[p] = vertex[static_cast<std::size_t>(points[i].existing[k])];
              continue;
            }
            if (factor[p] > 0 && copyFrom[p] == kOwn)
              gathered[p] = testGather.radiosityOnLeaf(
                  points[i].point[k], e, kTestPointStream | e, static_cast<std::uint64_t>(k) | streamTag,
                  options.gather.lightSamples * factor[p], options.gather.bounceRays * factor[p],
                  options.gather.adaptiveError, rays[i]);
          }
        }
      });
    };
    auto copyShared = [&] {
      for (std::size_t p = 0; p < gathered.size(); ++p)
        if (copyFrom[p] != kOwn) gathered[p] = gathered[copyFrom[p]];
    };
    pass(0);
    copyShared();
    if (options.gather.relativeError > 0) {
      factor = precisionPassFactors(gathered, options.gather.relativeError, options.gather.maxRayFactor,
                                    options.gather.precisionBudget);
      pass(kPrecisionStream);
      copyShared();
    }
    for (std::size_t i = 0; i < tested.size(); ++i)
      error[tested[i]] = displayError(mesh.area(tested[i]), points[i],
                                      std::span(gathered).subspan(first[i], first[i + 1] - first[i]));
    done.testPointRays += std::accumulate(rays.begin(), rays.end(), std::uint64_t{0});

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
  if (options.gather.fitPointsPerFace > 0) {
    done.fitFacesReusing = fitVertexValuesByGather(mesh, gather, fitOptions(options.gather), vertex, done.fitPointRays, cancel, records);
    done.fitFaces = mesh.leafCount();
  }
  done.rays = done.vertexRays + done.testPointRays + done.fitPointRays;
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
