// Counter-based random numbers keyed by (seed, stream, index) (docs/style.md practice 13):
// the value for one particle never depends on how many threads drew the others.
#pragma once

#include <cstdint>

namespace fbmr {

// Named streams so that two uses of the same seed never share numbers.
enum class RngStream : std::uint64_t {
  initialPositionX = 1,
  initialPositionY = 2,
  initialPositionZ = 3,
  phaseEncodeOrder = 10,
  packing = 20,
  velocityJitter = 21,
};

// SplitMix64 finaliser: a bijective 64-bit mix with good avalanche (Steele et al. 2014).
constexpr std::uint64_t mix64(std::uint64_t x) noexcept {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// 64 random bits for (seed, stream, index).
constexpr std::uint64_t randomBits(std::uint64_t seed, RngStream stream, std::uint64_t index) noexcept {
  return mix64(mix64(mix64(seed) ^ static_cast<std::uint64_t>(stream)) ^ index);
}

// Uniform double in [0, 1) with 53 random bits.
constexpr double uniform01(std::uint64_t seed, RngStream stream, std::uint64_t index) noexcept {
  return static_cast<double>(randomBits(seed, stream, index) >> 11) * 0x1.0p-53;
}

// Uniform integer in [0, n) (n > 0), by Lemire's multiply-shift (bias < n / 2^64).
inline std::uint64_t uniformBelow(std::uint64_t seed, RngStream stream, std::uint64_t index, std::uint64_t n) noexcept {
  __extension__ using Uint128 = unsigned __int128;
  const Uint128 product = static_cast<Uint128>(randomBits(seed, stream, index)) * n;
  return static_cast<std::uint64_t>(product >> 64);
}

}  // namespace fbmr
