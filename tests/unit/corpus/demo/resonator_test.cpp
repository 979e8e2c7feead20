#include "corpus/demo/resonator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

namespace lasyn {
namespace {

std::vector<double> impulse_response(Resonator r, std::size_t n) {
  std::vector<double> h(n);
  for (std::size_t i = 0; i < n; ++i) h[i] = r.process(i == 0 ? 1.0 : 0.0);
  return h;
}

// |H(f)| by direct DFT of the impulse response: independent of gain_at's formula.
double dft_gain(const std::vector<double>& h, double hz, double rate) {
  std::complex<double> sum = 0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    sum += h[i] * std::polar(1.0, -2 * std::numbers::pi * hz * static_cast<double>(i) / rate);
  }
  return std::abs(sum);
}

struct Case {
  double frequency, bandwidth, rate;
};
const Case kCases[] = {{250, 60, 16000},   {730, 100, 16000},  {1090, 110, 16000},
                       {2440, 170, 16000}, {3750, 300, 16000}, {730, 100, 44100},
                       {2440, 170, 48000}, {270, 100, 48000}};

// The peak of a pole pair normalised at 0 Hz lies at sqrt(F^2 - B^2/4), a little below F.
TEST(Resonator, ResponsePeaksAtTheCentreFrequency) {
  for (const Case& c : kCases) {
    const std::vector<double> h = impulse_response({c.frequency, c.bandwidth, c.rate}, 1 << 12);
    double best = 0, best_hz = 0;
    for (double f = 0.5 * c.frequency; f <= 1.5 * c.frequency; f += 1) {
      const double g = dft_gain(h, f, c.rate);
      if (g > best) best = g, best_hz = f;
    }
    const double expected = std::sqrt(c.frequency * c.frequency - c.bandwidth * c.bandwidth / 4);
    EXPECT_NEAR(best_hz, expected, 0.005 * c.frequency) << c.frequency << " Hz at " << c.rate;
  }
}

TEST(Resonator, HasUnitGainAtDcAndTheGivenBandwidth) {
  for (const Case& c : kCases) {
    const Resonator r(c.frequency, c.bandwidth, c.rate);
    EXPECT_NEAR(r.gain_at(0, c.rate), 1.0, 1e-12);
    // The -3 dB points around the peak lie about one bandwidth apart.
    const double peak = r.gain_at(c.frequency, c.rate);
    double low = c.frequency, high = c.frequency;
    while (r.gain_at(low, c.rate) > peak / std::sqrt(2.0)) low -= 0.1;
    while (r.gain_at(high, c.rate) > peak / std::sqrt(2.0)) high += 0.1;
    EXPECT_NEAR(high - low, c.bandwidth, 0.1 * c.bandwidth) << c.frequency;
  }
}

TEST(Resonator, GainAtMatchesTheImpulseResponse) {
  // ... and, well below the Nyquist frequency, the analog response it models.
  EXPECT_NEAR(Resonator(730, 100, 48000).gain_at(1090, 48000) / analog_gain({730, 100}, 1090), 1,
              0.01);
  for (const Case& c : kCases) {
    const Resonator r(c.frequency, c.bandwidth, c.rate);
    const std::vector<double> h = impulse_response(r, 1 << 14);
    for (double f : {0.0, 0.3 * c.frequency, c.frequency, 2.2 * c.frequency}) {
      EXPECT_NEAR(dft_gain(h, f, c.rate) / r.gain_at(f, c.rate), 1.0, 1e-6) << f;
    }
  }
}

TEST(Antiresonator, UndoesTheResonatorItMirrors) {
  Resonator pole(1000, 150, 16000);
  Antiresonator zero(1000, 150, 16000);
  EXPECT_NEAR(zero.gain_at(1000, 16000) * pole.gain_at(1000, 16000), 1.0, 1e-12);
  EXPECT_LT(zero.gain_at(1000, 16000), 0.2);  // a notch of depth about B / F at its frequency
  for (int i = 0; i < 200; ++i) {
    const double x = std::sin(0.3 * i) + (i == 5 ? 1.0 : 0.0);
    EXPECT_NEAR(zero.process(pole.process(x)), x, 1e-9) << i;
  }
}

// Retuning keeps the filter state: a resonator retuned to its own values continues exactly like
// one left alone, and one retuned elsewhere continues without a jump.
TEST(Resonator, RetuningKeepsTheState) {
  Resonator kept(730, 100, 16000), retuned(730, 100, 16000), moved(730, 100, 16000);
  double last = 0;
  for (int i = 0; i < 400; ++i) {
    const double x = std::sin(2 * std::numbers::pi * 700 * i / 16000.0);
    if (i == 200) {
      retuned.tune(730, 100, 16000);
      moved.tune(760, 100, 16000);
    }
    const double a = kept.process(x), b = retuned.process(x), c = moved.process(x);
    EXPECT_EQ(a, b) << i;
    if (i == 200) {
      EXPECT_NEAR(c, last, 0.5 * std::abs(last) + 0.5) << "jump at the retune";
    }
    last = c;
  }
}

}  // namespace
}  // namespace lasyn
