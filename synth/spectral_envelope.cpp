#include "synth/spectral_envelope.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "core/parallel.hpp"

namespace lasyn {
namespace {

constexpr const char* kWhere = "spectral_envelope";
constexpr double kPi = std::numbers::pi;
// CheapTrick's compensation lifter (Morise 2015), q0 + 2 q1 cos(2 pi F0 q / fs).
constexpr double kQ0 = 1.18;
constexpr double kQ1 = -0.09;
constexpr std::size_t kMaxFftLength = std::size_t{1} << 20;
// Frames per parallel item: enough to amortise an analyser's tables, fixed so that the split
// (and so nothing at all) depends on the thread count.
constexpr std::size_t kFramesPerBlock = 64;

bool finite_at_least(double value, double low) { return std::isfinite(value) && value >= low; }

// Half the window's length minus one: the window spans 3 periods, 2 half + 1 samples.
std::size_t half_window(double sample_rate, double f0) {
  return static_cast<std::size_t>(std::llround(1.5 * sample_rate / f0));
}

std::size_t checked_fft_length(const SpectralEnvelopeOptions& o) {
  const double widest = 3 * o.sample_rate / o.min_f0 + 1;
  if (widest > static_cast<double>(kMaxFftLength))
    throw Error(kWhere, fmt::format("min_f0 {} Hz needs a window of {} samples, above 2^20",
                                    o.min_f0, widest));
  const std::size_t window = 2 * half_window(o.sample_rate, o.min_f0) + 1;
  if (o.fft_length == 0) return std::bit_ceil(window);
  const auto n = static_cast<std::size_t>(o.fft_length);
  if (o.fft_length < 2 || !std::has_single_bit(n) || n > kMaxFftLength)
    throw Error(kWhere,
                fmt::format("FFT length {} is not a power of two in 2..2^20", o.fft_length));
  if (n < window)
    throw Error(kWhere, fmt::format("FFT length {} is shorter than the {}-sample window of "
                                    "min_f0 {} Hz",
                                    n, window, o.min_f0));
  return n;
}

const SpectralEnvelopeOptions& checked(const SpectralEnvelopeOptions& o) {
  if (!finite_at_least(o.sample_rate, 1000))
    throw Error(kWhere, fmt::format("sample rate {} Hz is below 1000", o.sample_rate));
  if (!std::isfinite(o.min_f0) || o.min_f0 <= 0)
    throw Error(kWhere, fmt::format("min_f0 {} Hz is not a positive number", o.min_f0));
  if (!finite_at_least(o.unvoiced_f0, o.min_f0) || o.unvoiced_f0 > o.sample_rate / 4)
    throw Error(kWhere, fmt::format("unvoiced_f0 {} Hz is not in [min_f0 {}, sample rate / 4]",
                                    o.unvoiced_f0, o.min_f0));
  if (!std::isfinite(o.small_value) || o.small_value <= 0)
    throw Error(kWhere, fmt::format("small value {} is not a positive number", o.small_value));
  return o;
}

// Linear interpolation of v at fractional index x, 0 <= x <= v.size() - 1.
double interpolate(const std::vector<double>& v, double x) {
  const auto i = std::min(static_cast<std::size_t>(x), v.size() - 2);
  const double t = x - static_cast<double>(i);
  return v[i] + t * (v[i + 1] - v[i]);
}

}  // namespace

SpectralEnvelopeAnalyzer::SpectralEnvelopeAnalyzer(SpectralEnvelopeOptions options)
    : options_(checked(options)), fft_(checked_fft_length(options_)) {
  buffer_.resize(fft_.size());
  power_.resize(fft_.size() / 2 + 1);
}

void SpectralEnvelopeAnalyzer::periodogram(std::span<const double> samples, std::size_t centre,
                                           double f0) {
  const std::size_t half = half_window(options_.sample_rate, f0);
  window_.resize(2 * half + 1);
  double energy = 0;
  for (std::size_t j = 0; j < window_.size(); ++j) {
    const double t = static_cast<double>(j) - static_cast<double>(half);
    window_[j] = 0.5 + 0.5 * std::cos(2 * kPi * t * f0 / (3 * options_.sample_rate));
    energy += window_[j] * window_[j];
  }
  const double gain = 1 / std::sqrt(energy);
  std::fill(buffer_.begin(), buffer_.end(), 0.0);
  const auto start = static_cast<std::ptrdiff_t>(centre) - static_cast<std::ptrdiff_t>(half);
  for (std::size_t j = 0; j < window_.size(); ++j) {
    const std::ptrdiff_t s = start + static_cast<std::ptrdiff_t>(j);
    if (s < 0 || s >= static_cast<std::ptrdiff_t>(samples.size())) continue;
    const double x = samples[static_cast<std::size_t>(s)];
    if (!std::isfinite(x)) throw Error(kWhere, fmt::format("sample {} is not finite", s));
    buffer_[j] = x * window_[j] * gain;
  }
  fft_.forward(buffer_);
  for (std::size_t k = 0; k < power_.size(); ++k) power_[k] = std::norm(buffer_[k]);
}

void SpectralEnvelopeAnalyzer::mirror_below_f0(double f0) {
  const double f0_bin = f0 * static_cast<double>(fft_.size()) / options_.sample_rate;
  scratch_ = power_;
  for (std::size_t k = 0; static_cast<double>(k) < f0_bin; ++k)
    power_[k] = interpolate(scratch_, 2 * f0_bin - static_cast<double>(k));
}

void SpectralEnvelopeAnalyzer::smooth(double f0) {
  const double width = 2 * f0 / 3 * static_cast<double>(fft_.size()) / options_.sample_rate;
  const std::size_t last = fft_.size() / 2;
  const auto margin = static_cast<std::size_t>(std::ceil(width / 2)) + 1;
  // scratch_[i]: the integral of the reflected spectrum from the left edge of bin -margin to
  // the left edge of bin i - margin, each bin constant over its width.
  scratch_.assign(last + 2 * margin + 2, 0.0);
  auto reflected = [&](std::size_t i) {
    auto j = static_cast<std::ptrdiff_t>(i) - static_cast<std::ptrdiff_t>(margin);
    const auto end = static_cast<std::ptrdiff_t>(last);
    if (j < 0) j = -j;
    return power_[static_cast<std::size_t>(j > end ? 2 * end - j : j)];
  };
  for (std::size_t i = 0; i + 1 < scratch_.size(); ++i)
    scratch_[i + 1] = scratch_[i] + reflected(i);
  auto integral = [&](double bin) {
    const double u = bin + static_cast<double>(margin) + 0.5;
    const auto i = static_cast<std::size_t>(u);
    return scratch_[i] + (u - static_cast<double>(i)) * reflected(i);
  };
  smoothed_.resize(last + 1);
  for (std::size_t k = 0; k <= last; ++k) {
    const double centre = static_cast<double>(k);
    // Rounding in the running sum can leave a hair below zero where the spectrum is zero.
    smoothed_[k] =
        std::max(0.0, (integral(centre + width / 2) - integral(centre - width / 2)) / width);
  }
  power_.swap(smoothed_);
}

void SpectralEnvelopeAnalyzer::lifter(double f0, std::vector<double>& envelope) {
  const std::size_t n = fft_.size(), last = n / 2;
  for (std::size_t k = 0; k <= last; ++k) {
    buffer_[k] = std::log(power_[k] + options_.small_value);
    if (k > 0 && k < last) buffer_[n - k] = buffer_[k];
  }
  fft_.forward(buffer_);
  for (std::size_t q = 0; q < n; ++q) {
    const double x = f0 * static_cast<double>(std::min(q, n - q)) / options_.sample_rate;
    const double smoothing = q == 0 ? 1 : std::sin(kPi * x) / (kPi * x);
    const double compensation = kQ0 + 2 * kQ1 * std::cos(2 * kPi * x);
    buffer_[q] = buffer_[q].real() / static_cast<double>(n) * smoothing * compensation;
  }
  fft_.forward(buffer_);
  envelope.resize(last + 1);
  for (std::size_t k = 0; k <= last; ++k) {
    envelope[k] = std::exp(buffer_[k].real());
    if (!std::isfinite(envelope[k]) || envelope[k] <= 0)
      throw Error(kWhere,
                  fmt::format("envelope bin {} is {} (samples too large?)", k, envelope[k]));
  }
}

void SpectralEnvelopeAnalyzer::analyse(std::span<const double> samples, std::size_t centre,
                                       double f0, std::vector<double>& envelope) {
  if (samples.empty()) throw Error(kWhere, "no samples");
  if (centre >= samples.size())
    throw Error(kWhere,
                fmt::format("frame centre {} is beyond the {} samples", centre, samples.size()));
  if (!std::isfinite(f0) || f0 < 0 || (f0 > 0 && f0 < options_.min_f0) ||
      f0 > options_.sample_rate / 4)
    throw Error(kWhere, fmt::format("F0 {} Hz is neither 0 (unvoiced) nor in [min_f0 {}, "
                                    "sample rate / 4]",
                                    f0, options_.min_f0));
  const bool voiced = f0 > 0;
  const double analysed = voiced ? f0 : options_.unvoiced_f0;
  periodogram(samples, centre, analysed);
  if (voiced) mirror_below_f0(analysed);
  smooth(analysed);
  lifter(analysed, envelope);
}

std::vector<double> SpectralEnvelopeAnalyzer::analyse(std::span<const double> samples,
                                                      std::size_t centre, double f0) {
  std::vector<double> envelope;
  analyse(samples, centre, f0, envelope);
  return envelope;
}

std::vector<std::vector<double>> spectral_envelopes(std::span<const double> samples,
                                                    std::span<const double> f0, std::size_t period,
                                                    const SpectralEnvelopeOptions& options,
                                                    unsigned threads) {
  if (samples.empty()) throw Error(kWhere, "no samples");
  if (period == 0) throw Error(kWhere, "frame period 0");
  const std::size_t frames = (samples.size() + period - 1) / period;
  if (f0.size() != frames)
    throw Error(kWhere, fmt::format("{} F0 values for {} frames ({} samples, period {})", f0.size(),
                                    frames, samples.size(), period));
  { const SpectralEnvelopeAnalyzer check(options); }  // bad options fail before any thread
  std::vector<std::vector<double>> envelopes(frames);
  parallel_for((frames + kFramesPerBlock - 1) / kFramesPerBlock,
               [&](std::size_t block) {
                 SpectralEnvelopeAnalyzer analyzer(options);
                 const std::size_t end = std::min(frames, (block + 1) * kFramesPerBlock);
                 for (std::size_t i = block * kFramesPerBlock; i < end; ++i)
                   analyzer.analyse(samples, i * period, f0[i], envelopes[i]);
               },
               threads);
  return envelopes;
}

}  // namespace lasyn
