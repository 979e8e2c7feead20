#pragma once

// Small, independent measurements of synthetic audio for the tests of the acoustic generator:
// levels, spectra by direct DFT, LPC envelopes, autocorrelation pitch. Written plainly (no FFT)
// so that they are obviously right; the signals they see are short.

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <span>
#include <vector>

namespace lasyn::testing_support {

inline double rms(std::span<const float> x) {
  double sum = 0;
  for (float v : x) sum += static_cast<double>(v) * v;
  return x.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(x.size()));
}

inline double db(double amplitude) { return 20 * std::log10(amplitude); }

inline std::span<const float> seconds(const std::vector<float>& x, double rate, double from,
                                      double to) {
  const auto begin = static_cast<std::size_t>(std::lround(from * rate));
  const auto end = std::min(x.size(), static_cast<std::size_t>(std::lround(to * rate)));
  return std::span<const float>(x).subspan(begin, end - begin);
}

// |X(f)| of the Hann-windowed signal, normalised so that a sinusoid of amplitude A reads A / 2.
inline double dft_magnitude(std::span<const float> x, double hz, double rate) {
  std::complex<double> sum = 0;
  const std::complex<double> step = std::polar(1.0, -2 * std::numbers::pi * hz / rate);
  std::complex<double> phasor = 1;
  const double n = static_cast<double>(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double w = 0.5 - 0.5 * std::cos(2 * std::numbers::pi * static_cast<double>(i) / n);
    sum += w * static_cast<double>(x[i]) * phasor;
    phasor *= step;
  }
  return std::abs(sum) / (0.5 * n);
}

// Energy of the windowed signal between lo and hi Hz, summed over DFT bins `step` Hz apart.
inline double band_energy(std::span<const float> x, double lo, double hi, double rate,
                          double step = 5) {
  double sum = 0;
  for (double f = lo; f < hi; f += step) sum += std::pow(dft_magnitude(x, f, rate), 2);
  return sum;
}

// x[n] - 0.97 x[n-1]: the usual pre-emphasis before LPC, which flattens the glottal source's
// downward slope so that the envelope's peaks are the formants.
inline std::vector<float> pre_emphasized(std::span<const float> x) {
  std::vector<float> y(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) y[i] = x[i] - (i > 0 ? 0.97f * x[i - 1] : 0.0f);
  return y;
}

// Coefficients a[0] = 1, a[1..order] of the autocorrelation-method LPC of the Hamming-windowed
// signal (Levinson-Durbin), so that 1 / |A(e^jw)| is its spectral envelope.
inline std::vector<double> lpc(std::span<const float> x, int order) {
  const std::size_t n = x.size();
  std::vector<double> w(n);
  for (std::size_t i = 0; i < n; ++i) {
    w[i] = x[i] * (0.54 - 0.46 * std::cos(2 * std::numbers::pi * static_cast<double>(i) /
                                          static_cast<double>(n - 1)));
  }
  std::vector<double> r(order + 1, 0.0);
  for (int k = 0; k <= order; ++k) {
    for (std::size_t i = static_cast<std::size_t>(k); i < n; ++i) r[k] += w[i] * w[i - k];
  }
  std::vector<double> a(order + 1, 0.0);
  a[0] = 1;
  double error = r[0];
  for (int m = 1; m <= order; ++m) {
    double acc = r[m];
    for (int k = 1; k < m; ++k) acc += a[k] * r[m - k];
    const double reflection = -acc / error;
    std::vector<double> previous = a;
    for (int k = 1; k < m; ++k) a[k] = previous[k] + reflection * previous[m - k];
    a[m] = reflection;
    error *= 1 - reflection * reflection;
  }
  return a;
}

inline double lpc_envelope(const std::vector<double>& a, double hz, double rate) {
  std::complex<double> sum = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    sum += a[k] * std::polar(1.0, -2 * std::numbers::pi * hz * static_cast<double>(k) / rate);
  }
  return 1 / std::abs(sum);
}

// Frequencies (1 Hz grid) of the local maxima of the LPC envelope between lo and hi.
inline std::vector<double> envelope_peaks(const std::vector<double>& a, double rate, double lo,
                                          double hi) {
  std::vector<double> peaks;
  double before = lpc_envelope(a, lo - 1, rate), here = lpc_envelope(a, lo, rate);
  for (double f = lo; f < hi; f += 1) {
    const double after = lpc_envelope(a, f + 1, rate);
    if (here > before && here >= after) peaks.push_back(f);
    before = here;
    here = after;
  }
  return peaks;
}

inline bool has_peak_near(const std::vector<double>& peaks, double hz, double tolerance) {
  return std::any_of(peaks.begin(), peaks.end(),
                     [&](double p) { return std::abs(p - hz) <= tolerance * hz; });
}

// Normalised autocorrelation of x at integer lag.
inline double autocorrelation(std::span<const float> x, std::size_t lag) {
  double xy = 0, xx = 0, yy = 0;
  for (std::size_t i = 0; i + lag < x.size(); ++i) {
    xy += static_cast<double>(x[i]) * x[i + lag];
    xx += static_cast<double>(x[i]) * x[i];
    yy += static_cast<double>(x[i + lag]) * x[i + lag];
  }
  return xy / std::sqrt(xx * yy);
}

struct Periodicity {
  double f0 = 0;           // Hz, from the best lag refined by a parabola through its neighbours
  double correlation = 0;  // the normalised autocorrelation there
};

// The periodicity of x between lo and hi Hz: the shortest lag whose autocorrelation peak comes
// within 10% of the highest, since a periodic signal correlates about as well at twice its
// period.
inline Periodicity strongest_period(std::span<const float> x, double rate, double lo, double hi) {
  const auto shortest = static_cast<std::size_t>(std::floor(rate / hi));
  const auto longest = static_cast<std::size_t>(std::ceil(rate / lo));
  std::vector<double> r(longest + 2);
  for (std::size_t lag = shortest - 1; lag <= longest + 1; ++lag) r[lag] = autocorrelation(x, lag);
  const double highest = *std::max_element(r.begin() + shortest, r.begin() + longest + 1);
  std::size_t best = shortest;
  for (std::size_t lag = shortest; lag <= longest; ++lag) {
    if (r[lag] >= r[lag - 1] && r[lag] >= r[lag + 1] && r[lag] >= 0.9 * highest) {
      best = lag;
      break;
    }
  }
  const double left = autocorrelation(x, best - 1), mid = autocorrelation(x, best),
               right = autocorrelation(x, best + 1);
  const double shift = 0.5 * (left - right) / (left - 2 * mid + right);
  return {rate / (static_cast<double>(best) + shift), mid};
}

}  // namespace lasyn::testing_support
