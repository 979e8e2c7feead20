#include "synth/dsm_excitation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <string>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace lasyn {
namespace {

const char* const kWhere = "DSM excitation";
constexpr double kFilterHalfSeconds = 0.005;
constexpr std::uint64_t kHighBandNoiseStream = 1;

void check_inputs(std::span<const double> eigenresidual, double sample_rate,
                  double max_voiced_frequency) {
  if (eigenresidual.empty() || eigenresidual.size() % 2 != 0) {
    throw Error(
        kWhere,
        fmt::format("eigenresidual must have an even, non-zero number 2N of samples, got {}",
                    eigenresidual.size()));
  }
  if (!std::all_of(eigenresidual.begin(), eigenresidual.end(),
                   [](double x) { return std::isfinite(x); })) {
    throw Error(kWhere, "eigenresidual has a non-finite sample");
  }
  if (std::all_of(eigenresidual.begin(), eigenresidual.end(), [](double x) { return x == 0; })) {
    throw Error(kWhere, "eigenresidual is all zero");
  }
  // sample_rate itself is checked by pitch_marks; a NaN here fails the comparison anyway.
  if (!(max_voiced_frequency > 0 && max_voiced_frequency < sample_rate / 2)) {
    throw Error(kWhere, fmt::format("maximum voiced frequency must lie in (0, {:f}) Hz, got {:f}",
                                    sample_rate / 2, max_voiced_frequency));
  }
}

// The eigenresidual e (2N samples) as one period of a periodic signal, through its DFT
// coefficients E_k = (1 / 2N) sum_j e_j exp(-i pi k j / N), k = 0 .. N - 1. The Nyquist term
// k = N is left out: it cannot be read at fractional positions without ambiguity.
class EigenSeries {
 public:
  explicit EigenSeries(std::span<const double> e) : half_(static_cast<int>(e.size() / 2)) {
    coefficients_.resize(half_);
    for (int k = 0; k < half_; ++k) {
      std::complex<double> sum = 0;
      for (std::size_t j = 0; j < e.size(); ++j) {
        sum += e[j] * std::polar(1.0, -std::numbers::pi * k * static_cast<double>(j) / half_);
      }
      coefficients_[k] = sum / (2.0 * half_);
    }
  }

  int half() const { return half_; }

  // e at the (fractional) position t from harmonics 0 .. count - 1.
  double at(double t, int count) const {
    const std::complex<double> step = std::polar(1.0, std::numbers::pi * t / half_);
    std::complex<double> rotation = step, sum = 0;
    for (int k = 1; k < count; ++k) {
      sum += coefficients_[k] * rotation;
      rotation *= step;
    }
    return coefficients_[0].real() + 2 * sum.real();
  }

  // The share of harmonics first .. count - 1 in the energy of harmonics 0 .. count - 1.
  double energy_share(int first, int count) const {
    double part = 0, total = 0;
    for (int k = 0; k < count; ++k) {
      const double energy = (k == 0 ? 1.0 : 2.0) * std::norm(coefficients_[k]);
      total += energy;
      if (k >= first) part += energy;
    }
    return total > 0 ? part / total : 0.0;
  }

