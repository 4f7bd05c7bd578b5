// Refinement oracles (paper eq. 1, 2, 15): error estimates from a prepared query, and the
// split decision shared by all of them.
#include "oracle/oracle.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <type_traits>
#include <utility>
#include <variant>

namespace radmesh {

namespace {

// Kernel samples are G ≥ 0 by precondition. A negative or non-finite sample (a caller bug, e.g.
// a cosine rounding below zero or an inf from coincident points) is treated as an occluded
// sample, G = 0, rather than poisoning the estimate with NaN.
double sanitisedKernel(double g) { return (std::isfinite(g) && g > 0) ? g : 0.0; }

// One pass over the samples: mean, minimum and maximum of the sanitised kernel.
struct KernelStats {
  double mean = 0, min = 0, max = 0;
};

KernelStats kernelStats(std::span<const double> kernel) {
  KernelStats stats;
  if (kernel.empty()) return stats;
  double sum = 0;
  stats.min = std::numeric_limits<double>::infinity();
  stats.max = 0;
  for (const double raw : kernel) {
    const double g = sanitisedKernel(raw);
    sum += g;
    stats.min = std::min(stats.min, g);
    stats.max = std::max(stats.max, g);
  }
  // The mean of values in [min, max] lies in [min, max]; rounding of the sum may push it a
  // unit out, which would make max − Ḡ or Ḡ − min slightly negative.
  stats.mean = std::clamp(sum / static_cast<double>(kernel.size()), stats.min, stats.max);
  return stats;
}

}  // namespace

double PowerOracle::error(const OracleQuery& q) const {
  return q.receiverReflectance * q.receiverArea * q.unoccludedFormFactor * q.sourceRadiosity;
}

double SmoothOracle::error(const OracleQuery& q) const {
  const KernelStats g = kernelStats(q.kernel);
  // A constant kernel (all samples equal, including all occluded) is perfectly smooth; the
  // shortcut keeps it exactly 0 despite the rounding of the mean.
  if (g.max == g.min) return 0;
  const double spread = std::max(g.max - g.mean, g.mean - g.min);
  return q.receiverReflectance * spread * q.sourceArea * q.sourceRadiosity;
}

double MiOracle::error(const OracleQuery& q) const {
  return q.receiverArea * q.receiverReflectance * q.sourceArea * q.sourceRadiosity * jensenGapLog2(q.kernel);
}

double UniformOracle::error(const OracleQuery& q) const { return std::max(q.receiverArea, q.sourceArea); }

double jensenGapLog2(std::span<const double> kernel) {
  const KernelStats g = kernelStats(kernel);
  // Empty, fully occluded and constant kernels: every sample equals the mean, so the gap is 0
  // exactly (and the division by Ḡ below is never by zero).
  if (g.max == g.min) return 0;
  // With r_k = G_k / Ḡ (so that (1/N) Σ r_k = 1) the gap of eq. 15 is
  //   (1/N) Σ G_k log2 G_k − Ḡ log2 Ḡ = Ḡ/ln2 · (1/N) Σ [r_k ln r_k − r_k + 1],
  // because Σ (r_k − 1) = 0. Every bracket is ≥ 0 (t ln t ≥ t − 1), so the sum has no
  // cancellation, cannot go negative, and is invariant under scaling of the kernel up to the
  // rounding of r_k: the estimate is linear in G (to a few ulps) as eq. 15 requires.
  const double invMean = 1 / g.mean;
  double sum = 0;
  for (const double raw : kernel) {
    const double r = sanitisedKernel(raw) * invMean;
    const double term = (r > 0 ? r * std::log(r) : 0.0) - r + 1;  // 0·log 0 = 0
    sum += std::max(term, 0.0);
  }
  return g.mean * sum / (static_cast<double>(kernel.size()) * std::numbers::ln2);
}

namespace {
// One name per alternative of Oracle, in the variant's order.
template <std::size_t... I>
constexpr std::array<std::string_view, sizeof...(I)> namesOf(std::index_sequence<I...>) {
  return {std::variant_alternative_t<I, Oracle>::name...};
}
constexpr auto kOracleNames = namesOf(std::make_index_sequence<std::variant_size_v<Oracle>>{});

template <std::size_t I = 0>
std::optional<Oracle> oracleAt(std::string_view name) {
  if constexpr (I == std::variant_size_v<Oracle>) {
    return std::nullopt;
  } else {
    if (name == std::variant_alternative_t<I, Oracle>::name) return Oracle{std::in_place_index<I>};
    return oracleAt<I + 1>(name);
  }
}
}  // namespace

std::optional<Oracle> oracleFromName(std::string_view name) { return oracleAt(name); }

std::span<const std::string_view> oracleNames() { return kOracleNames; }

std::string_view oracleName(const Oracle& oracle) {
  return std::visit([](const auto& o) { return std::decay_t<decltype(o)>::name; }, oracle);
}

double defaultEpsilon(const Oracle& oracle) {
  return std::visit([](const auto& o) { return std::decay_t<decltype(o)>::defaultEpsilon; }, oracle);
}

Refinement decideRefinement(double error, double threshold, double receiverArea, double sourceArea, const SplitLimits& limits) {
  // "Not greater" rather than "less or equal", so a NaN error is accepted instead of
  // refining forever.
  if (!(error > threshold)) return Refinement::Accept;
  // Equal areas split the receiver: it is the element the radiosity is stored on.
  const bool receiverIsLarger = receiverArea >= sourceArea;
  const Refinement larger = receiverIsLarger ? Refinement::SplitReceiver : Refinement::SplitSource;
  const Refinement smaller = receiverIsLarger ? Refinement::SplitSource : Refinement::SplitReceiver;
  const bool largerSplittable = receiverIsLarger ? limits.receiverSplittable : limits.sourceSplittable;
  const bool smallerSplittable = receiverIsLarger ? limits.sourceSplittable : limits.receiverSplittable;
  if (largerSplittable) return larger;
  if (smallerSplittable) return smaller;
  return Refinement::Accept;
}

}  // namespace radmesh
