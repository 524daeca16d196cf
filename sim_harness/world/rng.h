#pragma once
// A small seeded generator with fully specified output (SplitMix64), so the
// same seed gives bit-identical worlds on any standard library.

#include <cstdint>

namespace actformer::sim {

class Rng {
 public:
  explicit Rng(uint64_t seed) : state_(seed) {}
  // An independent stream for one entity of a seeded world.
  Rng(uint64_t seed, uint64_t stream) : state_(seed ^ (0xd1b54a32d192ed03ull * (stream + 1))) { next(); }

  uint64_t next() {
    uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1).
  double unit() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  bool chance(double p) { return unit() < p; }
  // Uniform in [0, n), n > 0.
  std::size_t index(std::size_t n) { return static_cast<std::size_t>(next() % n); }

 private:
  uint64_t state_;
};

}  // namespace actformer::sim