 private:
  int half_;
  std::vector<std::complex<double>> coefficients_;
};

std::vector<double> lowpass_kernel(double cutoff, double sample_rate) {
  const int half = std::max(1, static_cast<int>(std::lround(kFilterHalfSeconds * sample_rate)));
  const double band = 2 * cutoff / sample_rate;
  std::vector<double> h(2 * half + 1);
  double sum = 0;
  for (int j = -half; j <= half; ++j) {
    const double x = std::numbers::pi * j / half;
    const double window = 0.42 + 0.5 * std::cos(x) + 0.08 * std::cos(2 * x);
    const double sinc =
        j == 0 ? 1.0 : std::sin(std::numbers::pi * band * j) / (std::numbers::pi * band * j);
    h[j + half] = band * sinc * window;
    sum += h[j + half];
  }
  for (double& v : h) v /= sum;
  return h;
}

// y(n) = sum_j h(j) x(n - j) with h centred on its middle tap, x zero outside its range.
std::vector<double> filter_centred(std::span<const double> x, std::span<const double> h) {
  const std::ptrdiff_t half = static_cast<std::ptrdiff_t>(h.size() / 2);
  const std::ptrdiff_t size = static_cast<std::ptrdiff_t>(x.size());
  std::vector<double> y(x.size(), 0.0);
  for (std::ptrdiff_t n = 0; n < size; ++n) {
    const std::ptrdiff_t first = std::max(-half, n - size + 1), last = std::min(half, n);
    double sum = 0;
    for (std::ptrdiff_t j = first; j <= last; ++j) sum += h[j + half] * x[n - j];
    y[n] = sum;
  }
  return y;
}

struct Deterministic {
  std::vector<double> signal;       // overlap-added frames, full band
  std::vector<double> high_shares;  // per mark: rho, the frame's energy share >= Fm
};

// e resampled to offsets |d| < T about its closure, e(N + d N / T) from the harmonics below the
// output's Nyquist frequency, scaled to energy T.
std::vector<double> resampled_frame(const EigenSeries& series, double period) {
  const int reach = static_cast<int>(std::ceil(period)) - 1;
  const int count = std::min(series.half(), reach + 1);
  std::vector<double> frame(2 * reach + 1);
  double energy = 0;
  for (int d = -reach; d <= reach; ++d) {
    frame[d + reach] = series.at(series.half() * (1 + d / period), count);
    energy += frame[d + reach] * frame[d + reach];
  }
  if (!(energy > 0)) {
    throw Error(kWhere,
                fmt::format("eigenresidual has no energy below Nyquist at a period of {:f} samples",
                            period));
  }
  const double gain = std::sqrt(period / energy);
  for (double& v : frame) v *= gain;
  return frame;
}

Deterministic overlap_added_frames(const std::vector<PitchMark>& marks, const EigenSeries& series,
                                   std::size_t length, double sample_rate,
                                   double max_voiced_frequency) {
  Deterministic result{std::vector<double>(length, 0.0), {}};
  for (const PitchMark& mark : marks) {
    const std::vector<double> frame = resampled_frame(series, mark.period);
    const int count = std::min<int>(series.half(), (frame.size() + 1) / 2);
    const int first_high =
        static_cast<int>(std::ceil(2 * mark.period * max_voiced_frequency / sample_rate));
    result.high_shares.push_back(series.energy_share(first_high, count));
    const std::ptrdiff_t first =
        static_cast<std::ptrdiff_t>(mark.sample) - static_cast<std::ptrdiff_t>(frame.size() / 2);
    for (std::size_t j = 0; j < frame.size(); ++j) {
      const std::ptrdiff_t n = first + static_cast<std::ptrdiff_t>(j);
      if (n >= 0 && n < static_cast<std::ptrdiff_t>(length)) result.signal[n] += frame[j];
    }
  }
  return result;
}

// Per frame, one past the last sample of the voiced stretch holding it (unvoiced frames: 0).
std::vector<std::size_t> stretch_ends(std::span<const double> f0, std::size_t frame_period) {
  std::vector<std::size_t> ends(f0.size(), 0);
  for (std::size_t t = f0.size(); t-- > 0;) {
    if (f0[t] == 0) continue;
    const bool next_voiced = t + 1 < f0.size() && f0[t + 1] > 0;
    ends[t] = next_voiced ? ends[t + 1] : (t + 1) * frame_period;
  }
  return ends;
}

// The stochastic part over the voiced stretches: high-passed noise shaped by the triangular
// envelope, scaled so that the period of mark i has power rho_i per sample. The envelope's
// mean square over a period is 1/3 and the noise's variance that of the high-pass, sum g^2.
std::vector<double> modulated_noise(const std::vector<PitchMark>& marks,
                                    const std::vector<double>& high_shares,
                                    std::span<const double> f0, std::size_t frame_period,
                                    std::span<const double> lowpass, Rng rng) {
  const std::size_t length = f0.size() * frame_period;
  std::vector<double> white(length);
  for (double& w : white) w = rng.normal();
  const std::vector<double> low = filter_centred(white, lowpass);
  double variance = 0;
  for (std::size_t j = 0; j < lowpass.size(); ++j) {
    const double g = (j == lowpass.size() / 2 ? 1.0 : 0.0) - lowpass[j];
    variance += g * g;
  }
  const std::vector<std::size_t> ends = stretch_ends(f0, frame_period);
  std::vector<double> noise(length, 0.0);
  for (std::size_t i = 0; i < marks.size(); ++i) {
    const std::size_t start = marks[i].sample, end = ends[start / frame_period];
    const bool has_next = i + 1 < marks.size() && marks[i + 1].sample < end;
    const std::size_t stop = has_next ? marks[i + 1].sample : end;
    const double spacing = has_next ? static_cast<double>(stop - start) : marks[i].period;
    const double gain_here = std::sqrt(3 * high_shares[i] / variance);
    const double gain_next = has_next ? std::sqrt(3 * high_shares[i + 1] / variance) : gain_here;
    for (std::size_t n = start; n < stop; ++n) {
      const double u = (n - start) / spacing;
      const double envelope = std::min(1.0, std::abs(1 - 2 * u));
      noise[n] = (u < 0.5 ? gain_here : gain_next) * envelope * (white[n] - low[n]);
    }
  }
  return noise;
}

}  // namespace

std::vector<double> dsm_excitation(std::span<const double> f0,
                                   std::span<const double> eigenresidual,
                                   const ExcitationOptions& options, double max_voiced_frequency) {
  std::vector<double> excitation = pulse_noise_excitation(f0, options);
  check_inputs(eigenresidual, options.sample_rate, max_voiced_frequency);
  const std::vector<PitchMark> marks = pitch_marks(f0, options.sample_rate, options.frame_period);
  const EigenSeries series(eigenresidual);
  const std::vector<double> lowpass = lowpass_kernel(max_voiced_frequency, options.sample_rate);
  const Deterministic deterministic = overlap_added_frames(
      marks, series, excitation.size(), options.sample_rate, max_voiced_frequency);
  const std::vector<double> low_band = filter_centred(deterministic.signal, lowpass);
  const std::size_t period = options.frame_period;
  const std::vector<double> noise =
      modulated_noise(marks, deterministic.high_shares, f0, period, lowpass,
                      Rng(options.seed).fork(kHighBandNoiseStream));
  for (std::size_t t = 0; t < f0.size(); ++t) {
    if (f0[t] == 0) continue;
    for (std::size_t n = t * period; n < (t + 1) * period; ++n)
      excitation[n] = low_band[n] + noise[n];
  }
  return excitation;
}

}  // namespace lasyn
