// Linear reconstruction of a piecewise-constant radiosity: a least-squares gradient per leaf,
// so a source leaf can shoot the variation inside it rather than its flat mean.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "core/rgb.h"
#include "core/vec.h"
#include "mesh/radiosity_mesh.h"

namespace radmesh {

/// d(r, g, b)/dx of one leaf's linear radiosity, in the leaf's plane; B(x) = B̄ + ∇B·(x − c),
/// with c the leaf's centroid, so the linear function's mean over the leaf is B̄ exactly.
struct RadiosityGradient {
  std::array<Vec3, 3> channel{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};

  /// B̄ + ∇B·offset, with offset = x − c.
  Rgb at(const Rgb& mean, const Vec3& offset) const {
    return {mean.r + channel[0].dot(offset), mean.g + channel[1].dot(offset), mean.b + channel[2].dot(offset)};
  }
  bool flat() const { return channel[0].isZero(0) && channel[1].isZero(0) && channel[2].isZero(0); }
};

/// How far a leaf's slope may go (radiosityGradients).
enum class SlopeLimit {
  /// Scaled down only until every corner is non-negative. For a source: its integral keeps
  /// the mean whatever the slope, and a leaf at a surface's edge keeps the slope its
  /// neighbours show (the floor leaves along a block's base).
  NonNegative,
  /// Also no corner beyond the smallest or largest value among the leaf and its neighbours
  /// (Barth-Jespersen). For point reads: an unlimited slope extrapolates past a leaf's
  /// neighbours where the light changes fastest, at a contact shadow.
  WithinNeighbours,
};

/// The gradient of every leaf in `leaves` (same order) from the constant values `radiosity`
/// (indexed by element): a least-squares plane through the centroids of the leaf and of its
/// neighbours that share a vertex with it, lie in its plane and have its material (a crease or
/// a material boundary is a real discontinuity, not a slope), each weighted by 1/distance²,
/// then scaled down as `limit` says, so B(x) >= 0 over the leaf either way. A leaf with fewer
/// than two such neighbours in independent directions stays constant; with NonNegative a
/// linear field is reproduced exactly wherever it is non-negative.
std::vector<RadiosityGradient> radiosityGradients(const RadiosityMesh& mesh, std::span<const ElementId> leaves,
                                                  std::span<const Rgb> radiosity, SlopeLimit limit);

/// What drawing points from one leaf's linear radiosity needs, computed once per leaf and
/// iteration: s, the channel sum of B̄ + ∇B·(x − c), at the leaf's corners (non-negative, as
/// radiosityGradients makes it), and the share of ∫s on a quad's first triangle (0, 1, 2).
struct LinearDensity {
  std::array<double, 4> corner{};
  double firstTriangle = 1;  ///< 1 for a triangle
};

/// The LinearDensity of every leaf in `leaves` (same order) with its gradient and mean.
std::vector<LinearDensity> linearDensities(const RadiosityMesh& mesh, std::span<const ElementId> leaves,
                                           std::span<const RadiosityGradient> gradients, std::span<const Rgb> radiosity);

/// A point of leaf e drawn with density proportional to s(x), from six uniforms in [0, 1). A
/// linear function on a triangle is Σ s_i·λ_i over its corners' values s_i, so the density is
/// a mixture: a triangle of the leaf by its integral of s (u0), one of its corners i by s_i
/// (u1), then λ_i from Beta(2, 2) (the uniform triangle's marginal 2(1 − λ) times λ; the
/// median of u2, u3, u4) and the rest of the point uniform on the opposite segment (u5). With
/// these origins a ray that carries A·s̄ (split over the channels as B(x)/s(x)) shoots the
/// linear radiosity with the constant leaf's per-ray power. Corners all 0: uniform.
Vec3 sampleLinearDensity(const RadiosityMesh& mesh, ElementId e, const LinearDensity& density,
                         const std::array<double, 6>& u);

}  // namespace radmesh
