// core/rng.hpp -- seeded, splittable random streams.
//
// RandomStream is xoshiro256** seeded through SplitMix64. split(i) derives an independent child
// stream from (this stream's seed, i) without drawing from the parent, so a sweep can give
// task i the stream root.split(i) and produce the same numbers on 1 or 2 threads. The
// distributions are written here (not std::uniform_real_distribution, whose output differs
// between standard libraries), so the numbers are the same on every platform.
#pragma once

#include <array>
#include <cstdint>

namespace core {

class RandomStream {
 public:
  explicit RandomStream(std::uint64_t seed = 1);

  //! A child stream determined by (seed of this stream, index); the parent is not advanced.
  RandomStream split(std::uint64_t index) const;
  //! The seed that identifies this stream.
  std::uint64_t seed() const { return seed_; }

  std::uint64_t next_u64();
  //! Uniform in [0, 1), 53 random bits.
  double uniform();
  //! Uniform in [a, b).
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  //! Standard normal (Box-Muller, caching the second value).
  double normal();

 private:
  std::uint64_t seed_;
  std::array<std::uint64_t, 4> s_{};
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace core
