#include "corpus/demo/glottal_source.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <numbers>

namespace lasyn {
namespace {

// Noise levels are specified at 16 kHz; keeping the noise power per hertz the same at other
// rates makes them sound alike.
constexpr double kReferenceRate = 16000;

// A perturbation drawn as a standard normal, clipped so that a rare draw cannot stop the folds.
double bounded_normal(Rng& rng) { return std::clamp(rng.normal(), -3.0, 3.0); }

// The integral of x^n e^{-j a x} over [0, 1] for n = 2 and 3, by the recurrence of integration
// by parts (stable for the a >= 2 pi OQ > 1 used here).
std::array<std::complex<double>, 4> moments(double a) {
  const std::complex<double> ja(0, a), end = std::exp(-ja);
  std::array<std::complex<double>, 4> m;
  m[0] = (1.0 - end) / ja;
  for (int n = 1; n < 4; ++n) m[n] = (static_cast<double>(n) * m[n - 1] - end) / ja;
  return m;
}

// The mean over a cycle of the squared aspiration modulation c + (1 - c) sin(pi x) (open
// phase, x = phase / OQ) or c (closed phase); the mean of sin is 2 / pi, that of sin^2 1 / 2.
double mean_square_modulation(const GlottalOptions& settings) {
  const double c = settings.closed_aspiration, oq = settings.open_quotient;
  const double open = c * c + 2 * c * (1 - c) * 2 / std::numbers::pi + (1 - c) * (1 - c) / 2;
  return oq * open + (1 - oq) * c * c;
}

}  // namespace

double pulse_harmonic(const GlottalOptions& settings, int k, double f0) {
  // Flow over one cycle: U(phase) = x^2 (1 - x), x = phase / OQ, during the open phase. Its
  // Fourier coefficient is c_k = OQ * integral of (x^2 - x^3) e^{-j 2 pi k OQ x} dx; the output,
  // OQ dU/dphase, has coefficients j 2 pi k OQ c_k, and a real harmonic twice that magnitude.
  const double oq = settings.open_quotient;
  const auto m = moments(2 * std::numbers::pi * k * oq);
  const double derivative = 2 * std::numbers::pi * k * oq * oq * std::abs(m[2] - m[3]);
  const double tilt = 1 / std::hypot(1.0, k * f0 / settings.tilt_hz);
  return 2 * derivative * tilt;
}

GlottalSource::GlottalSource(double sample_rate, const GlottalOptions& settings)
    : sample_rate_(sample_rate),
      settings_(settings),
      tilt_pole_(std::exp(-2 * std::numbers::pi * settings.tilt_hz / sample_rate)),
      noise_scale_(std::sqrt(sample_rate / kReferenceRate / mean_square_modulation(settings))) {}

GlottalSample GlottalSource::next(double f0, Rng& rng) {
  if (cycles_ == 0) begin_cycle(rng);
  const double before = amplitude_ * flow(phase_);
  phase_ += f0 * rate_factor_ / sample_rate_;
  while (phase_ >= 1) {
    phase_ -= 1;
    begin_cycle(rng);
  }
  // The flow difference over one sample, scaled so that the closure has slope -amplitude
  // whatever f0 is: the derivative averaged over the sample, free of aliasing at the closure.
  const double derivative =
      (amplitude_ * flow(phase_) - before) * sample_rate_ * settings_.open_quotient / f0;
  tilt_state_ = (1 - tilt_pole_) * derivative + tilt_pole_ * tilt_state_;

  const double x = phase_ / settings_.open_quotient;
  const double open = x < 1 ? std::sin(std::numbers::pi * x) : 0.0;
  const double closed = settings_.closed_aspiration;
  const double modulation = closed + (1 - closed) * open;
  return {tilt_state_, amplitude_ * modulation * noise_scale_ * rng.normal()};
}

void GlottalSource::begin_cycle(Rng& rng) {
  ++cycles_;
  // Perturbing the period (not the rate) keeps the mean period exactly 1 / f0.
  rate_factor_ = 1 / (1 + settings_.jitter * bounded_normal(rng));
  amplitude_ = std::pow(10.0, settings_.shimmer_db * bounded_normal(rng) / 20);
}

double GlottalSource::flow(double phase) const {
  const double x = phase / settings_.open_quotient;
  return x < 1 ? x * x * (1 - x) : 0.0;
}

}  // namespace lasyn
