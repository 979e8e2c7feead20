#include "corpus/demo/phone_envelope.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace lasyn {
namespace {

using Envelope = double (*)(double, double);

// Largest change between samples 1/48000 s apart, and the peak.
struct Sweep {
  double step = 0, peak = 0;
};

Sweep sweep(Envelope f, double duration, double beyond = 0.01) {
  Sweep s;
  constexpr double dt = 1.0 / 48000;
  for (double t = -0.01; t + dt < duration + beyond; t += dt) {
    s.step = std::max(s.step, std::abs(f(t + dt, duration) - f(t, duration)));
    s.peak = std::max(s.peak, f(t, duration));
  }
  return s;
}

// No contour jumps (a click); the sharpest, a 5 ms attack, moves by about 1.4% per sample at
// 48 kHz.
TEST(PhoneEnvelope, ContoursAreSmoothAndPeakAtOne) {
  for (Envelope f : {nucleus_envelope, voiceless_envelope}) {
    for (double d : {0.03, 0.12, 0.4}) {
      const Sweep s = sweep(f, d);
      EXPECT_LT(s.step, 0.02) << d;
      EXPECT_LE(s.peak, 1.0);
      EXPECT_GT(s.peak, 0.6) << d;
      EXPECT_EQ(f(0, d), 0.0);
      EXPECT_NEAR(f(d, d), 0.0, 1e-12);
      EXPECT_EQ(f(-0.001, d), 0.0);
      EXPECT_EQ(f(d + 0.001, d), 0.0);
    }
  }
  // The onset ends at full strength, where its tail takes over.
  for (double d : {0.03, 0.08}) {
    EXPECT_LT(sweep(onset_envelope, d, 0).step, 0.02) << d;
  }
  for (double t = 0; t < kOnsetTailSeconds + 0.01; t += 1.0 / 48000) {
    ASSERT_LT(std::abs(onset_tail(t + 1.0 / 48000) - onset_tail(t)), 0.02) << t;
  }
}

TEST(PhoneEnvelope, NucleiDecayAfterAShortAttack) {
  const double d = 0.15;
  EXPECT_GT(nucleus_envelope(0.008, d), 0.95);
  EXPECT_GT(nucleus_envelope(0.2 * d, d), nucleus_envelope(0.7 * d, d));
  EXPECT_GT(voiceless_envelope(0.2 * d, d), voiceless_envelope(0.7 * d, d));
}

// The onset /h/ swells into its vowel and hands over to the tail, which fades out.
TEST(PhoneEnvelope, OnsetSwellsIntoTheVowel) {
  const double d = 0.07;
  EXPECT_EQ(onset_envelope(0, d), 0.0);
  double previous = onset_envelope(0.01, d);
  for (double t = 0.011; t <= d; t += 0.001) {
    EXPECT_GT(onset_envelope(t, d), previous) << t;
    previous = onset_envelope(t, d);
  }
  EXPECT_NEAR(onset_envelope(d, d), 1.0, 1e-12);
  EXPECT_NEAR(onset_tail(0), 1.0, 1e-12);
  EXPECT_LT(onset_tail(0.5 * kOnsetTailSeconds), 1.0);
  EXPECT_NEAR(onset_tail(kOnsetTailSeconds), 0.0, 1e-12);
  EXPECT_EQ(onset_tail(kOnsetTailSeconds + 0.001), 0.0);
}

}  // namespace
}  // namespace lasyn
