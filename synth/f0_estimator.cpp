#include "synth/f0_estimator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "core/error.hpp"
#include "synth/pitch_tracking_dp.hpp"

namespace lasyn {

namespace {

// RAPT's correlation window: long enough for a stable NCCF at 600 Hz, short enough to follow
// F0 that changes by tens of Hz per period.
constexpr double kCorrelationWindow = 0.0075;  // s
// Energy before and after a frame centre, compared to price voicing switches.
constexpr double kEnergyWindow = 0.02;  // s
// Candidate search rate: about eight samples per period of max_f0 keep the coarse NCCF peak
// within one coarse lag of the true one.
constexpr double kCoarseSamplesPerPeriod = 8;
constexpr double kLowpassCutoff = 0.4;  // of the coarse rate
constexpr std::size_t kLowpassTapsPerDecimation = 16;
// Coarse peaks weaker than this fraction of the frame's best are not worth refining; eight
// hypotheses cover the fundamental, its sub-multiples and a formant or two.
constexpr double kCandidateRatio = 0.3;
constexpr std::size_t kMaxCandidates = 8;
// Candidate cost 1 - nccf * (1 - kLagWeight * lag / max_lag): a periodic signal correlates
// as well at two periods as at one, and this tilt makes the single period win.
constexpr double kLagWeight = 0.3;
// One frame of octave jump costs 0.5 ln2 + 1.5 ln2^2 ~ 1.07, several frames of strong
// voicing evidence; a glide of 0.2 octave per 25 ms costs under 0.03 per frame.
constexpr PitchTrackingWeights kJumpWeights{0.5, 1.5};
// Switching voicing on or off costs kSwitchCost plus up to kSwitchAmplitudeCost, less where
// the energy moves the right way (rises at an onset, falls at an offset): this suppresses
// one-frame flickers in noise without hiding 70 ms voiced nuclei.
constexpr double kSwitchCost = 0.1;
constexpr double kSwitchAmplitudeCost = 0.3;
// Energy added to every window (per sample, full scale 1): about -100 dBFS, so that digital
// silence correlates to 0 instead of 0/0.
constexpr double kEnergyFloor = 1e-10;
constexpr double kMinSampleRate = 1000;
constexpr double kLowestMinF0 = 20;

std::size_t rounded(double value) {
  return static_cast<std::size_t>(std::llround(value));
}

// An odd-length, unit-gain windowed-sinc (Hann) low-pass with the given cutoff in cycles per
// sample.
std::vector<double> design_lowpass(std::size_t taps, double cutoff) {
  std::vector<double> h(taps);
  const double middle = static_cast<double>(taps - 1) / 2;
  double sum = 0;
  for (std::size_t j = 0; j < taps; ++j) {
    const double t = static_cast<double>(j) - middle;
    const double sinc =
        t == 0 ? 1
               : std::sin(2 * std::numbers::pi * cutoff * t) / (2 * std::numbers::pi * cutoff * t);
    const double hann = 0.5 + 0.5 * std::cos(std::numbers::pi * t / (middle + 1));
    h[j] = sinc * hann;
    sum += h[j];
  }
  for (double& tap : h) tap /= sum;
  return h;
}

// The signal with `pad` zeros on either side, through a one-pole DC blocker: an offset would
// correlate perfectly at every lag. The corner, min_f0 / 4, leaves the lowest F0 untouched.
std::vector<float> padded_dc_blocked(std::span<const float> samples, std::size_t pad, double corner,
                                     double sample_rate) {
  std::vector<float> out(samples.size() + 2 * pad, 0.0f);
  const double pole = std::exp(-2 * std::numbers::pi * corner / sample_rate);
  double previous_in = 0;
  double previous_out = 0;
  for (std::size_t n = 0; n < samples.size(); ++n) {
    if (!std::isfinite(samples[n])) {
      throw Error(fmt::format("F0Estimator: sample {} is not finite", n));
    }
    previous_out = samples[n] - previous_in + pole * previous_out;
    previous_in = samples[n];
    out[pad + n] = static_cast<float>(previous_out);
  }
  return out;
}

// Every `factor`-th sample of the low-passed padded signal `x` (`x_pad` zeros each side, at
// least half the filter long), itself padded with `pad` zeros each side.
std::vector<float> padded_decimated(const std::vector<float>& x, std::size_t x_pad,
                                    std::size_t signal_length, std::size_t factor,
                                    const std::vector<double>& h, std::size_t pad) {
  const std::size_t length = (signal_length + factor - 1) / factor;
  std::vector<float> out(length + 2 * pad, 0.0f);
  const std::size_t half = h.size() / 2;
  for (std::size_t k = 0; k < length; ++k) {
    const float* in = x.data() + x_pad + k * factor - half;
    double sum = 0;
    for (std::size_t j = 0; j < h.size(); ++j) sum += h[j] * in[j];
    out[pad + k] = static_cast<float>(sum);
  }
  return out;
}

double dot(const float* a, const float* b, std::size_t n) {
  // Four partial sums: independent chains run in parallel, in a fixed order.
  double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  std::size_t j = 0;
  for (; j + 4 <= n; j += 4) {
    s0 += static_cast<double>(a[j]) * b[j];
    s1 += static_cast<double>(a[j + 1]) * b[j + 1];
    s2 += static_cast<double>(a[j + 2]) * b[j + 2];
    s3 += static_cast<double>(a[j + 3]) * b[j + 3];
  }
  for (; j < n; ++j) s0 += static_cast<double>(a[j]) * b[j];
  return (s0 + s1) + (s2 + s3);
}

// Normalised cross-correlation around one centre of a zero-padded signal. For lag L the two
// windows sit L/2 before and after the centre, so every lag measures the period at the same
// instant.
class LocalCorrelator {
 public:
  // `signal` points at sample 0 and has at least `reach` + 1 readable zeros or samples on
  // either side of every centre used.
  LocalCorrelator(const float* signal, std::size_t window, std::size_t reach)
      : signal_(signal),
        window_(window),
        reach_(reach),
        floor_(kEnergyFloor * static_cast<double>(window)),
        prefix_(2 * reach + 2, 0.0) {}

