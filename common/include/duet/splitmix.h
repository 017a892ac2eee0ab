#pragma once
// splitmix64 (Steele, Lea & Flood 2014; Vigna's reference code): the one 64-bit mixer duet's
// seeded streams are built on.

#include <cstdint>

namespace duet {

/// splitmix64's output for state `x`: (x + the golden-ratio increment), finalised. Consecutive
/// states give a stream; any 64-bit key gives a well-mixed seed.
inline std::uint64_t splitmix64(std::uint64_t x) {
  std::uint64_t z = x + 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace duet
