// Counter-based random numbers: every sample is a pure function of (seed, stream, index),
// so results do not depend on thread count or scheduling order.
#pragma once

#include <cstdint>

namespace radmesh {

/// SplitMix64 finaliser: a bijective 64-bit mix with good avalanche (Steele et al. 2014).
constexpr std::uint64_t mix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// A short sequence of uniform numbers owned by one ray, sample or element pair.
/// Construct it from the identifiers of the thing being sampled, never from shared state.
class RandomStream {
 public:
  /// seed: the user's seed; a, b: identifiers of what is sampled (e.g. iteration, ray index).
  constexpr RandomStream(std::uint64_t seed, std::uint64_t a, std::uint64_t b = 0)
      : state_(mix64(mix64(mix64(seed) ^ a) ^ (b * 0xD1B54A32D192ED03ull))) {}

  /// Next 64 random bits.
  constexpr std::uint64_t nextBits() { return mix64(state_ += 0x9E3779B97F4A7C15ull); }
  /// Uniform double in [0, 1): 53 random bits.
  constexpr double uniform() { return static_cast<double>(nextBits() >> 11) * 0x1.0p-53; }

 private:
  std::uint64_t state_;
};

}  // namespace radmesh
