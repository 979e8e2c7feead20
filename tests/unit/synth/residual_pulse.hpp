#pragma once

// A two-period residual frame for the excitation tests, N = 100 samples per period and
// Hann-windowed: a slow positive lobe of the open phase, then a sharp negative peak at the
// glottal closure (index N).

#include <cmath>
#include <numbers>
#include <vector>

namespace lasyn {

inline std::vector<double> residual_pulse() {
  constexpr int kHalf = 100;
  std::vector<double> e(2 * kHalf);
  for (int j = 0; j < 2 * kHalf; ++j) {
    const double x = j - kHalf;
    const double window = 0.5 - 0.5 * std::cos(std::numbers::pi * j / kHalf);
    e[j] = window * (0.4 * std::exp(-std::pow((x + 15) / 10, 2)) - std::exp(-std::pow(x / 1.5, 2)));
  }
  return e;
}

}  // namespace lasyn
