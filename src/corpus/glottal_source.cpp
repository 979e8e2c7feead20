#include "corpus/glottal_source.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace lasyn {
namespace {

// Noise levels are specified at 16 kHz; keeping the noise power per hertz the same at other
// rates makes them sound alike.
constexpr double kReferenceRate = 16000;

// A perturbation drawn as a standard normal, clipped so that a rare draw cannot stop the folds.
double bounded_normal(Rng& rng) {
  return std::clamp(rng.normal(), -3.0, 3.0);
}

}  // namespace

GlottalSource::GlottalSource(double sample_rate, const GlottalSettings& settings)
    : sample_rate_(sample_rate),
      settings_(settings),
      tilt_pole_(std::exp(-2 * std::numbers::pi * settings.tilt_hz / sample_rate)),
      noise_scale_(settings.aspiration * std::sqrt(sample_rate / kReferenceRate)) {}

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