  // Valid lags then satisfy (lag + window + 1) / 2 <= reach.
  void centre_on(std::size_t centre) {
    centre_ = centre;
    const float* x = signal_ + centre - reach_;
    for (std::size_t j = 0; j + 1 < prefix_.size(); ++j) {
      prefix_[j + 1] = prefix_[j] + static_cast<double>(x[j]) * x[j];
    }
  }

  double nccf(std::size_t lag) const {
    const std::size_t first = centre_ - (lag + window_) / 2;
    const double cross = dot(signal_ + first, signal_ + first + lag, window_);
    const double e0 = energy(first, window_) + floor_;
    const double e1 = energy(first + lag, window_) + floor_;
    return cross / std::sqrt(e0 * e1);
  }

  // Sum of squares of samples [first, first + length), all within reach of the centre.
  double energy(std::size_t first, std::size_t length) const {
    const std::size_t begin = first - (centre_ - reach_);
    return prefix_[begin + length] - prefix_[begin];
  }

 private:
  const float* signal_;
  std::size_t window_;
  std::size_t reach_;
  double floor_;
  std::vector<double> prefix_;
  std::size_t centre_ = 0;
};

struct LagRange {
  std::size_t low;
  std::size_t high;  // inclusive
};

LagRange lag_range(double min_lag, double max_lag) {
  return {static_cast<std::size_t>(std::max(1.0, std::floor(min_lag) - 1)),
          static_cast<std::size_t>(std::ceil(max_lag) + 1)};
}

std::size_t reach_for(LagRange lags, std::size_t window) {
  return (lags.high + window + 1) / 2 + 1;
}

struct Peak {
  double lag;
  double nccf;
};

// Local maxima of values[0..] (lag = low + index) at least kCandidateRatio of the highest,
// strongest first, at most kMaxCandidates.
std::vector<std::size_t> coarse_peaks(const std::vector<double>& values, std::size_t low) {
  std::vector<Peak> peaks;
  for (std::size_t j = 1; j + 1 < values.size(); ++j) {
    if (values[j] > 0 && values[j] > values[j - 1] && values[j] >= values[j + 1]) {
      peaks.push_back({static_cast<double>(low + j), values[j]});
    }
  }
  std::stable_sort(peaks.begin(), peaks.end(),
                   [](const Peak& a, const Peak& b) { return a.nccf > b.nccf; });
  std::vector<std::size_t> lags;
  for (const Peak& peak : peaks) {
    if (lags.size() == kMaxCandidates || peak.nccf < kCandidateRatio * peaks.front().nccf) break;
    lags.push_back(static_cast<std::size_t>(peak.lag));
  }
  return lags;
}

// Vertex of the parabola through (-1, y0), (0, y1), (1, y2): offset and height.
Peak parabolic_peak(double y0, double y1, double y2) {
  const double curvature = y0 - 2 * y1 + y2;
  double offset = curvature < 0 ? 0.5 * (y0 - y2) / curvature : 0;
  offset = std::clamp(offset, -0.5, 0.5);
  return {offset, std::min(1.0, y1 - 0.25 * (y0 - y2) * offset)};
}

// The per-Run state of the candidate search.
class CandidateSearch {
 public:
  CandidateSearch(const F0Estimator& estimator, std::span<const float> samples);

