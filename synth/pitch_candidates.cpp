#include "synth/pitch_candidates.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "core/error.hpp"

namespace lasyn {

namespace {

// Correlation windows last kCorrelationWindow, or kWindowPeriods lags for long lags. RAPT's
// 7.5 ms let breath noise through: /h/ is noise shaped by the vocal tract's formants, and over
// so short a window its NCCF reaches 0.5-0.7 at random lags (at 2 / F1 and 3 / F1 too, where
// laughter's F0 often lies). 10 ms and 1.5 periods bring its median to 0.45, and still
// resolve F0 moving 2 Hz per ms.
constexpr double kCorrelationWindow = 0.01;  // s
constexpr double kWindowPeriods = 1.5;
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
// See coarse_peaks.
constexpr double kMinPeakDepth = 0.2;
// Candidate cost 1 - nccf * (1 - kLagWeight * lag / max_lag): a periodic signal correlates
// as well at two periods as at one, and this tilt makes the single period win.
constexpr double kLagWeight = 0.3;
// Switching voicing on or off costs kSwitchCost plus up to kSwitchAmplitudeCost, less where
// the energy moves the right way (rises at an onset, falls at an offset): this suppresses
// one-frame flickers in noise without hiding 70 ms voiced nuclei.
constexpr double kSwitchCost = 0.1;
constexpr double kSwitchAmplitudeCost = 0.3;
// Energy added to every window (per sample, full scale 1): about -100 dBFS, so that digital
// silence correlates to 0 instead of 0/0.
constexpr double kEnergyFloor = 1e-10;

std::size_t rounded(double value) { return static_cast<std::size_t>(std::llround(value)); }

struct LagRange {
  std::size_t low;
  std::size_t high;  // inclusive
};

// Integer lags covering [min_lag, max_lag] with one to spare on each side for peak picking.
LagRange lag_range(double min_lag, double max_lag) {
  return {static_cast<std::size_t>(std::max(1.0, std::floor(min_lag) - 1)),
          static_cast<std::size_t>(std::ceil(max_lag) + 1)};
}

// The window for a lag: at least 1.5 periods, see kWindowPeriods.
std::size_t window_for_lag(std::size_t window, std::size_t lag) {
  return std::max(window, static_cast<std::size_t>(kWindowPeriods * static_cast<double>(lag)));
}

// Samples either side of a centre that the NCCF up to lags.high reads.
std::size_t reach_for(LagRange lags, std::size_t window) {
  return (lags.high + window_for_lag(window, lags.high) + 1) / 2 + 1;
}

// A signal with zeros on both sides, so that windows may run past its ends.
struct PaddedSignal {
  std::vector<float> samples;  // `pad` zeros, the signal, `pad` zeros
  std::size_t pad = 0;

