#include "synth/f0_estimator.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/error.hpp"
#include "synth/pitch_candidates.hpp"
#include "synth/pitch_tracking_dp.hpp"

namespace lasyn {

namespace {

// One frame of octave jump costs 0.5 ln2 + 1.5 ln2^2 ~ 1.07, several frames of strong
// voicing evidence; a glide of 0.2 octave per 25 ms costs under 0.03 per frame.
constexpr PitchTrackingWeights kJumpWeights{0.5, 1.5};
// Below 1 kHz the 10 ms correlation window holds too few samples to mean anything; below
// 20 Hz there is no voice, and the lag range would grow without bound.
constexpr double kMinSampleRate = 1000;
constexpr double kLowestMinF0 = 20;

// The number of frame centres i * hop that lie inside [0, samples).
std::size_t frame_count(std::size_t samples, double hop) {
  if (samples == 0) return 0;
  auto count = static_cast<std::size_t>(std::ceil(static_cast<double>(samples) / hop));
  while (count > 0 && static_cast<double>(count - 1) * hop >= static_cast<double>(samples)) {
    --count;
  }
  while (static_cast<double>(count) * hop < static_cast<double>(samples)) ++count;
  return count;
}

}  // namespace

F0Estimator::F0Estimator(double sample_rate, F0Options options)
    : sample_rate_(sample_rate), options_(options) {
  if (!(sample_rate >= kMinSampleRate) || !std::isfinite(sample_rate)) {
    throw Error(fmt::format("F0Estimator: sample rate {} Hz must be at least {} Hz", sample_rate,
                            kMinSampleRate));
  }
  if (!(options.min_f0 >= kLowestMinF0) || !std::isfinite(options.min_f0)) {
    throw Error(fmt::format("F0Estimator: min_f0 {} Hz must be at least {} Hz", options.min_f0,
                            kLowestMinF0));
  }
  if (!(options.max_f0 > options.min_f0) || !std::isfinite(options.max_f0)) {
    throw Error(fmt::format("F0Estimator: max_f0 {} Hz must be above min_f0 {} Hz", options.max_f0,
                            options.min_f0));
  }
  if (options.max_f0 > sample_rate / 4) {
    throw Error(
        fmt::format("F0Estimator: max_f0 {} Hz exceeds a quarter of the sample rate ({} Hz)",
                    options.max_f0, sample_rate / 4));
  }
  if (!(options.frame_period * sample_rate >= 1) || !std::isfinite(options.frame_period)) {
    throw Error(fmt::format("F0Estimator: frame period {} s is shorter than one sample",
                            options.frame_period));
  }
  if (!(options.voicing_threshold > 0 && options.voicing_threshold < 1)) {
    throw Error(fmt::format("F0Estimator: voicing threshold {} is not in (0, 1)",
                            options.voicing_threshold));
  }
  hop_ = options.frame_period * sample_rate;
}

std::vector<double> F0Estimator::Run(std::span<const float> samples) const {
  const PitchLattice lattice =
      find_pitch_candidates(samples, sample_rate_, options_, frame_count(samples.size(), hop_));
  return track_pitch(lattice, kJumpWeights);
}

}  // namespace lasyn
