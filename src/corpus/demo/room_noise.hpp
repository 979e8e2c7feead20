#pragma once

#include <array>

#include "core/rng.hpp"

namespace lasyn {

// The background of a quiet recording room: low-passed noise (ventilation, the microphone
// preamplifier) plus a faint mains hum, together about -65 dBFS RMS. A recording is never
// digital zero, and a pitch tracker or a mel-cepstral analysis must cope with that.
class RoomNoise {
 public:
  static constexpr double kLevelDbfs = -65;

  // The hum's phase is drawn from `rng`.
  RoomNoise(double sample_rate, Rng& rng);

  double next(Rng& rng);

 private:
  double pole_;
  double noise_scale_;
  // The hum comes from the recursion s[n] = 2 cos(w) s[n-1] - s[n-2], which needs no sine
  // per sample.
  double hum_coefficient_;
  std::array<double, 2> hum_{};
  double state_ = 0;
};

}  // namespace lasyn
