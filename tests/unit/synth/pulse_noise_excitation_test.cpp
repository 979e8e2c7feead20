// The pulse/noise excitation against hand-worked pulse trains (positions and heights from the
// phase-counter rule, including pitch interpolated within a frame and a voicing restart), its
// power per sample, the pitch marks it shares with the DSM excitation, determinism and bad
// inputs.
#include "synth/pulse_noise_excitation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numeric>
#include <utility>
#include <vector>

#include "core/error.hpp"

namespace lasyn {
namespace {

// (sample, height) of every non-zero sample.
std::vector<std::pair<std::size_t, double>> pulses(const std::vector<double>& x) {
  std::vector<std::pair<std::size_t, double>> result;
  for (std::size_t n = 0; n < x.size(); ++n) {
    if (x[n] != 0) result.emplace_back(n, x[n]);
  }
  return result;
}

double power(const std::vector<double>& x, std::size_t begin, std::size_t end) {
  double sum = 0;
  for (std::size_t n = begin; n < end; ++n) sum += x[n] * x[n];
  return sum / (end - begin);
}

TEST(PulseNoiseExcitation, ConstantPeriodPulsesOfHeightSqrtPeriod) {
  // 200 Hz at 16 kHz: T = 80. The counter starts at T and gains 1 before each test, so the
  // first pulse is at 0 and leaves 1, the next at 79, then every 80.
  const std::vector<double> f0(4, 200.0);
  const std::vector<double> x = pulse_noise_excitation(f0, {16000, 80, 1});
  ASSERT_EQ(x.size(), 320u);
  const auto found = pulses(x);
  ASSERT_EQ(found.size(), 5u);
  const std::size_t expected[] = {0, 79, 159, 239, 319};
  for (std::size_t i = 0; i < found.size(); ++i) {
    EXPECT_EQ(found[i].first, expected[i]);
    EXPECT_DOUBLE_EQ(found[i].second, std::sqrt(80.0));
  }
}

TEST(PulseNoiseExcitation, PeriodMovesLinearlyWithinAFrame) {
  // fs 1000, P 20: periods 10, 20, 20. In frame 0 the period at sample k is 10 + k / 2; the
  // counter after the pulse at 0 is 1 + k at sample k, reaching 10 + k / 2 at k = 18 (period
  // 19), leaving 0; then frame 1 (20 to its end, held by frame 2) fires 20 samples later.
  const std::vector<double> f0 = {100, 50, 50};
  const std::vector<double> x = pulse_noise_excitation(f0, {1000, 20, 1});
  const auto found = pulses(x);
  ASSERT_EQ(found.size(), 4u);
  const std::pair<std::size_t, double> expected[] = {{0, 10}, {18, 19}, {38, 20}, {58, 20}};
  for (std::size_t i = 0; i < found.size(); ++i) {
    EXPECT_EQ(found[i].first, expected[i].first);
    EXPECT_DOUBLE_EQ(found[i].second, std::sqrt(expected[i].second));
  }
}

TEST(PulseNoiseExcitation, VoicedFrameBeforeUnvoicedKeepsPulsesAndStretchesRestart) {
  const std::vector<double> f0 = {100, 100, 0, 100, 100};  // fs 1000: T = 10, P = 20
  const std::vector<double> x = pulse_noise_excitation(f0, {1000, 20, 3});
  std::vector<std::size_t> voiced_pulses;
  for (std::size_t n = 0; n < x.size(); ++n) {
    if ((n < 40 || n >= 60) && x[n] != 0) voiced_pulses.push_back(n);
  }
  const std::vector<std::size_t> expected = {0, 9, 19, 29, 39, 60, 69, 79, 89, 99};
  EXPECT_EQ(voiced_pulses, expected);
  for (std::size_t n = 40; n < 60; ++n) EXPECT_NE(x[n], 0.0) << n;  // noise
}

TEST(PulseNoiseExcitation, PitchMarksArePulses) {
  std::vector<double> f0;
  for (int t = 0; t < 120; ++t) f0.push_back(t % 40 < 30 ? 100 + 3.7 * t : 0.0);
  const std::vector<double> x = pulse_noise_excitation(f0, {16000, 80, 1});
  const std::vector<PitchMark> marks = pitch_marks(f0, 16000, 80);
  std::size_t i = 0;
  for (std::size_t n = 0; n < x.size(); ++n) {
    if (f0[n / 80] == 0) continue;
    if (x[n] == 0) continue;
    ASSERT_LT(i, marks.size());
    EXPECT_EQ(marks[i].sample, n);
    EXPECT_DOUBLE_EQ(std::sqrt(marks[i].period), x[n]);
    ++i;
  }
  EXPECT_EQ(i, marks.size());
}

TEST(PulseNoiseExcitation, UnitPowerPerSampleVoicedAndUnvoiced) {
  // 100 voiced frames gliding 90 -> 250 Hz, then 100 unvoiced frames.
  std::vector<double> f0(200, 0.0);
  for (int t = 0; t < 100; ++t) f0[t] = 90 + 1.6 * t;
  const std::vector<double> x = pulse_noise_excitation(f0, {16000, 80, 11});
  EXPECT_NEAR(power(x, 0, 8000), 1.0, 0.03);      // within one period of 8000 samples
  EXPECT_NEAR(power(x, 8000, 16000), 1.0, 0.05);  // sd of the estimate ~0.016
  const double mean = std::accumulate(x.begin() + 8000, x.end(), 0.0) / 8000;
  EXPECT_NEAR(mean, 0.0, 0.05);
}

TEST(PulseNoiseExcitation, SeededNoise) {
  const std::vector<double> f0 = {0, 0, 120, 120, 0};
  const auto a = pulse_noise_excitation(f0, {16000, 80, 5});
  EXPECT_EQ(a, pulse_noise_excitation(f0, {16000, 80, 5}));
  const auto b = pulse_noise_excitation(f0, {16000, 80, 6});
  for (std::size_t n = 160; n < 320; ++n) EXPECT_EQ(a[n], b[n]);
  std::size_t differing = 0;
  for (std::size_t n = 0; n < 160; ++n) differing += a[n] != b[n];
  EXPECT_EQ(differing, 160u);
}

TEST(PulseNoiseExcitation, EmptyF0GivesNoSamples) {
  EXPECT_TRUE(pulse_noise_excitation(std::vector<double>{}).empty());
}

TEST(PulseNoiseExcitation, RejectsBadInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (double bad : {-1.0, nan, inf, 8000.5}) {
    const std::vector<double> f0 = {100, bad, 100};
    EXPECT_THROW(pulse_noise_excitation(f0, {16000, 80, 1}), Error) << bad;
    EXPECT_THROW(pitch_marks(f0, 16000, 80), Error) << bad;
  }
  const std::vector<double> f0 = {100, 100};
  EXPECT_THROW(pulse_noise_excitation(f0, {16000, 0, 1}), Error);
  EXPECT_THROW(pulse_noise_excitation(f0, {0, 80, 1}), Error);
  EXPECT_THROW(pulse_noise_excitation(f0, {nan, 80, 1}), Error);
  EXPECT_NO_THROW(pulse_noise_excitation(std::vector<double>{8000.0}, {16000, 80, 1}));
}

}  // namespace
}  // namespace lasyn
