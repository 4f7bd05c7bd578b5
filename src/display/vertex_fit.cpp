// Vertex fit: least-squares vertex values from radiosity gathered over every face.
#include "display/vertex_fit.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>
#include <tbb/task_arena.h>

#include "core/random.h"
#include "core/threads.h"
#include "display/parallel_blocks.h"
#include "surface/polygon_fan.h"

namespace radmesh {

namespace {

constexpr std::uint64_t kFitStream = 1ull << 60;  // apart from vertices' (v) and test points' (1 << 63)
constexpr double kLeastTrust = 1e-6;              // the reweighting's floor (fitVertexValues)

/// A leaf face's polygon (OpenMesh vertex order, T-vertices included: any number of corners)
/// and its fan centre (area centroid) with the centre value's weight of every corner, as the
/// display computes them (FanCentreWeights). Reused from face to face, so its storage is kept.
struct FacePolygon {
  std::vector<std::uint32_t> vertex;
  std::vector<Vec3> position;
  std::vector<double> centreWeight;
  int n = 0;
  Vec3 centre = Vec3::Zero();
};

void polygonOf(const RadiosityMesh& mesh, ElementId e, FacePolygon& poly) {
  const SurfaceMesh& surface = mesh.surface();
  poly.vertex.clear();
  poly.position.clear();
  for (auto v : surface.fv_range(mesh.face(e))) {
    const auto& p = surface.point(v);
    poly.vertex.push_back(static_cast<std::uint32_t>(v.idx()));
    poly.position.emplace_back(p[0], p[1], p[2]);
  }
  poly.n = static_cast<int>(poly.vertex.size());
  const Vec3& normal = mesh.normal(e);
  double area = 0;
  Vec3 weighted = Vec3::Zero();
  for (int k = 1; k + 1 < poly.n; ++k) {
    const double a = (poly.position[k] - poly.position[0]).cross(poly.position[k + 1] - poly.position[0]).dot(normal);
    area += a;
    weighted += (poly.position[0] + poly.position[k] + poly.position[k + 1]) * (a / 3);
  }
  poly.centre = area > 0 ? Vec3(weighted / area) : poly.position[0];
  const FanCentreWeights weight = fanCentreWeights(
      poly.vertex.size(), [&](std::size_t i) -> const Vec3& { return poly.position[i]; }, normal, poly.centre);
  poly.centreWeight.clear();
  for (const Vec3& p : poly.position) poly.centreWeight.push_back(weight(p));
}

/// φ_j(x) of every corner j: the barycentric weights of x in the fan triangle (centre, v_k,
/// v_k+1) that holds it (largest smallest weight, negatives clamped), the centre's weight
/// shared by the corners as the display's centre value is (poly.centreWeight; unclamped).
void basisAt(const FacePolygon& poly, const Vec3& normal, const Vec3& x, std::vector<double>& phi) {
  phi.assign(static_cast<std::size_t>(poly.n), 0.0);
  double best = -std::numeric_limits<double>::infinity();
  int bestK = 0;
  std::array<double, 3> bestW{1, 0, 0};
  FanTriangle t;
  std::array<double, 3> w{};
  for (int k = 0; k < poly.n; ++k) {
    t.position = {poly.centre, poly.position[k], poly.position[(k + 1) % poly.n]};
    if (!fanWeights(t, x, normal, w)) continue;  // a T-vertex's collinear neighbours
    const double smallest = std::min({w[0], w[1], w[2]});
    if (smallest > best) best = smallest, bestK = k, bestW = w;
  }
  for (double& b : bestW) b = std::max(b, 0.0);
  const double sum = bestW[0] + bestW[1] + bestW[2];
  for (double& b : bestW) b /= sum;
  for (int j = 0; j < poly.n; ++j) phi[j] += bestW[0] * poly.centreWeight[j];
  phi[bestK] += bestW[1];
  phi[(bestK + 1) % poly.n] += bestW[2];
}

}  // namespace

VertexFitOptions fitOptions(const VertexGatherOptions& options) {
  VertexFitOptions fit;
  fit.pointsPerFace = options.fitPointsPerFace;
  const int perPoint = options.fitRaysPerPoint > 0 ? options.fitRaysPerPoint : options.lightSamples + options.bounceRays;
  fit.lightSamples = perPoint / 2;
  fit.bounceRays = perPoint - fit.lightSamples;
  fit.adaptiveError = options.adaptiveError;
  fit.nearHitsFromVertices = options.fitNearHitsFromVertices;
  fit.indirectReuse = options.indirectReuse;
  fit.relativeError = options.relativeError;
  fit.maxRayFactor = options.maxRayFactor;
  fit.precisionBudget = options.precisionBudget;
  fit.seed = options.seed;
  fit.threads = options.threads;
  return fit;
}

std::vector<Vec3> vertexFitPoints(const RadiosityMesh& mesh, std::span<const ElementId> leaves, const VertexFitOptions& options) {
  const int count = std::max(0, options.pointsPerFace);
  const int m = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(count))));
  std::vector<Vec3> points(leaves.size() * static_cast<std::size_t>(count));
  for (std::size_t i = 0; i < leaves.size(); ++i) {
    RandomStream rng(options.seed ^ 0x666974ull, kFitStream | leaves[i]);
    for (int k = 0; k < count; ++k) {
      // Jittered m×m strata first, the remainder unstratified.
      double u1 = rng.uniform(), u2 = rng.uniform();
      if (k < m * m) {
        u1 = (k / m + u1) / m;
        u2 = (k % m + u2) / m;
      }
      points[i * count + k] = mesh.samplePoint(leaves[i], u1, u2);
    }
  }
  return points;
}

