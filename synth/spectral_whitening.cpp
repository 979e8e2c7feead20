#include "synth/spectral_whitening.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>

namespace lasyn {

namespace {

constexpr double kBlock = 0.01;      // s, coefficients are updated this often
constexpr double kAnalysis = 0.025;  // s, Hann window the envelope is estimated over
constexpr double kNoiseFloor = WNC;  // added to r[0], relative
constexpr double kExpansion = GAMMA;  // bandwidth expansion per coefficient

// Prediction coefficients a[1..order] (a[0] = 1) from autocorrelation r (Levinson-Durbin).
std::vector<double> levinson(const std::vector<double>& r, std::size_t order) {
  std::vector<double> a(order + 1, 0.0), previous(order + 1, 0.0);
  a[0] = 1;
  double error = r[0];
  for (std::size_t i = 1; i <= order && error > 0; ++i) {
    double acc = r[i];
    for (std::size_t j = 1; j < i; ++j) acc += a[j] * r[i - j];
    const double k = -acc / error;
    previous = a;
    for (std::size_t j = 1; j < i; ++j) a[j] = previous[j] + k * previous[i - j];
    a[i] = k;
    error *= 1 - k * k;
  }
  return a;
}

}  // namespace

std::vector<float> whiten(std::span<const float> samples, double sample_rate) {
  const std::size_t n = samples.size();
  std::vector<float> out(n, 0.0f);
  const auto order = static_cast<std::size_t>(std::lround(2 + sample_rate / 1000));
  const auto block = static_cast<std::size_t>(std::lround(kBlock * sample_rate));
  const auto analysis = static_cast<std::size_t>(std::lround(kAnalysis * sample_rate));
  std::vector<double> window(analysis), segment(analysis), r(order + 1);
  for (std::size_t j = 0; j < analysis; ++j) {
    window[j] = 0.5 - 0.5 * std::cos(2 * std::numbers::pi * (static_cast<double>(j) + 0.5) /
                                     static_cast<double>(analysis));
  }
  for (std::size_t start = 0; start < n; start += block) {
    const std::size_t end = std::min(n, start + block);
    // The analysis window centred on the block, zero beyond the signal.
    const auto first = static_cast<std::ptrdiff_t>(start + block / 2) -
                       static_cast<std::ptrdiff_t>(analysis / 2);
    for (std::size_t j = 0; j < analysis; ++j) {
      const std::ptrdiff_t i = first + static_cast<std::ptrdiff_t>(j);
      segment[j] = i >= 0 && i < static_cast<std::ptrdiff_t>(n)
                       ? window[j] * samples[static_cast<std::size_t>(i)]
                       : 0.0;
    }
    for (std::size_t lag = 0; lag <= order; ++lag) {
      double sum = 0;
      for (std::size_t j = lag; j < analysis; ++j) sum += segment[j] * segment[j - lag];
      r[lag] = sum;
    }
    r[0] *= 1 + kNoiseFloor;
    std::vector<double> a = r[0] > 0 ? levinson(r, order) : std::vector<double>(order + 1, 0.0);
    double g = 1;
    for (std::size_t k = 1; k <= order; ++k) a[k] *= (g *= kExpansion);
    for (std::size_t i = start; i < end; ++i) {
      double e = samples[i];
      for (std::size_t k = 1; k <= order && k <= i; ++k) e += a[k] * samples[i - k];
      out[i] = static_cast<float>(e);
    }
  }
  return out;
}

}  // namespace lasyn
