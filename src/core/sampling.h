// Sampling helpers shared by the solvers and the reference: orthonormal bases,
// cosine-distributed directions and a stratified 2D point set.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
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

/// cosineDirection() around one normal for many directions: the tangent frame is built once
/// (a gather's bounce rays all leave one point), and the direction needs no normalisation, as
/// the frame is orthonormal to rounding.
struct CosineFrame {
  Vec3 t, b, n;
  explicit CosineFrame(const Vec3& normal) : n(normal) { basisAround(normal, t, b); }
  Vec3 direction(double u1, double u2) const {
    // The azimuth's sine and cosine in single precision: a direction off by ~1e-7 rad moves a
    // hit 1 µm at 10 m, and the float functions cost half as much (they were 6 % of a gather).
    const float phi = static_cast<float>(2.0 * std::numbers::pi * u2);
    const double sinTheta = std::sqrt(u1), cosTheta = std::sqrt(1.0 - u1);
    return t * (sinTheta * static_cast<double>(std::cos(phi))) + b * (sinTheta * static_cast<double>(std::sin(phi))) +
           n * cosTheta;
  }
};

/// Point `index` of the first two dimensions of Sobol's sequence (van der Corput's radical
/// inverse in base 2, and Sobol's second dimension, direction numbers v_1 = 1/2,
/// v_j = v_{j-1} XOR v_{j-1}/2), each coordinate's 32 bits XORed with its `shift` (a random
/// digital shift, Kollig & Keller 2002). The two form a (0, 2)-sequence in base 2: any aligned
/// block of 2^k points, a prefix among them, is a (0, k, 2)-net (one point in each of the 2^k
/// boxes of area 2^-k of every dyadic shape), and a digital shift keeps it so. Why: a gather
/// that stops after its first 2^k samples has covered the light as evenly as its full count
/// would. Coordinates in [0, 1).
inline std::array<double, 2> sobol2D(std::uint32_t index, std::uint32_t shift1, std::uint32_t shift2) {
  std::uint32_t first = 0, second = 0, direction = 0x80000000u;
  for (int bit = 0; index != 0; ++bit, index >>= 1, direction ^= direction >> 1) {
    if (index & 1u) {
      first |= 0x80000000u >> bit;
      second ^= direction;
    }
  }
  return {static_cast<double>(first ^ shift1) * 0x1.0p-32, static_cast<double>(second ^ shift2) * 0x1.0p-32};
}

}  // namespace radmesh