  const float* origin() const { return samples.data() + pad; }
};

// p + index, where the index may point into the padding before p: it is computed in unsigned
// arithmetic and wraps there, so it is read back as signed (pointer arithmetic must not
// overflow).
const float* offset(const float* p, std::size_t index) {
  return p + static_cast<std::ptrdiff_t>(index);
}

// The signal through a one-pole DC blocker: an offset would correlate perfectly at every lag.
// The corner, min_f0 / 4, leaves the lowest F0 untouched.
PaddedSignal dc_blocked(std::span<const float> samples, std::size_t pad, double corner,
                        double sample_rate) {
  PaddedSignal out{std::vector<float>(samples.size() + 2 * pad, 0.0f), pad};
  const double pole = std::exp(-2 * std::numbers::pi * corner / sample_rate);
  double previous_in = 0;
  double previous_out = 0;
  for (std::size_t n = 0; n < samples.size(); ++n) {
    if (!std::isfinite(samples[n])) {
      throw Error(fmt::format("F0Estimator: sample {} is not finite", n));
    }
    previous_out = samples[n] - previous_in + pole * previous_out;
    previous_in = samples[n];
    out.samples[pad + n] = static_cast<float>(previous_out);
  }
  return out;
}

// An odd-length, unit-gain windowed-sinc (Hann) low-pass with the given cutoff in cycles per
// sample.
std::vector<double> design_lowpass(std::size_t taps, double cutoff) {
  std::vector<double> h(taps);
  const double middle = static_cast<double>(taps - 1) / 2;
  double sum = 0;
  for (std::size_t j = 0; j < taps; ++j) {
    const double t = static_cast<double>(j) - middle;
    const double x = 2 * std::numbers::pi * cutoff * t;
    const double hann = 0.5 + 0.5 * std::cos(std::numbers::pi * t / (middle + 1));
    h[j] = (t == 0 ? 1 : std::sin(x) / x) * hann;
    sum += h[j];
  }
  for (double& tap : h) tap /= sum;
  return h;
}

// Every `factor`-th sample of `x` (holding `length` samples) after an anti-alias low-pass;
// sample k stands for x's sample k * factor. x.pad must cover half the filter.
PaddedSignal decimated(const PaddedSignal& x, std::size_t length, std::size_t factor,
                       std::size_t pad) {
  if (factor == 1) return {x.samples, x.pad};
  const std::vector<double> h = design_lowpass(kLowpassTapsPerDecimation * factor + 1,
                                               kLowpassCutoff / static_cast<double>(factor));
  const std::size_t out_length = (length + factor - 1) / factor;
  PaddedSignal out{std::vector<float>(out_length + 2 * pad, 0.0f), pad};
  for (std::size_t k = 0; k < out_length; ++k) {
    const float* in = offset(x.origin(), k * factor - h.size() / 2);
    double sum = 0;
    for (std::size_t j = 0; j < h.size(); ++j) sum += h[j] * in[j];
    out.samples[pad + k] = static_cast<float>(sum);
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

// Normalised cross-correlation around one centre of a padded signal. For lag L the two
// windows sit L/2 before and after the centre, so every lag measures the period at the same
// instant.
class LocalCorrelator {
 public:
  // Every centre used must have `reach` + 1 samples of `signal` (or padding) on either side.
  LocalCorrelator(const PaddedSignal& signal, std::size_t window, std::size_t reach)
      : signal_(signal.origin()), window_(window), reach_(reach), prefix_(2 * reach + 2, 0.0) {}

  void centre_on(std::size_t centre) {
    centre_ = centre;
    const float* x = offset(signal_, centre - reach_);
    for (std::size_t j = 0; j + 1 < prefix_.size(); ++j) {
      prefix_[j + 1] = prefix_[j] + static_cast<double>(x[j]) * x[j];
    }
  }

  // For lags with (lag + window_for_lag(window, lag) + 1) / 2 <= reach.
  double nccf(std::size_t lag) const {
    const std::size_t window = window_for_lag(window_, lag);
    const std::size_t first = centre_ - (lag + window) / 2;
    const double cross = dot(offset(signal_, first), offset(signal_, first + lag), window);
    const double floor = kEnergyFloor * static_cast<double>(window);
    const double e0 = energy(first, window) + floor;
    const double e1 = energy(first + lag, window) + floor;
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
  std::vector<double> prefix_;
  std::size_t centre_ = 0;
};

struct Peak {
  double lag;
  double nccf;
};

// Local maxima of the coarse NCCF (values[lag], from lag 0) with lags in `lags`, at least
// kCandidateRatio of the highest, strongest first, at most kMaxCandidates. A peak must also
// stand kMinPeakDepth above the lowest NCCF at shorter lags: a periodic signal decorrelates
// within a period, whereas a slow movement (a click's decaying tail, rumble below min_f0)
// stays correlated at every lag and has no period to offer.
std::vector<std::size_t> coarse_peaks(const std::vector<double>& values, LagRange lags) {
  std::vector<Peak> peaks;
  double valley = values[1];
  for (std::size_t lag = 2; lag + 1 < values.size(); ++lag) {
    valley = std::min(valley, values[lag - 1]);
    const double value = values[lag];
    if (lag > lags.low && value > 0 && value > values[lag - 1] && value >= values[lag + 1] &&
        value - valley >= kMinPeakDepth) {
      peaks.push_back({static_cast<double>(lag), value});
    }
  }
  std::stable_sort(peaks.begin(), peaks.end(),
                   [](const Peak& a, const Peak& b) { return a.nccf > b.nccf; });
  std::vector<std::size_t> result;
  for (const Peak& peak : peaks) {
    if (result.size() == kMaxCandidates || peak.nccf < kCandidateRatio * peaks.front().nccf) {
      break;
    }
    result.push_back(static_cast<std::size_t>(peak.lag));
  }
  return result;
}

// Vertex of the parabola through (-1, y0), (0, y1), (1, y2): offset and height.
Peak parabolic_peak(double y0, double y1, double y2) {
  const double curvature = y0 - 2 * y1 + y2;
  double offset = curvature < 0 ? 0.5 * (y0 - y2) / curvature : 0;
  offset = std::clamp(offset, -0.5, 0.5);
  return {offset, std::min(1.0, y1 - 0.25 * (y0 - y2) * offset)};
}

// Sizes of everything, fixed by the rate and options.
struct Geometry {
  double hop;
  std::size_t decimation;
  std::size_t window;  // full rate
  std::size_t coarse_window;
  std::size_t energy_window;
  LagRange lags;  // full rate
  LagRange coarse_lags;
  std::size_t reach;  // full rate, also covers the energy windows
  std::size_t coarse_reach;
};

Geometry geometry(double sample_rate, const F0Options& options) {
  Geometry g{};
  g.hop = options.frame_period * sample_rate;
  g.decimation = std::max<std::size_t>(
      1, static_cast<std::size_t>(sample_rate / (kCoarseSamplesPerPeriod * options.max_f0)));
  const auto d = static_cast<double>(g.decimation);
  g.window = rounded(kCorrelationWindow * sample_rate);
  g.coarse_window = std::max<std::size_t>(2, rounded(static_cast<double>(g.window) / d));
  g.energy_window = rounded(kEnergyWindow * sample_rate);
  const double min_lag = sample_rate / options.max_f0;
  const double max_lag = sample_rate / options.min_f0;
  g.lags = lag_range(min_lag, max_lag);
  g.coarse_lags = lag_range(min_lag / d, max_lag / d);
  g.reach = std::max(reach_for(g.lags, g.window), g.energy_window);
  g.coarse_reach = reach_for(g.coarse_lags, g.coarse_window);
  return g;
}

// The per-signal state of the candidate search.
class CandidateSearch {
 public:
  CandidateSearch(std::span<const float> samples, double sample_rate, const F0Options& options);

  void add_frame(std::size_t index, PitchLattice& lattice);

 private:
  std::vector<Peak> refined_peaks();
  void refine(std::size_t coarse_lag, std::vector<Peak>& peaks);
  double nccf(std::size_t lag);

  double sample_rate_;
  F0Options options_;
  Geometry g_;
  PaddedSignal signal_;
  PaddedSignal coarse_signal_;
  LocalCorrelator full_;
  LocalCorrelator coarse_;
  std::vector<double> coarse_values_;  // by coarse lag, from 0
  // Full-rate NCCF by lag, valid where cached_frame_ holds the current frame + 1: the
  // refinement windows of neighbouring coarse peaks overlap.
  std::vector<double> cached_;
  std::vector<std::size_t> cached_frame_;
  std::size_t frame_ = 0;
  std::vector<PitchCandidate> candidates_;
};

CandidateSearch::CandidateSearch(std::span<const float> samples, double sample_rate,
                                 const F0Options& options)
    : sample_rate_(sample_rate),
      options_(options),
      g_(geometry(sample_rate, options)),
      // Frame centres round to at most one sample past the end, the low-pass reaches half its
      // length beyond a sample, and the decimated signal is up to one sample longer.
      signal_(dc_blocked(
          samples,
          std::max(g_.reach, kLowpassTapsPerDecimation * g_.decimation / 2 + g_.decimation) + 2,
          options.min_f0 / 4, sample_rate)),
      coarse_signal_(decimated(signal_, samples.size(), g_.decimation, g_.coarse_reach + 2)),
      full_(signal_, g_.window, g_.reach),
      coarse_(coarse_signal_, g_.coarse_window, g_.coarse_reach),
      coarse_values_(g_.coarse_lags.high + 1),
      cached_(g_.lags.high + 1),
      cached_frame_(g_.lags.high + 1, 0) {}

double CandidateSearch::nccf(std::size_t lag) {
  if (cached_frame_[lag] != frame_ + 1) {
    cached_[lag] = full_.nccf(lag);
    cached_frame_[lag] = frame_ + 1;
  }
  return cached_[lag];
}

// The full-rate NCCF peak near a coarse one, if it is a true local maximum within range.
void CandidateSearch::refine(std::size_t coarse_lag, std::vector<Peak>& peaks) {
  const std::size_t centre = coarse_lag * g_.decimation;
  const std::size_t low = std::max(g_.lags.low + 1, centre - std::min(centre, g_.decimation));
  const std::size_t high = std::min(g_.lags.high - 1, centre + g_.decimation);
  if (low > high) return;
  std::size_t best = low;
  for (std::size_t lag = low; lag <= high; ++lag) {
    if (nccf(lag) > nccf(best)) best = lag;
  }
  if (nccf(best - 1) > nccf(best) || nccf(best + 1) > nccf(best)) return;
  const Peak vertex = parabolic_peak(nccf(best - 1), nccf(best), nccf(best + 1));
  const double lag = static_cast<double>(best) + vertex.lag;
  const double f0 = sample_rate_ / lag;
  if (f0 < options_.min_f0 || f0 > options_.max_f0) return;
  for (const Peak& peak : peaks) {
    if (std::abs(peak.lag - lag) < 0.5) return;
  }
  peaks.push_back({lag, vertex.nccf});
}

// Coarse NCCF peaks of the current frame, refined at full rate.
std::vector<Peak> CandidateSearch::refined_peaks() {
  // Lag 0 is 1 by definition; the lags below the F0 range show the valley before a peak.
  coarse_values_[0] = 1;
  for (std::size_t lag = 1; lag < coarse_values_.size(); ++lag) {
    coarse_values_[lag] = coarse_.nccf(lag);
  }
  std::vector<Peak> peaks;
  for (std::size_t coarse_lag : coarse_peaks(coarse_values_, g_.coarse_lags)) {
    refine(coarse_lag, peaks);
  }
  return peaks;
}

void CandidateSearch::add_frame(std::size_t index, PitchLattice& lattice) {
  frame_ = index;
  const double time = static_cast<double>(index) * g_.hop;  // in samples
  const std::size_t centre = rounded(time);
  coarse_.centre_on(rounded(time / static_cast<double>(g_.decimation)));
  full_.centre_on(centre);

  candidates_.clear();
  double best_nccf = 0;
  double cheapest = 0;
  const double max_lag = sample_rate_ / options_.min_f0;
  for (const Peak& peak : refined_peaks()) {
    const double cost = 1 - peak.nccf * (1 - kLagWeight * peak.lag / max_lag);
    if (candidates_.empty() || cost < cheapest) cheapest = cost;
    best_nccf = std::max(best_nccf, peak.nccf);
    candidates_.push_back({sample_rate_ / peak.lag, cost});
  }
  // Alone, the frame is unvoiced exactly when its best NCCF is below the threshold, whatever
  // the lag tilt did to the candidate costs.
  const double unvoiced =
      candidates_.empty() ? 0 : cheapest + 2 * (best_nccf - options_.voicing_threshold);

  const double floor = kEnergyFloor * static_cast<double>(g_.energy_window);
  const double before = full_.energy(centre - g_.energy_window, g_.energy_window) + floor;
  const double after = full_.energy(centre, g_.energy_window) + floor;
  const double rise = std::sqrt(after / before);
  lattice.add_frame(candidates_, unvoiced,
                    kSwitchCost + kSwitchAmplitudeCost * std::min(1.0, 1 / rise),
                    kSwitchCost + kSwitchAmplitudeCost * std::min(1.0, rise));
}

}  // namespace

PitchLattice find_pitch_candidates(std::span<const float> samples, double sample_rate,
                                   const F0Options& options, std::size_t frames) {
  CandidateSearch search(samples, sample_rate, options);
  PitchLattice lattice;
  for (std::size_t i = 0; i < frames; ++i) search.add_frame(i, lattice);
  return lattice;
}

}  // namespace lasyn
