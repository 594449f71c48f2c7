// A small deterministic random source: the same seed gives the same numbers on every platform and library
// (std::normal_distribution's algorithm is implementation-defined; this one is not).
#pragma once

#include <cmath>
#include <cstdint>

namespace cdpr::sim {

class Random {
 public:
  explicit Random(std::uint64_t seed = 1) : state_(seed ^ 0x9E3779B97F4A7C15ull) {}

  // splitmix64
  std::uint64_t Next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // [0, 1)
  double Uniform() { return static_cast<double>(Next() >> 11) * (1.0 / 9007199254740992.0); }
  // Standard normal (Box-Muller, one value per call).
  double Normal() {
    const double u1 = 1.0 - Uniform();  // (0, 1]
    const double u2 = Uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

 private:
  std::uint64_t state_;
};

// A seed for one stream (node, channel) derived from the run's seed, so adding a stream changes no other.
inline std::uint64_t StreamSeed(std::uint64_t run_seed, std::uint64_t node, std::uint64_t channel) {
  Random r(run_seed * 1000003ull + node * 7919ull + channel);
  return r.Next();
}

}  // namespace cdpr::sim
