#include "corpus/resonator_equalizer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "corpus/resonator.hpp"

namespace lasyn {
namespace {

// The response of `pairs` cascaded resonators (digital, then equalized) relative to the analog
// resonators they model, at `hz`: measured on the impulse response.
double equalized_over_analog(const std::vector<double>& centres, double rate, double hz,
                             bool equalize) {
  std::vector<Resonator> cascade;
  for (double f : centres) cascade.emplace_back(f, 100, rate);
  std::vector<double> h(1 << 13);
  for (std::size_t i = 0; i < h.size(); ++i) {
    double y = i == 0 ? 1.0 : 0.0;
    for (Resonator& r : cascade) y = r.process(y);
    h[i] = y;
  }
  if (equalize) equalize_resonators(h, static_cast<int>(centres.size()), rate);
  std::complex<double> sum = 0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    sum += h[i] * std::polar(1.0, -2 * std::numbers::pi * hz * static_cast<double>(i) / rate);
  }
  double analog = 1;
  for (double f : centres) {
    const double square = f * f + 2500;
    analog *= square / std::hypot(square - hz * hz, 100 * hz);
  }
  return 20 * std::log10(std::abs(sum) / analog);
}

TEST(ResonatorEqualizer, LiftIsTheDigitalCascadesExcessOverTheAnalogOne) {
  const std::vector<double> centres{500, 1500, 2500, 3300, 3750};
  for (double hz : {1000.0, 3000.0, 5000.0}) {
    const double lift = 20 * std::log10(resonator_lift(5, hz, 16000));
    EXPECT_NEAR(equalized_over_analog(centres, 16000, hz, false), lift, 0.1 * lift + 0.1) << hz;
  }
  EXPECT_NEAR(20 * std::log10(resonator_lift(5, 3000, 16000)), 5.1, 0.2);
  EXPECT_DOUBLE_EQ(resonator_lift(5, 0, 16000), 1.0);
}

TEST(ResonatorEqualizer, EqualizedCascadeMatchesTheAnalogOne) {
  const std::vector<double> centres{500, 1500, 2500, 3300, 3750};
  for (double rate : {16000.0, 22050.0, 44100.0}) {
    for (double hz = 250; hz < 0.4 * rate; hz += 250) {
      EXPECT_NEAR(equalized_over_analog(centres, rate, hz, true), 0, 0.3) << hz << " at " << rate;
    }
  }
}

TEST(ResonatorEqualizer, KeepsTheSignalInPlace) {
  std::vector<double> x(64, 0.0);
  x[32] = 1;
  equalize_resonators(x, 5, 16000);
  // Zero phase: the response is symmetric about the impulse and centred on it.
  for (int m = 1; m <= 8; ++m) EXPECT_DOUBLE_EQ(x[32 - m], x[32 + m]) << m;
  EXPECT_GT(x[32], 0.5);
  EXPECT_EQ(x[20], 0.0);
}

}  // namespace
}  // namespace lasyn
