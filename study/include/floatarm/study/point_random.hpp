#pragma once
// The random numbers of one point of a random sweep (random_sampler.hpp): a
// SplitMix64 generator (Steele, Lea & Flood 2014) whose start state is a hash
// of (seed, point index, stream) only. Point i therefore draws the same values
// whatever the sweep's count, the thread that builds it or the order points
// are built in, and on every machine: everything is 64-bit integer arithmetic,
// and a double in [0, 1) is 53 random bits times 2^-53 (not
// std::uniform_real_distribution, whose output the standard leaves to the
// library).

#include <cstdint>

namespace floatarm::study {

// What a point draws, each from a stream of its own, so adding one (say,
// joint offsets) leaves the others' values as they were.
enum class RandomStream : std::uint64_t { MassRatio = 1, Target = 2, JointOffsets = 3 };

// SplitMix64's output function: a bijective mix of all 64 bits.
constexpr std::uint64_t splitmix64_mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// SplitMix64's state increment (2^64 / φ, odd).
inline constexpr std::uint64_t kSplitMix64Gamma = 0x9E3779B97F4A7C15ULL;

class SplitMix64 {
 public:
  constexpr explicit SplitMix64(std::uint64_t state) : state_(state) {}

  constexpr std::uint64_t next() {
    state_ += kSplitMix64Gamma;
    return splitmix64_mix(state_);
  }

  // Uniform in [0, 1): the top 53 bits of next() times 2^-53 (exact in a double).
  constexpr double next_unit() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

 private:
  std::uint64_t state_;
};

// The generator of point `index` of a sweep seeded `seed`, for one stream.
constexpr SplitMix64 point_random(std::uint64_t seed, std::uint64_t index, RandomStream stream) {
  const std::uint64_t point = splitmix64_mix(splitmix64_mix(seed) ^ (index + kSplitMix64Gamma));
  return SplitMix64(splitmix64_mix(point ^ static_cast<std::uint64_t>(stream)));
}

}  // namespace floatarm::study
