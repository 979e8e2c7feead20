#include "synth/pulse_noise_excitation.hpp"

#include <fmt/format.h>

#include <cmath>
#include <string>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace lasyn {
namespace {

const char* const kWhere = "excitation";

// Pitch period in samples per frame, 0 for unvoiced frames.
std::vector<double> frame_periods(std::span<const double> f0, double sample_rate,
                                  int frame_period) {
  if (!std::isfinite(sample_rate) || sample_rate <= 0) {
    throw Error(kWhere, fmt::format("sample rate must be positive, got {:f}", sample_rate));
  }
  if (frame_period < 1) {
    throw Error(kWhere, fmt::format("frame period must be >= 1 sample, got {}", frame_period));
  }
  std::vector<double> periods(f0.size(), 0.0);
  for (std::size_t t = 0; t < f0.size(); ++t) {
    if (!std::isfinite(f0[t]) || f0[t] < 0 || f0[t] > sample_rate / 2) {
      throw Error(kWhere,
                  fmt::format("frame {}: F0 must be 0 (unvoiced) or in (0, {:f}] Hz, got {:f}", t,
                              sample_rate / 2, f0[t]));
    }
    if (f0[t] > 0) periods[t] = sample_rate / f0[t];
  }
  return periods;
}

}  // namespace

std::vector<PitchMark> pitch_marks(std::span<const double> f0, double sample_rate,
                                   int frame_period) {
  const std::vector<double> periods = frame_periods(f0, sample_rate, frame_period);
  std::vector<PitchMark> marks;
  double phase = 0;
  for (std::size_t t = 0; t < periods.size(); ++t) {
    if (periods[t] == 0) continue;
    if (t == 0 || periods[t - 1] == 0) phase = periods[t];
    const bool next_voiced = t + 1 < periods.size() && periods[t + 1] > 0;
    // Accumulated per sample, as excite does, so that pulse positions agree with it to the bit.
    const double step = next_voiced ? (periods[t + 1] - periods[t]) / frame_period : 0.0;
    double period = periods[t];
    for (int k = 0; k < frame_period; ++k) {
      phase += 1;
      if (phase >= period) {
        marks.push_back({t * frame_period + k, period});
        phase -= period;
      }
      period += step;
    }
  }
  return marks;
}

std::vector<double> pulse_noise_excitation(std::span<const double> f0,
                                           const ExcitationOptions& options) {
  const std::vector<PitchMark> marks = pitch_marks(f0, options.sample_rate, options.frame_period);
  const std::size_t period = options.frame_period;
  std::vector<double> excitation(f0.size() * period, 0.0);
  for (const PitchMark& mark : marks) excitation[mark.sample] = std::sqrt(mark.period);
  Rng rng(options.seed);
  for (std::size_t t = 0; t < f0.size(); ++t) {
    if (f0[t] > 0) continue;
    for (std::size_t n = t * period; n < (t + 1) * period; ++n) excitation[n] = rng.normal();
  }
  return excitation;
}

}  // namespace lasyn
