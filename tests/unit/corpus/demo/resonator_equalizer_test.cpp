#include "corpus/demo/resonator_equalizer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <numeric>
#include <vector>

namespace lasyn {
namespace {

const std::vector<Resonance> kNeutral{
    {500, 100}, {1500, 120}, {2500, 180}, {3300, 250}, {3750, 300}};

// The impulse response of the digital cascade, starting `lead` samples in (room for the
// equalizer's non-causal half), optionally equalized.
std::vector<double> impulse_response(double rate, bool equalize, std::size_t lead = 16) {
  std::vector<Resonator> cascade;
  for (const Resonance& r : kNeutral) cascade.emplace_back(r.frequency, r.bandwidth, rate);
  std::vector<double> h(1 << 13, 0.0);
  for (std::size_t i = lead; i < h.size(); ++i) {
    double y = i == lead ? 1.0 : 0.0;
    for (Resonator& r : cascade) y = r.process(y);
    h[i] = y;
  }
  if (equalize) equalize_resonators(h, kNeutral, rate);
  return h;
}

// Response at `hz` in dB relative to the analog cascade.
double over_analog(const std::vector<double>& h, double hz, double rate) {
  std::complex<double> sum = 0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    sum += h[i] * std::polar(1.0, -2 * std::numbers::pi * hz * static_cast<double>(i) / rate);
  }
  double analog = 1;
  for (const Resonance& r : kNeutral) analog *= analog_gain(r, hz);
  return 20 * std::log10(std::abs(sum) / analog);
}

// The lift measured on the impulse response is the one computed, and close to the rule of
// thumb of ((w/2) / sin(w/2))^2 per pole pair.
TEST(ResonatorEqualizer, LiftIsTheDigitalCascadesExcessOverTheAnalogOne) {
  const std::vector<double> h = impulse_response(16000, false);
  for (double hz : {1000.0, 3000.0, 5000.0}) {
    const double lift = 20 * std::log10(resonator_lift(kNeutral, hz, 16000));
    EXPECT_NEAR(over_analog(h, hz, 16000), lift, 0.05) << hz;
    const double half = std::numbers::pi * hz / 16000;
    EXPECT_NEAR(lift, 20 * std::log10(std::pow(half / std::sin(half), 10)), 0.1 * lift) << hz;
  }
  EXPECT_NEAR(20 * std::log10(resonator_lift(kNeutral, 3000, 16000)), 5.2, 0.3);
  EXPECT_NEAR(resonator_lift(kNeutral, 0, 16000), 1.0, 1e-12);
}

TEST(ResonatorEqualizer, EqualizedCascadeMatchesTheAnalogOne) {
  for (double rate : {16000.0, 22050.0, 44100.0}) {
    const std::vector<double> h = impulse_response(rate, true);
    for (double hz = 250; hz < 0.4 * rate; hz += 250) {
      EXPECT_NEAR(over_analog(h, hz, rate), 0, 0.3) << hz << " Hz at " << rate;
    }
  }
}

// Zero phase and short: the response to an impulse is symmetric about it, nine samples long,
// with the unit gain at 0 Hz that the lift has there.
TEST(ResonatorEqualizer, IsAShortZeroPhaseFilter) {
  std::vector<double> x(64, 0.0);
  x[32] = 1;
  equalize_resonators(x, kNeutral, 16000);
  for (int m = 1; m <= 8; ++m) EXPECT_DOUBLE_EQ(x[32 - m], x[32 + m]) << m;
  EXPECT_NE(x[28], 0.0);
  EXPECT_EQ(x[27], 0.0);
  EXPECT_NEAR(std::accumulate(x.begin(), x.end(), 0.0), 1, 1e-3);
}

}  // namespace
}  // namespace lasyn
