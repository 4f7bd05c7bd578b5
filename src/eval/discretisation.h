// Information-theoretic discretisation error Δ = (Ic − Id)/Ic of a mesh (Feixas et al.; paper
// sections 2.2 and 3.1), with both mutual informations estimated from one set of global lines.
#pragma once

#include <cstdint>

#include "mesh/radiosity_mesh.h"
#include "visibility/visibility.h"

namespace radmesh {

/// The two visibility mutual informations (bits) and the discretisation error.
struct DiscretisationEstimate {
  /// Ic = ∫∫ (1/A_T) F(x,y) log2(A_T F(x,y)) dx dy, F the point-to-point form factor
  /// (estimated per input patch, so the same lines give the same Ic for any mesh).
  double continuousMI = 0;
  /// Id = Σ_i Σ_j a_i F_ij log2(F_ij / a_j) over the leaves, a_i = A_i / A_T.
  double discreteMI = 0;
  /// discreteMI minus the Miller–Madow estimate of its plug-in bias,
  /// Σ_i a_i (K_i − 1) / (2 N_i ln 2) with K_i the partners (environment included) seen from
  /// leaf i and N_i its segment ends; good while N_i ≫ K_i, under-corrects when sparser.
  double discreteMICorrected = 0;
  /// discreteMI − discreteMICorrected. When it is not small against Ic − Id (say > 10 %), the
  /// leaf pairs are undersampled and Δ is unreliable: cast more lines.
  double biasBits = 0;
  /// Δ = (Ic − Id) / Ic with the bias-corrected Id; 0 when Ic ≤ 0 (e.g. inside a sphere,
  /// where both are 0). Sampling noise can put it slightly outside [0, 1].
  double error = 0;
  /// The same with the raw plug-in Id (biased low: the plug-in Id is biased high).
  double errorUncorrected = 0;
  std::uint64_t lines = 0;      ///< global lines cast
  std::uint64_t segments = 0;   ///< surface-to-surface segments seen by two lit sides
  std::uint64_t leafPairs = 0;  ///< distinct leaf pairs those segments joined
};

/// Estimates Ic, Id and Δ with `lines` uniformly distributed random lines through the scene's
/// bounding sphere (uniform direction, uniform point on the perpendicular disc). Each line's
/// consecutive surface intersections whose lit sides face each other give a segment, a sample
/// of the form-factor kernel between the leaves at its ends; a lit-side end whose segment leaves
/// the scene or meets a back side counts towards that leaf's total only (F_ij then sums to
/// less than 1: open scenes, surfaces hidden inside closed objects).
/// F_ij = N_ij / N_i from the segment counts; Ic from the exact kernel at each segment.
/// Id's plug-in estimate is biased upwards by about (pairs per leaf)/(2 N_i ln 2) bits, so
/// lines must be well above leaves × (partners per leaf) for Δ to mean anything.
/// Cost: lines × (surface crossings + 1) closest-hit rays, parallel; deterministic in seed for
/// any thread count.
DiscretisationEstimate estimateDiscretisation(const RadiosityMesh& mesh, const Visibility& visibility, std::uint64_t lines,
                                              std::uint64_t seed);

/// estimateDiscretisation(...).error.
double discretisationError(const RadiosityMesh& mesh, const Visibility& visibility, std::uint64_t lines, std::uint64_t seed);

}  // namespace radmesh