void fitVertexValues(const RadiosityMesh& mesh, std::span<const ElementId> leaves, const VertexFitOptions& options,
                     std::span<const Vec3> points, std::span<const Rgb> values, std::span<GatherSample> vertexValues) {
  const std::size_t count = static_cast<std::size_t>(std::max(0, options.pointsPerFace));
  if (points.size() != leaves.size() * count || values.size() != points.size())
    throw std::invalid_argument("fitVertexValues: " + std::to_string(points.size()) + " points and " +
                                std::to_string(values.size()) + " values for " + std::to_string(leaves.size()) + " leaves × " +
                                std::to_string(count));
  if (vertexValues.size() != mesh.surface().n_vertices())
    throw std::invalid_argument("fitVertexValues: " + std::to_string(vertexValues.size()) + " vertex values for " +
                                std::to_string(mesh.surface().n_vertices()) + " vertices");
  using Index = Eigen::Index;
  const auto vertexCount = static_cast<Index>(vertexValues.size());
  std::vector<Eigen::Triplet<double>> triplets;  // the fit points' Σ w φφᵀ
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(vertexCount, 3);
  std::vector<double> cornerWeight(vertexValues.size(), 0.0);  // Σ over a vertex's faces of its corner sample's weight
  FacePolygon poly;
  std::vector<double> phi, local;  // local: the face's n×n block of Σ w φφᵀ
  for (std::size_t i = 0; i < leaves.size(); ++i) {
    const ElementId e = leaves[i];
    polygonOf(mesh, e, poly);
    const auto n = static_cast<std::size_t>(poly.n);
    const double pointWeight = mesh.area(e) / static_cast<double>(count + n);
    local.assign(n * n, 0.0);
    for (std::size_t k = 0; k < count; ++k) {
      basisAt(poly, mesh.normal(e), points[i * count + k], phi);
      const Rgb& b = values[i * count + k];
      for (std::size_t j = 0; j < n; ++j) {
        if (phi[j] == 0) continue;
        const auto row = static_cast<Index>(poly.vertex[j]);
        rhs(row, 0) += pointWeight * phi[j] * b.r;
        rhs(row, 1) += pointWeight * phi[j] * b.g;
        rhs(row, 2) += pointWeight * phi[j] * b.b;
        for (std::size_t c = 0; c < n; ++c) local[j * n + c] += pointWeight * phi[j] * phi[c];
      }
    }
    for (std::size_t j = 0; j < n; ++j) cornerWeight[poly.vertex[j]] += kFitCornerWeight * pointWeight;
    for (std::size_t j = 0; j < n; ++j)
      for (std::size_t c = 0; c < n; ++c)
        if (local[j * n + c] != 0)
          triplets.emplace_back(static_cast<Index>(poly.vertex[j]), static_cast<Index>(poly.vertex[c]), local[j * n + c]);
  }
  // A vertex on no leaf face: a unit row that keeps its value.
  std::vector<bool> covered(vertexValues.size(), false);
  for (const auto& t : triplets) covered[static_cast<std::size_t>(t.row())] = true;
  for (std::size_t v = 0; v < vertexValues.size(); ++v)
    if (cornerWeight[v] > 0) covered[v] = true;

  // Symmetric positive definite, and well conditioned once its diagonal is scaled out: every
  // vertex has its own sample (φ = 1 there) with weight > 0, and a row's off-diagonal entries
  // come from the few faces around it. So conjugate gradients with the diagonal as
  // preconditioner converge in a few dozen iterations at any mesh size, in O(nonzeros) memory
  // (a factorisation's fill-in grows faster). Started from the point values; serial, so the
  // result does not depend on the threads. `trust` scales each vertex's own sample.
  auto solve = [&](std::span<const double> trust, Eigen::MatrixXd& fitted) {
    std::vector<Eigen::Triplet<double>> all = triplets;
    Eigen::MatrixXd b = rhs;
    for (std::size_t v = 0; v < vertexValues.size(); ++v) {
      const auto row = static_cast<Index>(v);
      const Rgb& own = vertexValues[v].radiosity;
      const double w = covered[v] ? cornerWeight[v] * trust[v] : 1.0;
      all.emplace_back(row, row, w);
      b(row, 0) += w * own.r;
      b(row, 1) += w * own.g;
      b(row, 2) += w * own.b;
    }
    Eigen::SparseMatrix<double> normal(vertexCount, vertexCount);
    normal.setFromTriplets(all.begin(), all.end());  // sums duplicates
    Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper> solver;
    solver.setTolerance(1e-10);
    solver.setMaxIterations(1000);
    solver.compute(normal);
    Eigen::MatrixXd start(vertexCount, 3);
    for (Index v = 0; v < vertexCount; ++v) {
      const Rgb& own = vertexValues[static_cast<std::size_t>(v)].radiosity;
      start(v, 0) = own.r, start(v, 1) = own.g, start(v, 2) = own.b;
    }
    fitted = solver.solveWithGuess(b, start);
    return solver.info() == Eigen::Success;
  };
  std::vector<double> trust(vertexValues.size(), 1.0);
  Eigen::MatrixXd fitted;
  // Not expected for such a matrix; if it happens, the vertices keep their own values rather
  // than a refine losing its work.
  if (!solve(trust, fitted)) return;
  // One reweighting (Huber's M-estimator by iteratively reweighted least squares): a vertex
  // whose own sample disagrees with the surface its faces' points fit by more than its noise
  // allows (3σ) plus a tenth of that surface's value is an outlier, such as the corner of a
  // closed gap's face, which sees half the room while the face sees nothing; its sample's
  // weight falls as 1/|residual| beyond that.
  bool reweighted = false;
  for (std::size_t v = 0; v < vertexValues.size(); ++v) {
    if (!covered[v]) continue;
    const auto row = static_cast<Index>(v);
    const double fit = Rgb{fitted(row, 0), fitted(row, 1), fitted(row, 2)}.luminance();
    const double residual = std::abs(vertexValues[v].radiosity.luminance() - fit);
    const double allowed = 3 * std::sqrt(std::max(0.0, vertexValues[v].luminanceVariance)) + 0.1 * std::abs(fit);
    // Floored, so that a vertex whose fit and noise are both 0 keeps a (tiny) weight and the
    // system stays positive definite even where no fit point reaches the vertex.
    if (residual > allowed && residual > 0) trust[v] = std::max(kLeastTrust, allowed / residual), reweighted = true;
  }
  if (reweighted && !solve(trust, fitted)) return;
  for (Index v = 0; v < vertexCount; ++v)
    vertexValues[static_cast<std::size_t>(v)].radiosity = {std::max(0.0, fitted(v, 0)), std::max(0.0, fitted(v, 1)),
                                                           std::max(0.0, fitted(v, 2))};
}