  void add_frame(std::size_t index, PitchLattice& lattice);

 private:
  void refine(std::size_t coarse_lag, std::vector<Peak>& peaks);
  double full_nccf(std::size_t lag);

  double sample_rate_;
  double hop_;
  std::size_t decimation_;
  double min_f0_;
  double max_f0_;
  double threshold_;
  double max_lag_;
  LagRange full_lags_;
  LagRange coarse_lags_;
  std::size_t energy_window_;
  std::size_t full_pad_;
  std::size_t coarse_pad_;
  std::vector<float> full_signal_;
  std::vector<float> coarse_signal_;
  LocalCorrelator full_;
  LocalCorrelator coarse_;
  std::vector<double> coarse_values_;
  // NCCF per full-rate lag, valid where cached_frame_ holds the current frame + 1.
  std::vector<double> cached_;
  std::vector<std::size_t> cached_frame_;
  std::size_t frame_ = 0;
  std::vector<PitchCandidate> candidates_;
};

CandidateSearch::CandidateSearch(const F0Estimator& estimator, std::span<const float> samples)
    : sample_rate_(estimator.sample_rate()),
      hop_(estimator.options().frame_period * sample_rate_),
      decimation_(std::max<std::size_t>(
          1, static_cast<std::size_t>(sample_rate_ /
                                      (kCoarseSamplesPerPeriod * estimator.options().max_f0)))),
      min_f0_(estimator.options().min_f0),
      max_f0_(estimator.options().max_f0),
      threshold_(estimator.options().voicing_threshold),
      max_lag_(sample_rate_ / min_f0_),
      full_lags_(lag_range(sample_rate_ / max_f0_, max_lag_)),
      coarse_lags_(lag_range(sample_rate_ / max_f0_ / static_cast<double>(decimation_),
                             max_lag_ / static_cast<double>(decimation_))),
      energy_window_(rounded(kEnergyWindow * sample_rate_)),
      full_pad_(0),
      coarse_pad_(0),
      full_(nullptr, 0, 0),
      coarse_(nullptr, 0, 0) {
  const std::size_t window = rounded(kCorrelationWindow * sample_rate_);
  const std::size_t coarse_window = std::max<std::size_t>(
      2, rounded(static_cast<double>(window) / static_cast<double>(decimation_)));
  const std::size_t full_reach = std::max(reach_for(full_lags_, window), energy_window_);
  const std::size_t coarse_reach = reach_for(coarse_lags_, coarse_window);
  const std::vector<double> lowpass =
      decimation_ == 1 ? std::vector<double>{1.0}
                       : design_lowpass(kLowpassTapsPerDecimation * decimation_ + 1,
                                        kLowpassCutoff / static_cast<double>(decimation_));
  // Frame centres round to at most one sample past the end, and the decimated signal is up to
  // one coarse sample longer than the signal.
  full_pad_ = std::max(full_reach, lowpass.size() / 2 + decimation_) + 2;
  coarse_pad_ = coarse_reach + 2;
  full_signal_ =
      padded_dc_blocked(samples, full_pad_, estimator.options().min_f0 / 4, sample_rate_);
  coarse_signal_ = decimation_ == 1 ? full_signal_
                                    : padded_decimated(full_signal_, full_pad_, samples.size(),
                                                       decimation_, lowpass, full_pad_);
  if (decimation_ == 1) coarse_pad_ = full_pad_;
  full_ = LocalCorrelator(full_signal_.data() + full_pad_, window, full_reach);
  coarse_ = LocalCorrelator(coarse_signal_.data() + coarse_pad_, coarse_window, coarse_reach);
  coarse_values_.resize(coarse_lags_.high - coarse_lags_.low + 1);
  cached_.resize(full_lags_.high + 1);
  cached_frame_.assign(full_lags_.high + 1, 0);
}

double CandidateSearch::full_nccf(std::size_t lag) {
  if (cached_frame_[lag] != frame_ + 1) {
    cached_[lag] = full_.nccf(lag);
    cached_frame_[lag] = frame_ + 1;
  }
  return cached_[lag];
}

// The full-rate NCCF peak near a coarse one, if it is a true local maximum within range.
void CandidateSearch::refine(std::size_t coarse_lag, std::vector<Peak>& peaks) {
  const std::size_t centre = coarse_lag * decimation_;
  const std::size_t low = std::max(full_lags_.low + 1, centre - std::min(centre, decimation_));
  const std::size_t high = std::min(full_lags_.high - 1, centre + decimation_);
  if (low > high) return;
  std::size_t best = low;
  for (std::size_t lag = low; lag <= high; ++lag) {
    if (full_nccf(lag) > full_nccf(best)) best = lag;
  }
  const double before = full_nccf(best - 1);
  const double after = full_nccf(best + 1);
  if (before > full_nccf(best) || after > full_nccf(best)) return;
  const Peak vertex = parabolic_peak(before, full_nccf(best), after);
  const double lag = static_cast<double>(best) + vertex.lag;
  const double f0 = sample_rate_ / lag;
  if (f0 < min_f0_ || f0 > max_f0_) return;
  for (const Peak& peak : peaks) {
    if (std::abs(peak.lag - lag) < 0.5) return;
  }
  peaks.push_back({lag, vertex.nccf});
}

void CandidateSearch::add_frame(std::size_t index, PitchLattice& lattice) {
  frame_ = index;
  const double time = static_cast<double>(index) * hop_;
  coarse_.centre_on(rounded(time / static_cast<double>(decimation_)));
  for (std::size_t j = 0; j < coarse_values_.size(); ++j) {
    coarse_values_[j] = coarse_.nccf(coarse_lags_.low + j);
  }
  const std::size_t centre = rounded(time);
  full_.centre_on(centre);
  std::vector<Peak> peaks;
  for (std::size_t coarse_lag : coarse_peaks(coarse_values_, coarse_lags_.low)) {
    refine(coarse_lag, peaks);
  }

  candidates_.clear();
  double best_nccf = 0;
  double cheapest = 0;
  for (const Peak& peak : peaks) {
    const double cost = 1 - peak.nccf * (1 - kLagWeight * peak.lag / max_lag_);
    if (candidates_.empty() || cost < cheapest) cheapest = cost;
    best_nccf = std::max(best_nccf, peak.nccf);
    candidates_.push_back({sample_rate_ / peak.lag, cost});
  }
  // Alone, the frame is unvoiced exactly when its best NCCF is below the threshold, whatever
  // the lag tilt did to the candidate costs.
  const double unvoiced = candidates_.empty() ? 0 : cheapest + 2 * (best_nccf - threshold_);

  const double floor = kEnergyFloor * static_cast<double>(energy_window_);
  const double before = full_.energy(centre - energy_window_, energy_window_) + floor;
  const double after = full_.energy(centre, energy_window_) + floor;
  const double rise = std::sqrt(after / before);
  lattice.add_frame(candidates_, unvoiced,
                    kSwitchCost + kSwitchAmplitudeCost * std::min(1.0, 1 / rise),
                    kSwitchCost + kSwitchAmplitudeCost * std::min(1.0, rise));
}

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
  const std::size_t frames = frame_count(samples.size(), hop_);
  CandidateSearch search(*this, samples);
  PitchLattice lattice;
  for (std::size_t i = 0; i < frames; ++i) search.add_frame(i, lattice);
  return track_pitch(lattice, kJumpWeights);
}

}  // namespace lasyn
