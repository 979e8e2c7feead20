#pragma once

// Pitch periods that SPTK's `excite` and lasyn read alike.
#include <cmath>
#include <limits>

namespace lasyn::testing_support {

// The nearest float pitch period (samples) at or above `period` whose F0, rate / period in
// double, converts back to the same period, so that SPTK's `excite` (reading periods) and lasyn
// (reading F0) start each frame from the same value.
inline float exact_period(double rate, float period) {
  while (rate / (rate / period) != period)
    period = std::nextafter(period, std::numeric_limits<float>::infinity());
  return period;
}

}  // namespace lasyn::testing_support
