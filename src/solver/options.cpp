// Solver names and the one validation of SolverOptions against solver_limits.
#include "solver/options.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <type_traits>

#include "core/error.h"

namespace radmesh {

namespace {
constexpr std::array<std::string_view, 2> kSolverNames{"hmc", "gather"};  // SolverKind's order
}  // namespace

std::string_view solverName(SolverKind kind) { return kSolverNames[static_cast<std::size_t>(kind)]; }

std::optional<SolverKind> solverFromName(std::string_view name) {
  for (std::size_t k = 0; k < kSolverNames.size(); ++k)
    if (name == kSolverNames[k]) return static_cast<SolverKind>(k);
  return std::nullopt;
}

std::span<const std::string_view> solverNames() { return kSolverNames; }

std::uint64_t averagingRays(const MonteCarloOptions& mc, std::size_t leaves) {
  // raysPerLeaf <= 1e6 and leaves < 2^32, so the product cannot overflow 64 bits.
  const std::uint64_t perLeaf = mc.raysPerLeaf * static_cast<std::uint64_t>(leaves);
  return std::max(mc.rays, std::min(perLeaf, solver_limits::kMaxRays));
}

namespace {

std::string shortNumber(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

/// The shorter of %g and the shortest exact exponent form, without '+' or exponent zeros
/// ("1e-8", "1e10", "1"): how the limits and defaults are written in the messages.
std::string compactNumber(double v) {
  std::string best = shortNumber(v);
  for (int digits = 0; digits < 17; ++digits) {
    char text[40];
    std::snprintf(text, sizeof text, "%.*e", digits, v);
    if (std::strtod(text, nullptr) != v) continue;
    std::string s = text;
    const std::size_t e = s.find('e');
    std::string exponent = s.substr(e + 1);
    const bool negative = exponent[0] == '-';
    exponent.erase(0, exponent.find_first_not_of("+-0"));
    s.resize(e);
    if (!exponent.empty()) {
      s += 'e';
      if (negative) s += '-';
      s += exponent;
    }
    if (s.size() < best.size()) best = s;
    break;
  }
  return best;
}

template <typename T>
std::string range(T low, T high) {
  if constexpr (std::is_floating_point_v<T>)
    return compactNumber(low) + " and " + compactNumber(high);
  else
    return std::to_string(low) + " and " + std::to_string(high);
}

}  // namespace

void validate(const SolverOptions& o) {
  namespace L = solver_limits;
  auto fail = [](const char* key, const std::string& problem) { throw SettingError(key, problem); };
  auto within = [](auto v, auto low, auto high) { return v >= low && v <= high; };
  if (!(o.epsilon > 0) || !std::isfinite(o.epsilon))
    fail("eps", "must be a positive number (got " + shortNumber(o.epsilon) + "); the defaults are " +
                    compactNumber(MiOracle::defaultEpsilon) + " (mi), " + compactNumber(PowerOracle::defaultEpsilon) +
                    " (power), " + compactNumber(SmoothOracle::defaultEpsilon) + " (smooth), " +
                    compactNumber(UniformOracle::defaultEpsilon) + " (uniform)");
  if (!within(o.kernelSamples, L::kMinKernelSamples, L::kMaxKernelSamples))
    fail("samples", "must be between " + range(L::kMinKernelSamples, L::kMaxKernelSamples) + " (got " +
                        std::to_string(o.kernelSamples) + ")");
  const MonteCarloOptions& mc = o.monteCarlo;
  if (!within(mc.rays, L::kMinRays, L::kMaxRays))
    fail("rays", "must be between " + std::to_string(L::kMinRays) + " and " + compactNumber(static_cast<double>(L::kMaxRays)) +
                     " (got " + std::to_string(mc.rays) + ")");
  if (!within(mc.iterations, L::kMinIterations, L::kMaxIterations))
    fail("iterations",
         "must be between " + range(L::kMinIterations, L::kMaxIterations) + " (got " + std::to_string(mc.iterations) + ")");
  if (!within(mc.averagingIterations, L::kMinAveragingIterations, L::kMaxAveragingIterations))
    fail("average", "must be between " + range(L::kMinAveragingIterations, L::kMaxAveragingIterations) + " (got " +
                        std::to_string(mc.averagingIterations) + ")");
  if (!within(mc.raysPerLeaf, L::kMinRaysPerLeaf, L::kMaxRaysPerLeaf))
    fail("rays_per_leaf", "must be between " + std::to_string(L::kMinRaysPerLeaf) + " and " +
                              compactNumber(static_cast<double>(L::kMaxRaysPerLeaf)) + " (got " + std::to_string(mc.raysPerLeaf) +
                              ")");
  if (!within(o.minArea, L::kMinMinArea, L::kMaxMinArea))  // false for NaN too
    fail("min_area", "must be between " + range(L::kMinMinArea, L::kMaxMinArea) + " (relative to the total scene area; got " +
                         shortNumber(o.minArea) + ")");
  if (!within(o.maxDepth, L::kMinMaxDepth, L::kMaxMaxDepth))
    fail("max_depth", "must be between " + range(L::kMinMaxDepth, L::kMaxMaxDepth) + " (got " + std::to_string(o.maxDepth) + ")");
  if (!within(o.threads, L::kMinThreads, L::kMaxThreads))
    fail("threads", "must be between " + std::to_string(L::kMinThreads) + " (all cores) and " + std::to_string(L::kMaxThreads));
  if (!within(o.maxElements, L::kMinMaxElements, L::kMaxMaxElements))
    fail("max_elements", "must be between " + std::to_string(L::kMinMaxElements) + " and " + std::to_string(L::kMaxMaxElements) +
                             " (the element budget)");
  if (!within(o.skyRays, L::kMinSkyRays, L::kMaxSkyRays))
    fail("sky_rays", "must be between " + range(L::kMinSkyRays, L::kMaxSkyRays) + " (got " + std::to_string(o.skyRays) + ")");
  if (!(mc.unshotFraction > 0 && mc.unshotFraction < 1)) fail("unshot_fraction", "must be in (0, 1)");
  const GatheringOptions& g = o.gathering;
  if (!(g.tolerance > 0 && g.tolerance < 1)) fail("gather_tolerance", "must be in (0, 1)");
  if (!within(g.maxIterations, L::kMinGatherIterations, L::kMaxGatherIterations))
    fail("gather_iterations", "must be between " + range(L::kMinGatherIterations, L::kMaxGatherIterations));
  if (!within(g.passes, L::kMinGatherPasses, L::kMaxGatherPasses))
    fail("gather_passes", "must be between " + range(L::kMinGatherPasses, L::kMaxGatherPasses));
}

}  // namespace radmesh
