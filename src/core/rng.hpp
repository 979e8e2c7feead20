#pragma once

#include <cstdint>

namespace lasyn {

// A seeded random number generator whose output is defined by this code alone (xoshiro256**
// seeded through splitmix64, Box-Muller normals), so that the same seed gives the same numbers
// with any compiler and standard library, unlike std::normal_distribution.
class Rng {
 public:
  explicit Rng(std::uint64_t seed);

  // An independent generator for sub-task `stream` (an utterance index, say): the result
  // depends only on this generator's seed and `stream`, not on how much it has been used.
  Rng fork(std::uint64_t stream) const;

  std::uint64_t next_u64();
  double uniform();                         // [0, 1)
  double uniform(double low, double high);  // [low, high)
  double normal();                          // mean 0, standard deviation 1
  double normal(double mean, double sd) { return mean + sd * normal(); }
  // Log-normal with the given mean and coefficient of variation (sd / mean) of the result.
  double lognormal_mean_cv(double mean, double cv);
  bool chance(double probability) { return uniform() < probability; }
  int integer(int low, int high);  // uniform in [low, high]

 private:
  std::uint64_t seed_;
  std::uint64_t state_[4];
};

}  // namespace lasyn
