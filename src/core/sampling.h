// Sampling helpers shared by the solvers and the reference: orthonormal bases and
// cosine-distributed directions.
#pragma once

#include <cmath>
#include <numbers>

#include "core/vec.h"

namespace radmesh {

/// Orthonormal basis (t, b) completing unit normal n (Duff et al. 2017, branchless).
inline void basisAround(const Vec3& n, Vec3& t, Vec3& b) {
  const double sign = std::copysign(1.0, n.z());
  const double a = -1.0 / (sign + n.z());
  const double c = n.x() * n.y() * a;
  t = Vec3(1.0 + sign * n.x() * n.x() * a, sign * c, -sign * n.x());
  b = Vec3(c, sign + n.y() * n.y() * a, -n.y());
}

/// Cosine-distributed unit direction around unit normal n from two uniform numbers in [0, 1):
/// pdf cosθ/π over the hemisphere (Malley's method).
inline Vec3 cosineDirection(const Vec3& n, double u1, double u2) {
  Vec3 t, b;
  basisAround(n, t, b);
  const double phi = 2.0 * std::numbers::pi * u2;
  const double sinTheta = std::sqrt(u1), cosTheta = std::sqrt(1.0 - u1);
  return (t * (sinTheta * std::cos(phi)) + b * (sinTheta * std::sin(phi)) + n * cosTheta).normalized();
}

}  // namespace radmesh
