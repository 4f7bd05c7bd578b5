// Oracle queries and kernel samples for element pairs, shared by both solvers.
#include "solver/interaction_sampler.h"

#include <algorithm>
#include <array>
#include <utility>
#include <variant>

#include "core/random.h"
#include "formfactor/formfactor.h"
#include "solver/solver_common.h"

namespace radmesh::solver_detail {

InteractionSampler::InteractionSampler(const RadiosityMesh& mesh, const Visibility& visibility, const SolverOptions& options)
    : mesh_(mesh), visibility_(visibility), options_(options), needsKernel_(solver_detail::needsKernelSamples(options)) {}

OracleQuery InteractionSampler::query(ElementId receiver, ElementId source, double sourceRadiosity) const {
  OracleQuery q;
  q.receiverArea = mesh_.area(receiver);
  q.sourceArea = mesh_.area(source);
  q.receiverReflectance = mesh_.material(receiver).reflectance.maxComponent();
  q.sourceRadiosity = sourceRadiosity;
  // Only the power oracle reads F̃ (the uniform one needs the areas alone).
  if (std::holds_alternative<PowerOracle>(options_.oracle))
    q.unoccludedFormFactor = discFormFactorEstimate(mesh_.centroid(receiver), mesh_.normal(receiver), mesh_.centroid(source),
                                                    mesh_.normal(source), q.sourceArea);
  return q;
}

namespace {

/// N stratified point pairs on (receiver, source) into scratch.segments: the first coordinate
/// stratified on both sides, the source strata paired by a random permutation (Latin hypercube).
void stratifiedPairs(const RadiosityMesh& mesh, ElementId receiver, ElementId source, int n, RandomStream& rng,
                     KernelScratch& scratch) {
  std::vector<Segment>& segments = scratch.segments;
  std::vector<int>& order = scratch.sourceStratum;
  segments.resize(n);
  order.resize(n);
  // Receiver stratum k meets source stratum order[k], a random permutation (Fisher–Yates).
  for (int k = 0; k < n; ++k) order[k] = k;
  for (int k = n - 1; k > 0; --k) std::swap(order[k], order[static_cast<int>(rng.uniform() * (k + 1))]);
  const Vec3& nr = mesh.normal(receiver);
  const Vec3& ns = mesh.normal(source);
  for (int k = 0; k < n; ++k) {
    const Vec3 x = mesh.samplePoint(receiver, (k + rng.uniform()) / n, rng.uniform());
    const Vec3 y = mesh.samplePoint(source, (order[k] + rng.uniform()) / n, rng.uniform());
    segments[k] = {x, nr, y, ns};
  }
}

}  // namespace

FormFactorEstimate InteractionSampler::sampleFormFactor(ElementId receiver, ElementId source, std::uint64_t stream,
                                                        KernelScratch& scratch) const {
  FormFactorEstimate f;
  sampleFormFactorParts(receiver, source, stream, std::span<const ElementId>(&source, 1), std::span<FormFactorEstimate>(&f, 1),
                        scratch);
  return f;
}

void InteractionSampler::sampleFormFactorParts(ElementId receiver, ElementId source, std::uint64_t stream,
                                               std::span<const ElementId> parts, std::span<FormFactorEstimate> formFactors,
                                               KernelScratch& scratch) const {
  const int n = options_.kernelSamples;
  RandomStream rng(options_.seed ^ 0x6F7261636C65ull, stream, pairKey(receiver, source));
  stratifiedPairs(mesh_, receiver, source, n, rng, scratch);
  scratch.visible.resize(n);
  visibility_.visible(scratch.segments, scratch.visible);
  std::array<Vec3, 4> polygon;
  for (std::size_t p = 0; p < parts.size(); ++p) {
    const int corners = mesh_.cornerCount(parts[p]);
    for (int k = 0; k < corners; ++k) polygon[k] = mesh_.corner(parts[p], k);
    const std::span<const Vec3> partPolygon(polygon.data(), static_cast<std::size_t>(corners));
    double sum = 0, sumSquares = 0;
    for (int k = 0; k < n; ++k)
      if (scratch.visible[k]) {
        const double f = pointToPolygonFormFactor(scratch.segments[k].from, scratch.segments[k].fromNormal, partPolygon);
        sum += f;
        sumSquares += f * f;
      }
    const double mean = sum / n;
    formFactors[p] = {mean, n > 1 ? std::max(0.0, sumSquares / n - mean * mean) / (n - 1) : 0.0};
  }
}

std::span<const double> InteractionSampler::sampleKernel(ElementId receiver, ElementId source, std::uint64_t stream,
                                                         KernelScratch& scratch) const {
  const int n = options_.kernelSamples;
  RandomStream rng(options_.seed ^ 0x6F7261636C65ull, stream, pairKey(receiver, source));
  stratifiedPairs(mesh_, receiver, source, n, rng, scratch);
  std::vector<Segment>& segments = scratch.segments;
  std::vector<std::uint8_t>& visible = scratch.visible;
  std::vector<double>& kernel = scratch.kernel;
  visible.resize(n);
  kernel.resize(n);
  const Vec3& nr = mesh_.normal(receiver);
  const Vec3& ns = mesh_.normal(source);
  visibility_.visible(segments, visible);
  for (int k = 0; k < n; ++k) kernel[k] = visible[k] ? pointKernel(segments[k].from, nr, segments[k].to, ns) : 0.0;
  return kernel;
}

double InteractionSampler::error(const OracleQuery& query) const {
  return std::visit([&](const auto& o) { return o.error(query); }, options_.oracle);
}

}  // namespace radmesh::solver_detail
