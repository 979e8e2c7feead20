#pragma once

// How far a signal is from a reference, relative to the reference's own size.
#include <cmath>
#include <vector>

namespace lasyn::testing_support {

// ||ours - theirs|| / ||theirs|| over theirs' samples.
inline double relative_rms(const std::vector<double>& ours, const std::vector<double>& theirs) {
  double difference = 0, energy = 0;
  for (std::size_t n = 0; n < theirs.size(); ++n) {
    difference += (ours[n] - theirs[n]) * (ours[n] - theirs[n]);
    energy += theirs[n] * theirs[n];
  }
  return std::sqrt(difference / energy);
}

}  // namespace lasyn::testing_support
