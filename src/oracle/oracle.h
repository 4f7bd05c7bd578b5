// Refinement oracles: pure values that estimate the error of one receiver–source interaction
// from a prepared query (paper eq. 1, 2, 15; DESIGN.md). No mesh, no Embree.
#pragma once

#include <optional>
#include <span>
#include <string_view>
#include <variant>

namespace radmesh {

/// What an oracle's error is, which sets what ε multiplies (solver/solver_common.h).
enum class ErrorUnit {
  Power,      ///< compared with ε · Φ_max, the strongest emitting patch's power
  Radiosity,  ///< compared with ε · E_max, that emitter's radiosity
  Area,       ///< compared with ε · the total scene area
};

/// What an oracle needs to know about one interaction. Scalars are the max RGB component.
struct OracleQuery {
  double receiverArea = 0;          ///< A_i
  double sourceArea = 0;            ///< A_j
  double receiverReflectance = 0;   ///< ρ_i (scalar)
  double sourceRadiosity = 0;       ///< B_j (scalar) being propagated
  double unoccludedFormFactor = 0;  ///< F̃_ij, used by the power oracle only
  std::span<const double> kernel;   ///< G_k = G(x_k, y_k)·V for k < N (empty for power)
};

/// Power-based oracle (paper eq. 1): e = ρ_i · A_i · F̃_ij · B_j. Needs no kernel samples.
struct PowerOracle {
  static constexpr bool needsKernelSamples = false;
  static constexpr ErrorUnit errorUnit = ErrorUnit::Power;
  static constexpr std::string_view name = "power";
  /// ε for this oracle when the user gives none: RenderPark's default.
  static constexpr double defaultEpsilon = 5e-4;
  double error(const OracleQuery& q) const;
};

/// Classic kernel-smoothness oracle (paper eq. 2), a RADIOSITY error as in the paper:
///   e = ρ_i · max(Gmax − Ḡ, Ḡ − Gmin) · A_j · B_j.
/// The solver compares it with ε · E_max (the strongest emitter's radiosity), not with a
/// power. Along a shared edge G ∝ 1/s² and A_j ∝ s², so e does not shrink as elements shrink:
/// the over-refinement the paper's MI oracle (which carries A_i) avoids.
struct SmoothOracle {
  static constexpr bool needsKernelSamples = true;
  static constexpr ErrorUnit errorUnit = ErrorUnit::Radiosity;
  static constexpr std::string_view name = "smooth";
  /// ε for this oracle when the user gives none (its threshold is ε · E_max, a radiosity).
  static constexpr double defaultEpsilon = 1e-3;
  double error(const OracleQuery& q) const;
};

/// Mutual-information oracle (paper eq. 15):
///   e = A_i · ρ_i · A_j · B_j · [ (1/N) Σ G_k log2 G_k − Ḡ log2 Ḡ ],  0·log 0 = 0.
struct MiOracle {
  static constexpr bool needsKernelSamples = true;
  static constexpr ErrorUnit errorUnit = ErrorUnit::Power;
  static constexpr std::string_view name = "mi";
  /// ε for this oracle when the user gives none (the MI bracket is smaller than the power
  /// oracle's form factor, so it needs a smaller ε for a comparable mesh).
  static constexpr double defaultEpsilon = 1e-4;
  double error(const OracleQuery& q) const;
};

/// Uniform subdivision, the baseline every adaptive oracle must beat (issue 9): the error is
/// the larger element's area, e = max(A_i, A_j), compared with ε · (total scene area), so every
/// element a ray reaches is split until it is at most ε of the scene area; the leaves of a patch
/// then all have the same area, in (ε/4, ε] of the scene's (the quadtree's factor of 4), whatever
/// the lighting. ε is a relative element area, like min-area. Needs no kernel samples.
struct UniformOracle {
  static constexpr bool needsKernelSamples = false;
  static constexpr ErrorUnit errorUnit = ErrorUnit::Area;
  static constexpr std::string_view name = "uniform";
  /// ε when the user gives none: elements of at most 1e-3 of the scene area, ~2000 leaves on
  /// the Cornell box (the leaves lie in (2.5e-4, 1e-3] of the scene area).
  static constexpr double defaultEpsilon = 1e-3;
  double error(const OracleQuery& q) const;
};

/// The kernel-based oracles return 0 for an empty kernel (nothing to judge) and treat a
/// negative or non-finite sample as 0, like jensenGapLog2. error() never allocates.

/// One of the oracles; the solver dispatches once, outside its hot loop (std::visit).
using Oracle = std::variant<PowerOracle, SmoothOracle, MiOracle, UniformOracle>;

/// The oracle called `name` ("power", "smooth", "mi" or "uniform", case-sensitive); empty for any other.
std::optional<Oracle> oracleFromName(std::string_view name);
/// Every name oracleFromName accepts, in the variant's order (power, smooth, mi, uniform).
std::span<const std::string_view> oracleNames();
/// The name oracleFromName accepts for this oracle ("power", "smooth", "mi" or "uniform").
std::string_view oracleName(const Oracle& oracle);

/// Default ε of each oracle (its `defaultEpsilon` member): their errors differ in scale (the MI
/// bracket is smaller than the power oracle's form factor, the classic error is a radiosity),
/// so one ε would give very different meshes. The defaults give the Cornell box 750–900 leaves
/// with the default rays.
double defaultEpsilon(const Oracle& oracle);

/// Jensen gap of t·log2 t over the samples: (1/N) Σ G_k log2 G_k − Ḡ log2 Ḡ  (≥ 0).
/// Precondition G_k ≥ 0 and finite; a sample violating it counts as G_k = 0 (occluded).
/// Exactly 0 for an empty, all-zero or constant kernel. Cost: two passes, no allocation.
double jensenGapLog2(std::span<const double> kernel);

/// What to do with one interaction.
enum class Refinement { Accept, SplitReceiver, SplitSource };

/// Limits that hold for every oracle (the solver's, not the oracle's).
struct SplitLimits {
  bool receiverSplittable = true;  ///< above the minimum area and below the maximum depth
  bool sourceSplittable = true;
};

/// Decision rule: refine when error > threshold (ε · Φ_max); then split the larger element
/// (by area) if it may be split, else the other one, else accept. Equal areas count the
/// receiver as the larger; a NaN error is accepted (never refines forever).
Refinement decideRefinement(double error, double threshold, double receiverArea, double sourceArea, const SplitLimits& limits);

}  // namespace radmesh
