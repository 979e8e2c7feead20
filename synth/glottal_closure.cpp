#include "synth/glottal_closure.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <map>
#include <numbers>
#include <string>

#include "core/error.hpp"

namespace lasyn {
namespace {

constexpr double kMinF0 = 20;

void check_inputs(std::span<const double> speech, std::span<const double> residual,
                  double sample_rate, std::span<const double> f0, double frame_period,
                  const GciOptions& options) {
  if (!(std::isfinite(sample_rate) && sample_rate >= 1000)) {
    throw Error(fmt::format("GCI detection: sample rate {:f} Hz is below 1000 Hz or not finite",
                            sample_rate));
  }
  if (!(std::isfinite(frame_period) && frame_period >= 1)) {
    throw Error(fmt::format("GCI detection: frame period {:f} is below one sample or not finite",
                            frame_period));
  }
  if (!(options.window_periods >= 1 && options.window_periods <= 3)) {
    throw Error(fmt::format("GCI detection: window_periods {:f} is outside [1, 3]",
                            options.window_periods));
  }
  for (std::size_t i = 0; i < f0.size(); ++i) {
    if (f0[i] != 0 && !(f0[i] >= kMinF0 && f0[i] <= sample_rate / 4)) {
      throw Error(fmt::format(
          "GCI detection: F0 of frame {} ({:f} Hz) is neither 0 nor in [20 Hz, sample rate / 4]", i,
          f0[i]));
    }
  }
  for (std::size_t n = 0; n < speech.size(); ++n) {
    if (!std::isfinite(speech[n])) {
      throw Error(fmt::format("GCI detection: speech sample {} is not finite", n));
    }
  }
  for (std::size_t n = 0; n < residual.size(); ++n) {
    if (!std::isfinite(residual[n])) {
      throw Error(fmt::format("GCI detection: residual sample {} is not finite", n));
    }
  }
}

std::size_t frame_of(std::size_t n, double frame_period) {
  return static_cast<std::size_t>(std::lround(static_cast<double>(n) / frame_period));
}

std::vector<char> voiced_samples(std::size_t length, std::span<const double> f0,
                                 double frame_period) {
  std::vector<char> voiced(length);
  for (std::size_t n = 0; n < length; ++n) {
    const std::size_t frame = frame_of(n, frame_period);
    voiced[n] = frame < f0.size() && f0[frame] > 0;
  }
  return voiced;
}

// T0 in samples per frame, unvoiced frames taking their nearest voiced frame's (the earlier on
// a tie), so that every sample has a period; empty when no frame is voiced.
std::vector<double> frame_periods(std::span<const double> f0, double sample_rate) {
  const std::size_t frames = f0.size();
  std::vector<double> periods(frames, 0.0);
  std::vector<std::size_t> distance(frames, frames + 1);
  for (std::size_t i = 0; i < frames; ++i) {
    if (f0[i] > 0) {
      periods[i] = sample_rate / f0[i];
      distance[i] = 0;
    }
  }
  if (std::find(distance.begin(), distance.end(), 0) == distance.end()) return {};
  for (std::size_t i = 1; i < frames; ++i) {
    if (distance[i - 1] + 1 < distance[i]) {
      distance[i] = distance[i - 1] + 1;
      periods[i] = periods[i - 1];
    }
  }
  for (std::size_t i = frames - 1; i-- > 0;) {
    if (distance[i + 1] + 1 < distance[i]) {
      distance[i] = distance[i + 1] + 1;
      periods[i] = periods[i + 1];
    }
  }
  return periods;
}

std::vector<double> sample_periods(std::size_t length, const std::vector<double>& per_frame,
                                   double frame_period) {
  std::vector<double> periods(length);
  const std::size_t last = per_frame.size() - 1;
  for (std::size_t n = 0; n < length; ++n) {
    const double u = static_cast<double>(n) / frame_period;
    const std::size_t i = std::min(static_cast<std::size_t>(u), last);
    const double frac = i == last ? 0.0 : u - static_cast<double>(i);
    periods[n] = (1 - frac) * per_frame[i] + frac * per_frame[std::min(i + 1, last)];
  }
  return periods;
}

// Blackman window of 2 h + 1 samples, its end points one step inside the zeros.
std::vector<double> blackman(int h) {
  std::vector<double> w(2 * h + 1);
  for (int m = -h; m <= h; ++m) {
    const double x = std::numbers::pi * m / (h + 1);
    w[m + h] = 0.42 + 0.5 * std::cos(x) + 0.08 * std::cos(2 * x);
  }
  return w;
}

std::vector<double> mean_based_signal(std::span<const double> speech,
                                      const std::vector<double>& periods, double window_periods) {
  const std::size_t length = periods.size();
  std::map<int, std::vector<double>> windows;
  std::vector<double> y(length);
  for (std::size_t n = 0; n < length; ++n) {
    const int h = std::max(1, static_cast<int>(std::lround(window_periods * periods[n] / 2)));
    auto [it, added] = windows.try_emplace(h);
    if (added) it->second = blackman(h);
    const std::vector<double>& w = it->second;
    const std::ptrdiff_t centre = static_cast<std::ptrdiff_t>(n);
    const std::ptrdiff_t first = std::max<std::ptrdiff_t>(0, centre - h);
    const std::ptrdiff_t last = std::min<std::ptrdiff_t>(length - 1, centre + h);
    double sum = 0, weight = 0;
    for (std::ptrdiff_t k = first; k <= last; ++k) {
      const double wk = w[k - centre + h];
      sum += wk * speech[k];
      weight += wk;
    }
    y[n] = sum / weight;
  }
  return y;
}

// The residual with its GCI peaks made positive.
std::vector<double> peak_signal(std::span<const double> residual, const std::vector<char>& voiced,
                                ResidualPolarity polarity) {
  if (polarity == ResidualPolarity::automatic) {
    double count = 0, mean = 0;
    for (std::size_t n = 0; n < residual.size(); ++n) {
      if (voiced[n]) {
        count += 1;
        mean += residual[n];
      }
    }
    mean /= std::max(count, 1.0);
    double third = 0;
    for (std::size_t n = 0; n < residual.size(); ++n) {
      if (voiced[n]) third += std::pow(residual[n] - mean, 3);
    }
    polarity = third > 0 ? ResidualPolarity::positive : ResidualPolarity::negative;
  }
  const double sign = polarity == ResidualPolarity::negative ? -1.0 : 1.0;
  std::vector<double> g(residual.size());
  for (std::size_t n = 0; n < g.size(); ++n) g[n] = sign * residual[n];
  return g;
}

// Samples lower than every other within half a local period either side: one per cycle of y,
// where plain local minima would also catch ripple near its maxima.
std::vector<std::size_t> cycle_minima(const std::vector<double>& y,
                                      const std::vector<double>& periods) {
  std::vector<std::size_t> minima;
  for (std::size_t n = 1; n + 1 < y.size(); ++n) {
    if (!(y[n] < y[n - 1] && y[n] <= y[n + 1])) continue;
    const auto reach = static_cast<std::size_t>(periods[n] / 2);
    const std::size_t first = n > reach ? n - reach : 0;
    const std::size_t last = std::min(y.size() - 1, n + reach);
    bool lowest = true;
    for (std::size_t k = first; k <= last && lowest; ++k) {
      lowest = k == n || (k < n ? y[k] > y[n] : y[k] >= y[n]);
    }
    if (lowest) minima.push_back(n);
  }
  return minima;
}

std::size_t strongest(const std::vector<double>& g, std::size_t begin, std::size_t end) {
  return static_cast<std::size_t>(std::max_element(g.begin() + begin, g.begin() + end) - g.begin());
}

// Circular mean phase of the GCI within the mean-based signal's cycles; 1/2 (the middle of the
// cycle) when no voiced cycle is found.
double gci_phase(const std::vector<std::size_t>& minima, const std::vector<double>& g,
                 const std::vector<char>& voiced, const std::vector<double>& periods) {
  std::complex<double> sum = 0;
  for (std::size_t k = 0; k + 1 < minima.size(); ++k) {
    const std::size_t a = minima[k], b = minima[k + 1];
    const double cycle = static_cast<double>(b - a);
    if (!voiced[a] || !voiced[b] || cycle < periods[a] / 2 || cycle > 1.5 * periods[a]) continue;
    const double phase = static_cast<double>(strongest(g, a, b) - a) / cycle;
    sum += std::polar(1.0, 2 * std::numbers::pi * phase);
  }
  if (std::abs(sum) == 0) return 0.5;
  const double phase = std::arg(sum) / (2 * std::numbers::pi);
  return phase < 0 ? phase + 1 : phase;
}

std::vector<std::size_t> interval_peaks(const std::vector<std::size_t>& minima, double phase,
                                        const std::vector<double>& g,
                                        const std::vector<char>& voiced,
                                        const std::vector<double>& periods) {
  const double length = static_cast<double>(g.size());
  std::vector<double> centres(minima.size());
  for (std::size_t k = 0; k < minima.size(); ++k) {
    centres[k] = static_cast<double>(minima[k]) + phase * periods[minima[k]];
  }
  std::vector<std::size_t> peaks;
  for (std::size_t k = 0; k < centres.size(); ++k) {
    const double half_before = k > 0 ? (centres[k] - centres[k - 1]) / 2 : periods[minima[k]] / 2;
    const double half_after =
        k + 1 < centres.size() ? (centres[k + 1] - centres[k]) / 2 : periods[minima[k]] / 2;
    const double begin = std::clamp(std::ceil(centres[k] - half_before), 0.0, length);
    const double end = std::clamp(std::ceil(centres[k] + half_after), 0.0, length);
    if (end <= begin) continue;
    const std::size_t peak =
        strongest(g, static_cast<std::size_t>(begin), static_cast<std::size_t>(end));
    if (voiced[peak]) peaks.push_back(peak);
  }
  return peaks;
}

// Of two GCIs closer than half a period, keeps the stronger.
std::vector<std::size_t> drop_close(const std::vector<std::size_t>& peaks,
                                    const std::vector<double>& g,
                                    const std::vector<double>& periods) {
  std::vector<std::size_t> kept;
  for (std::size_t peak : peaks) {
    if (!kept.empty() && static_cast<double>(peak - kept.back()) < periods[peak] / 2) {
      if (g[peak] > g[kept.back()]) kept.back() = peak;
      continue;
    }
    kept.push_back(peak);
  }
  return kept;
}

}  // namespace

std::vector<std::size_t> detect_glottal_closures(std::span<const double> speech,
                                                 std::span<const double> residual,
                                                 double sample_rate, std::span<const double> f0,
                                                 double frame_period, const GciOptions& options) {
  check_inputs(speech, residual, sample_rate, f0, frame_period, options);
  const std::size_t length = std::min(speech.size(), residual.size());
  const std::vector<double> per_frame = frame_periods(f0, sample_rate);
  if (length < 3 || per_frame.empty()) return {};
  const std::vector<double> periods = sample_periods(length, per_frame, frame_period);
  const std::vector<char> voiced = voiced_samples(length, f0, frame_period);
  const std::vector<double> y =
      mean_based_signal(speech.first(length), periods, options.window_periods);
  const std::vector<double> g = peak_signal(residual.first(length), voiced, options.polarity);
  const std::vector<std::size_t> minima = cycle_minima(y, periods);
  const double phase = gci_phase(minima, g, voiced, periods);
  // Centres move with T0, so under a steep F0 change intervals could cross: sort to be safe.
  std::vector<std::size_t> peaks = interval_peaks(minima, phase, g, voiced, periods);
  std::sort(peaks.begin(), peaks.end());
  peaks.erase(std::unique(peaks.begin(), peaks.end()), peaks.end());
  return drop_close(peaks, g, periods);
}

std::vector<std::size_t> detect_glottal_closures(std::span<const float> speech,
                                                 std::span<const double> residual,
                                                 double sample_rate, std::span<const double> f0,
                                                 double frame_period, const GciOptions& options) {
  const std::vector<double> samples(speech.begin(), speech.end());
  return detect_glottal_closures(samples, residual, sample_rate, f0, frame_period, options);
}

}  // namespace lasyn
