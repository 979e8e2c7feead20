#include "synth/harmonic_noise_ratio.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

#include "core/error.hpp"
#include "synth/fft.hpp"

namespace lasyn {
namespace {

constexpr const char* kWhere = "harmonic-to-noise ratio";
constexpr std::size_t kZeroPadding = 4;  // FFT points per window sample, at least

void check_rate_and_options(double rate, const HarmonicNoiseOptions& o) {
  if (!std::isfinite(rate) || rate < 1000)
    throw Error(kWhere, fmt::format("sample rate {} Hz is not a finite value >= 1000", rate));
  const double nyquist = rate / 2;
  if (!std::isfinite(o.cutoff) || o.cutoff <= 0 || o.cutoff >= nyquist)
    throw Error(kWhere, fmt::format("cutoff {} Hz is not in (0, {})", o.cutoff, nyquist));
  if (!std::isfinite(o.upper) || (o.upper != 0 && (o.upper <= o.cutoff || o.upper > nyquist))) {
    throw Error(kWhere, fmt::format("upper edge {} Hz is neither 0 nor in ({}, {}]", o.upper,
                                    o.cutoff, nyquist));
  }
  if (!std::isfinite(o.periods) || o.periods < 1 || o.periods > 64)
    throw Error(kWhere, fmt::format("window of {} periods is not in [1, 64]", o.periods));
  if (!std::isfinite(o.half_width) || o.half_width <= 0 || o.half_width >= 0.5) {
    throw Error(kWhere,
                fmt::format("harmonic half-width {} of F0 is not in (0, 0.5)", o.half_width));
  }
}

bool f0_in_range(double f0, double rate) { return std::isfinite(f0) && f0 >= 20 && f0 < rate / 2; }

void check_samples(std::span<const float> samples, std::size_t begin, std::size_t end) {
  for (std::size_t i = begin; i < end; ++i) {
    if (!std::isfinite(samples[i])) throw Error(kWhere, fmt::format("sample {} is not finite", i));
  }
}

// Measures frames of one signal with one set of options, keeping the FFT's tables (rebuilt when
// F0 moves the window across a power of two) and its buffers between frames.
class FrameMeter {
 public:
  FrameMeter(std::span<const float> samples, double rate, const HarmonicNoiseOptions& options)
      : samples_(samples),
        rate_(rate),
        options_(options),
        upper_(options.upper == 0 ? rate / 2 : options.upper) {}

  std::size_t window_length(double f0) const {
    return static_cast<std::size_t>(std::lround(options_.periods * rate_ / f0));
  }

  // The window's first sample, which may lie before the signal's start.
  static std::ptrdiff_t window_start(std::size_t centre, std::size_t length) {
    return static_cast<std::ptrdiff_t>(centre) - static_cast<std::ptrdiff_t>(length / 2);
  }

  std::optional<double> measure(std::size_t centre, double f0) {
    windowed_frame(centre, window_length(f0));
    fft_->forward_real(frame_, spectrum_);
    const double bin_hz = rate_ / static_cast<double>(frame_.size());
    double harmonic = 0, noise = 0;
    for (std::size_t k = 0; k < spectrum_.size(); ++k) {
      const double f = static_cast<double>(k) * bin_hz;
      if (f < options_.cutoff || f > upper_) continue;
      const double harmonics = f / f0;
      const bool near_harmonic = std::abs(harmonics - std::round(harmonics)) < options_.half_width;
      (near_harmonic ? harmonic : noise) += std::norm(spectrum_[k]);
    }
    if (harmonic <= 0 || noise <= 0) return std::nullopt;
    return 10 * std::log10(harmonic / noise);
  }

