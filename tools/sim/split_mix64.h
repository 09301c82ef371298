#pragma once
// SplitMix64: the simulator's seedable random numbers, tiny and identical on every
// platform and standard library (so a world is the same for the same seed everywhere).
// Each generator salts its seed differently so that worlds of one seed are independent.
#include <cstdint>

namespace adit::sim {

class SplitMix64 {
 public:
  explicit SplitMix64(uint64_t state) : state_(state) {}
  uint64_t next() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  // Uniform in [lo, hi), from the top 53 bits.
  double uniform(double lo, double hi) {
    const double u = static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0);
    return lo + (hi - lo) * u;
  }
  double sign() { return (next() & 1U) ? 1.0 : -1.0; }

 private:
  uint64_t state_;
};

}  // namespace adit::sim
