#include "corpus/demo/resonator_equalizer.hpp"

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <numbers>

namespace lasyn {
namespace {

constexpr std::size_t kHalfLength = 4;  // taps either side of the centre
constexpr double kFittedBand = 0.42;
constexpr int kFitPoints = 400;

using Taps = std::array<double, kHalfLength + 1>;  // centre, then each side's

// Least squares over the band: h0 + 2 sum h_m cos(m w) = 1 / lift(w).
Taps fit(std::span<const Resonance> cascade, double sample_rate) {
  constexpr auto kTaps = static_cast<Eigen::Index>(kHalfLength + 1);
  Eigen::MatrixXd a(kFitPoints, kTaps);
  Eigen::VectorXd target(kFitPoints);
  for (int j = 0; j < kFitPoints; ++j) {
    const double f = kFittedBand * sample_rate * (j + 0.5) / kFitPoints;
    const double w = 2 * std::numbers::pi * f / sample_rate;
    a(j, 0) = 1;
    for (Eigen::Index m = 1; m < kTaps; ++m) a(j, m) = 2 * std::cos(static_cast<double>(m) * w);
    target(j) = 1 / resonator_lift(cascade, f, sample_rate);
  }
  const Eigen::VectorXd h = a.colPivHouseholderQr().solve(target);
  Taps taps;
  for (std::size_t m = 0; m < taps.size(); ++m) taps[m] = h(static_cast<Eigen::Index>(m));
  return taps;
}

}  // namespace

double resonator_lift(std::span<const Resonance> cascade, double frequency, double sample_rate) {
  double lift = 1;
  for (const Resonance& r : cascade) {
    lift *= Resonator(r.frequency, r.bandwidth, sample_rate).gain_at(frequency, sample_rate) /
            analog_gain(r, frequency);
  }
  return lift;
}

void equalize_resonators(std::vector<double>& signal, std::span<const Resonance> cascade,
                         double sample_rate) {
  const Taps taps = fit(cascade, sample_rate);
  // The inputs before i, newest first, as the output overwrites them.
  std::array<double, kHalfLength> past{};
  const std::size_t n = signal.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double current = signal[i];
    double y = taps[0] * current;
    for (std::size_t m = 1; m <= kHalfLength; ++m) {
      const double ahead = i + m < n ? signal[i + m] : 0.0;
      y += taps[m] * (past[m - 1] + ahead);
    }
    for (std::size_t m = kHalfLength - 1; m > 0; --m) past[m] = past[m - 1];
    past[0] = current;
    signal[i] = y;
  }
}

}  // namespace lasyn
