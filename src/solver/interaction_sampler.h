// The one interaction sampler both solvers use: the oracle's query for a (receiver, source)
// element pair and its N kernel samples (point pairs, shadow rays, G_k). Internal to the solver
// module.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "mesh/radiosity_mesh.h"
#include "oracle/oracle.h"
#include "solver/options.h"
#include "visibility/visibility.h"

namespace radmesh::solver_detail {

/// Per-thread buffers of one kernel sampling (no allocation once warmed up).
struct KernelScratch {
  std::vector<Segment> segments;
  std::vector<std::uint8_t> visible;
  std::vector<double> kernel;
  std::vector<int> sourceStratum;  ///< source stratum of sample k
};

/// A form factor estimated from N samples: their mean, and the variance of that mean from the
/// samples' own spread (s²/N; 0 for N = 1).
struct FormFactorEstimate {
  double mean = 0;
  double variance = 0;
};

/// Builds oracle queries and draws kernel samples over one mesh, for options.oracle and
/// options.kernelSamples. Thread-safe (const); the mesh may grow between calls (splits).
class InteractionSampler {
 public:
  InteractionSampler(const RadiosityMesh& mesh, const Visibility& visibility, const SolverOptions& options);

  /// Whether the oracle needs kernel samples (smooth, mi); the power oracle does not.
  bool needsKernelSamples() const { return needsKernel_; }

  /// The query without kernel samples: A_i, A_j, ρ_i, B_j = sourceRadiosity (scalar) and, for
  /// an oracle that needs no samples, the unoccluded disc estimate F̃_ij. Cost: O(1).
  OracleQuery query(ElementId receiver, ElementId source, double sourceRadiosity) const;

  /// N = options.kernelSamples stratified point pairs, one shadow ray each; returns G_k (0 when
  /// occluded), held in scratch until its next use. The first coordinate is stratified on both
  /// sides and the source strata are paired by a random permutation (Latin hypercube): every
  /// pair is then uniform on the product of the two elements, so Ḡ is unbiased. (A FIXED
  /// pairing, e.g. stratum k with N−1−k, visits only N of the N² stratum blocks and biases Ḡ —
  /// by +50 % for two squares sharing an edge, whose kernel peaks in one block.)
  /// The samples are a pure function of (seed, stream, receiver, source): a solver passes its
  /// iteration as the stream to redraw them, or a constant to keep them. Cost: N shadow rays.
  std::span<const double> sampleKernel(ElementId receiver, ElementId source, std::uint64_t stream, KernelScratch& scratch) const;

  /// Form factor F_ij of the pair from N = options.kernelSamples stratified receiver points
  /// x_k, each paired with a source point y_k as in sampleKernel: the mean of
  /// F(x_k → source polygon) · V(x_k, y_k), with Lambert's closed-form point-to-polygon F
  /// (formfactor.h). Unlike A_j·Ḡ, whose point kernel has infinite variance next to a shared
  /// edge (FACTS.md) and so comes out typically low with few samples, each term is bounded by 1:
  /// finite variance, unbiased when the source is wholly visible or wholly hidden from each x_k.
  /// With partial occlusion the visibility is weighted by area over the source rather than by
  /// the kernel (a second-order bias inside one element pair). Pure function of (seed, stream,
  /// receiver, source). Cost: N shadow rays and N Lambert sums.
  FormFactorEstimate sampleFormFactor(ElementId receiver, ElementId source, std::uint64_t stream, KernelScratch& scratch) const;

  /// The same samples as sampleFormFactor, split over `parts` (elements that tile the source,
  /// e.g. its leaves): formFactors[p].mean = (1/N) Σ_k V(x_k, y_k) · F(x_k → part p), with its
  /// variance (the parts share samples: their errors are correlated and sum to the source's).
  /// Lambert's F is additive over a tiling (the clipped parts tile the clipped source), so the
  /// parts sum to sampleFormFactor's value: the link's total transport is unchanged, and its
  /// share of each part follows the geometry seen from the receiver points rather than the
  /// parts' areas. Cost: N shadow rays and N·parts Lambert sums.
  void sampleFormFactorParts(ElementId receiver, ElementId source, std::uint64_t stream, std::span<const ElementId> parts,
                             std::span<FormFactorEstimate> formFactors, KernelScratch& scratch) const;

  /// The oracle's error for the query (one dispatch on options.oracle).
  double error(const OracleQuery& query) const;

 private:
  const RadiosityMesh& mesh_;
  const Visibility& visibility_;
  const SolverOptions& options_;
  bool needsKernel_ = false;
};

}  // namespace radmesh::solver_detail