std::size_t fitVertexValuesByGather(const RadiosityMesh& mesh, const PointGather& gather, const VertexFitOptions& options,
                                    std::span<GatherSample> vertexValues, std::uint64_t& rays, const CancelToken* cancel,
                                    std::span<const IndirectRecord> records) {
  const std::vector<ElementId> leaves = mesh.leaves();
  const std::vector<Vec3> points = vertexFitPoints(mesh, leaves, options);
  const std::size_t count = static_cast<std::size_t>(std::max(0, options.pointsPerFace));
  std::vector<GatherSample> samples(points.size());
  std::vector<std::uint64_t> traced(leaves.size(), 0);
  std::vector<int> factor(points.size(), 1);
  PointGather fitGather = gather;  // its own copy (sharing the solved leaves): its near hits may read the vertices
  if (options.nearHitsFromVertices) fitGather.readNearHitsFromVertices(vertexValues);
  if (options.indirectReuse > 0 && records.size() == vertexValues.size())
    fitGather.reuseIndirectFromVertices(records, options.indirectReuse);
  tbb::task_arena arena(workerThreads(options.threads));
  // One pass over the points with factor > 0 (the first with every factor 1).
  auto pass = [&](std::uint64_t streamTag) {
    parallelBlocks(arena, leaves.size(), 16, cancel, [&](std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i != end; ++i)
        for (std::size_t k = 0; k < count; ++k) {
          const std::size_t p = i * count + k;
          if (factor[p] > 0)
            samples[p] = fitGather.radiosityOnLeaf(points[p], leaves[i], kFitStream | leaves[i],
                                                   static_cast<std::uint64_t>(k) | streamTag, options.lightSamples * factor[p],
                                                   options.bounceRays * factor[p], options.adaptiveError, traced[i]);
        }
    });
  };
  pass(0);
  if (options.relativeError > 0) {
    factor = precisionPassFactors(samples, options.relativeError, options.maxRayFactor, options.precisionBudget);
    pass(kPrecisionStream);
  }
  rays += std::accumulate(traced.begin(), traced.end(), std::uint64_t{0});
  std::vector<Rgb> values(points.size());
  for (std::size_t p = 0; p < points.size(); ++p) values[p] = samples[p].radiosity;
  fitVertexValues(mesh, leaves, options, points, values, vertexValues);
  std::size_t reusing = 0;
  for (ElementId e : leaves) reusing += fitGather.reusesIndirectOn(e);
  return reusing;
}

}  // namespace radmesh
