#include "corpus/vocal_tract.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "corpus/resonator_equalizer.hpp"

namespace lasyn {
namespace {

TEST(VocalTract, VowelsHaveThePetersonBarneyMaleFormants) {
  struct Case {
    Phone vowel;
    double f1, f2, f3;
  };
  for (const Case& c : {Case{Phone::A, 730, 1090, 2440}, Case{Phone::E, 530, 1840, 2480},
                        Case{Phone::I, 270, 2290, 3010}, Case{Phone::O, 570, 840, 2410}}) {
    const TractShape s = tract_shape(c.vowel);
    EXPECT_EQ(s.formants[0].frequency, c.f1) << phone_name(c.vowel);
    EXPECT_EQ(s.formants[1].frequency, c.f2) << phone_name(c.vowel);
    EXPECT_EQ(s.formants[2].frequency, c.f3) << phone_name(c.vowel);
    EXPECT_EQ(s.formants[3].frequency, 3300);
    EXPECT_EQ(s.formants[4].frequency, 3750);
  }
}

// The response has a local maximum within 5% of each of F1-F3.
TEST(VocalTract, ResponsePeaksAtTheFormants) {
  for (Phone vowel : {Phone::A, Phone::E, Phone::I, Phone::O, Phone::Ax}) {
    const TractShape s = tract_shape(vowel);
    for (int k = 0; k < 3; ++k) {
      const double f = s.formants[k].frequency;
      double best = 0, best_hz = 0;
      for (double hz = 0.8 * f; hz <= 1.2 * f; hz += 1) {
        if (tract_gain(s, hz) > best) best = tract_gain(s, hz), best_hz = hz;
      }
      EXPECT_NEAR(best_hz, f, 0.05 * f) << phone_name(vowel) << " F" << k + 1;
      EXPECT_GT(best, tract_gain(s, 0.8 * f)) << phone_name(vowel) << " F" << k + 1;
    }
  }
}

// In an oral sound the nasal pole and zero cancel; /m/ has an antiformant near 1 kHz and its
// energy low.
TEST(VocalTract, NasalMurmurHasAnAntiformant) {
  const TractShape m = tract_shape(Phone::M);
  double lowest = INFINITY, lowest_hz = 0;
  for (double hz = 600; hz <= 1400; hz += 1) {
    if (tract_gain(m, hz) < lowest) lowest = tract_gain(m, hz), lowest_hz = hz;
  }
  EXPECT_NEAR(lowest_hz, 1000, 150);
  EXPECT_GT(20 * std::log10(tract_gain(m, 300) / tract_gain(m, 1500)), 20);
  const TractShape a = tract_shape(Phone::A);
  EXPECT_EQ(a.nasal_pole.frequency, a.nasal_zero.frequency);
  EXPECT_EQ(a.nasal_pole.bandwidth, a.nasal_zero.bandwidth);
}

TEST(VocalTract, AspirationWidensTheLowFormants) {
  const TractShape a = tract_shape(Phone::A), h = aspirated(a);
  EXPECT_GT(h.formants[0].bandwidth, 2 * a.formants[0].bandwidth);
  EXPECT_EQ(h.formants[0].frequency, a.formants[0].frequency);
  EXPECT_LT(tract_gain(h, 730), tract_gain(a, 730));
}

// Gliding moves every resonance exponentially towards the target: 1 ms steps cover 1 - e^-0.1
// of the remaining (log) distance each, never overshoot, and arrive within 0.1% in 100 ms.
TEST(VocalTract, GlidesSmoothlyToItsTarget) {
  const TractShape a = tract_shape(Phone::A), i = tract_shape(Phone::I);
  VocalTract tract(16000, a);
  double previous = a.formants[1].frequency;
  for (int step = 0; step < 100; ++step) {
    tract.glide(i, 0.001);
    const double f2 = tract.shape().formants[1].frequency;
    const double covered = std::log(f2 / previous) / std::log(i.formants[1].frequency / previous);
    EXPECT_NEAR(covered, 1 - std::exp(-0.1), 1e-9) << step;
    previous = f2;
  }
  for (int k = 0; k < TractShape::kFormants; ++k) {
    EXPECT_NEAR(tract.shape().formants[k].frequency / i.formants[k].frequency, 1, 1e-3) << k;
  }
}

// A steady sinusoid comes out of the (equalized) cascade with the analog tract_gain.
TEST(VocalTract, FiltersWithItsAnalogResponseOnceEqualized) {
  for (double rate : {16000.0, 48000.0}) {
    for (Phone phone : {Phone::A, Phone::M}) {
      for (double hz : {300.0, 1100.0, 2500.0, 4000.0}) {
        VocalTract tract(rate, tract_shape(phone));
        std::vector<double> y(static_cast<std::size_t>(0.2 * rate));
        for (std::size_t n = 0; n < y.size(); ++n) {
          y[n] = tract.process(std::sin(2 * std::numbers::pi * hz * static_cast<double>(n) / rate));
        }
        equalize_resonators(y, TractShape::kPolePairs, rate);
        double peak = 0;
        for (std::size_t n = y.size() / 2; n + 10 < y.size(); ++n)
          peak = std::max(peak, std::abs(y[n]));
        EXPECT_NEAR(20 * std::log10(peak / tract_gain(tract_shape(phone), hz)), 0, 0.3)
            << phone_name(phone) << " " << hz << " Hz at " << rate;
      }
    }
  }
}

}  // namespace
}  // namespace lasyn
