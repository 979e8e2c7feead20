#include "corpus/demo/vocal_tract.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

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

// In an oral sound the nasal pole and zero cancel; /m/ has its energy low and an antiformant:
// a dip in the response within 150 Hz of 1 kHz.
TEST(VocalTract, NasalMurmurHasAnAntiformant) {
  const TractShape m = tract_shape(Phone::M);
  std::vector<double> dips;
  for (double hz = 700; hz <= 1300; hz += 1) {
    const double g = tract_gain(m, hz);
    if (g < tract_gain(m, hz - 1) && g <= tract_gain(m, hz + 1)) dips.push_back(hz);
  }
  ASSERT_EQ(dips.size(), 1u);
  EXPECT_NEAR(dips[0], 1000, 150);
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

// A steady sinusoid comes out of the cascade, once equalized, with the analog tract_gain, also
// for a shape other than the neutral one the equalizer is fitted to.
TEST(VocalTract, FiltersWithItsAnalogResponseOnceEqualized) {
  for (double rate : {16000.0, 48000.0}) {
    for (Phone phone : {Phone::A, Phone::M}) {
      for (double hz : {300.0, 1100.0, 2500.0, 4000.0}) {
        VocalTract tract(rate, tract_shape(phone));
        std::vector<double> y(static_cast<std::size_t>(0.2 * rate));
        for (std::size_t n = 0; n < y.size(); ++n) {
          y[n] = tract.process(std::sin(2 * std::numbers::pi * hz * static_cast<double>(n) / rate));
        }
        equalize_tract(y, rate);
        // Amplitude from the RMS: at 4 kHz and 16 kHz there are only four samples a cycle.
        double sum = 0;
        const std::size_t half = y.size() / 2;
        for (std::size_t n = half; n < y.size() - 10; ++n) sum += y[n] * y[n];
        const double amplitude = std::sqrt(2 * sum / static_cast<double>(y.size() - 10 - half));
        EXPECT_NEAR(20 * std::log10(amplitude / tract_gain(tract_shape(phone), hz)), 0, 0.3)
            << phone_name(phone) << " " << hz << " Hz at " << rate;
      }
    }
  }
}

}  // namespace
}  // namespace lasyn