 private:
  void windowed_frame(std::size_t centre, std::size_t length) {
    const std::size_t points = std::bit_ceil(kZeroPadding * length);
    if (!fft_ || fft_->size() != points) fft_.emplace(points);
    frame_.assign(points, 0.0);
    spectrum_.resize(points / 2 + 1);
    const std::ptrdiff_t start = window_start(centre, length);
    const double step = 2 * std::numbers::pi / static_cast<double>(length + 1);
    for (std::size_t n = 0; n < length; ++n) {
      const std::ptrdiff_t i = start + static_cast<std::ptrdiff_t>(n);
      if (i < 0 || i >= static_cast<std::ptrdiff_t>(samples_.size())) continue;
      const double w = 0.5 - 0.5 * std::cos(step * static_cast<double>(n + 1));
      frame_[n] = w * samples_[static_cast<std::size_t>(i)];
    }
  }

  std::span<const float> samples_;
  double rate_;
  HarmonicNoiseOptions options_;
  double upper_;
  std::optional<Fft> fft_;
  std::vector<double> frame_;
  std::vector<std::complex<double>> spectrum_;
};

}  // namespace

std::optional<double> harmonic_noise_ratio(std::span<const float> samples, double sample_rate,
                                           std::size_t centre, double f0,
                                           const HarmonicNoiseOptions& options) {
  check_rate_and_options(sample_rate, options);
  if (!f0_in_range(f0, sample_rate))
    throw Error(kWhere, fmt::format("F0 {} Hz is not in [20, {})", f0, sample_rate / 2));
  if (centre >= samples.size()) {
    throw Error(kWhere, fmt::format("frame centre {} is past the signal's {} samples", centre,
                                    samples.size()));
  }
  FrameMeter meter(samples, sample_rate, options);
  const std::size_t length = meter.window_length(f0);
  const std::ptrdiff_t start = FrameMeter::window_start(centre, length);
  const auto first = static_cast<std::size_t>(std::max<std::ptrdiff_t>(start, 0));
  const std::size_t end = std::min(samples.size(), static_cast<std::size_t>(start + length));
  check_samples(samples, first, end);
  return meter.measure(centre, f0);
}

HarmonicNoiseTotals& HarmonicNoiseTotals::operator+=(const HarmonicNoiseTotals& other) {
  hnr_db_sum += other.hnr_db_sum;
  frames += other.frames;
  silent_frames += other.silent_frames;
  return *this;
}

double HarmonicNoiseTotals::mean_db() const {
  return frames == 0 ? std::numeric_limits<double>::quiet_NaN()
                     : hnr_db_sum / static_cast<double>(frames);
}

HarmonicNoiseTotals harmonic_noise_ratio_track(std::span<const float> samples, double sample_rate,
                                               std::span<const double> f0, std::size_t hop,
                                               const HarmonicNoiseOptions& options) {
  check_rate_and_options(sample_rate, options);
  if (hop == 0) throw Error(kWhere, "frame hop of 0 samples");
  if (!f0.empty() && (f0.size() - 1) * hop >= samples.size()) {
    throw Error(kWhere, fmt::format("F0 track of {} frames every {} samples runs past the "
                                    "signal's {} samples",
                                    f0.size(), hop, samples.size()));
  }
  for (std::size_t i = 0; i < f0.size(); ++i) {
    if (f0[i] != 0 && !f0_in_range(f0[i], sample_rate)) {
      throw Error(kWhere, fmt::format("F0 {} Hz of frame {} is neither 0 nor in [20, {})", f0[i], i,
                                      sample_rate / 2));
    }
  }
  check_samples(samples, 0, samples.size());
  FrameMeter meter(samples, sample_rate, options);
  HarmonicNoiseTotals summary;
  for (std::size_t i = 0; i < f0.size(); ++i) {
    if (f0[i] == 0) continue;
    const std::optional<double> hnr = meter.measure(i * hop, f0[i]);
    if (!hnr) {
      ++summary.silent_frames;
      continue;
    }
    summary.hnr_db_sum += *hnr;
    ++summary.frames;
  }
  return summary;
}

}  // namespace lasyn
