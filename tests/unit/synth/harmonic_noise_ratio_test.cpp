// HNR above a cutoff on signals built from known components: pure harmonics, white noise and
// their mixes, each checked against the ratio predicted from the components' powers in the band
// and the share of the band that lies within +-F0/4 of a harmonic.
#include "synth/harmonic_noise_ratio.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "tests/support/error_text.hpp"

namespace lasyn {
namespace {

using ::testing::HasSubstr;
using testing_support::error_of;

constexpr double kRate = 16000;
constexpr std::size_t kHop = 80;  // 5 ms
constexpr std::size_t kSecond = 16000;

// Harmonics k * f0 < below_hz of amplitude `amplitude`, random phases.
std::vector<float> harmonics(double f0, double below_hz, double amplitude, std::size_t n,
                             Rng& rng) {
  std::vector<double> x(n, 0.0);
  for (int k = 1; k * f0 < below_hz; ++k) {
    const double phase = rng.uniform(0, 2 * std::numbers::pi);
    const double step = 2 * std::numbers::pi * k * f0 / kRate;
    for (std::size_t i = 0; i < n; ++i) x[i] += amplitude * std::cos(step * i + phase);
  }
  return std::vector<float>(x.begin(), x.end());
}

std::vector<float> with_white_noise(std::vector<float> x, double sd, Rng& rng) {
  for (float& v : x) v += static_cast<float>(rng.normal(0, sd));
  return x;
}

// Power of the harmonics k * f0 strictly inside (lo, hi), each of amplitude A: A^2 / 2 apiece.
double harmonic_power(double f0, double lo, double hi, double amplitude) {
  int count = 0;
  for (int k = 1; k * f0 < hi; ++k) count += k * f0 > lo;
  return count * amplitude * amplitude / 2;
}

// The share of [lo, hi] within half_width * f0 of a multiple of f0, by adding up overlaps.
double harmonic_share(double f0, double lo, double hi, double half_width) {
  double inside = 0;
  for (int k = 0; (k - half_width) * f0 < hi; ++k) {
    const double a = std::max(lo, (k - half_width) * f0), b = std::min(hi, (k + half_width) * f0);
    inside += std::max(0.0, b - a);
  }
  return inside / (hi - lo);
}

// What the measure should read for harmonic power H and white-noise power N in the band:
// the noise splits between harmonic and noise bins by their shares of the band.
double predicted_db(double harmonic, double noise, double share) {
  return 10 * std::log10((harmonic + share * noise) / ((1 - share) * noise));
}

HarmonicNoiseTotals constant_track(const std::vector<float>& x, double f0,
                                   const HarmonicNoiseOptions& options = {}) {
  return harmonic_noise_ratio_track(x, kRate, std::vector<double>(x.size() / kHop, f0), kHop,
                                    options);
}

TEST(HarmonicNoiseRatio, PureHarmonicsReadHigh) {
  Rng rng(11);
  for (double f0 : {200.0, 400.0}) {
    const std::vector<float> x = harmonics(f0, kRate / 2, 0.1, kSecond / 2, rng);
    const std::optional<double> hnr = harmonic_noise_ratio(x, kRate, 4000, f0);
    ASSERT_TRUE(hnr.has_value());
    EXPECT_GT(*hnr, 20) << f0;
    EXPECT_LT(*hnr, 30) << f0;  // the 6-period Hann window's ceiling, about 22 dB
    const HarmonicNoiseTotals track = constant_track(x, f0);
    EXPECT_EQ(track.frames, kSecond / 2 / kHop);
    EXPECT_GT(track.mean_db(), 20) << f0;
  }
}

TEST(HarmonicNoiseRatio, WhiteNoiseReadsTheRatioOfTheBandShares) {
  Rng rng(12);
  const std::vector<float> noise = with_white_noise(std::vector<float>(kSecond, 0.0f), 0.1, rng);
  // 4-8 kHz is a whole number of 200 Hz spacings, so +-F0/4 covers half of it: 0 dB.
  EXPECT_NEAR(harmonic_share(200, 4000, 8000, 0.25), 0.5, 1e-12);
  EXPECT_NEAR(constant_track(noise, 200).mean_db(), 0, 0.5);
  for (double f0 : {230.0, 317.0}) {
    for (double half_width : {0.25, 0.125}) {
      const double share = harmonic_share(f0, 4000, 8000, half_width);
      HarmonicNoiseOptions options;
      options.half_width = half_width;
      EXPECT_NEAR(constant_track(noise, f0, options).mean_db(),
                  10 * std::log10(share / (1 - share)), 0.5)
          << f0 << " Hz, half-width " << half_width;
    }
  }
}

TEST(HarmonicNoiseRatio, MixesReadThePredictedRatio) {
  Rng rng(13);
  const double f0 = 230, amplitude = 0.05;
  const double share = harmonic_share(f0, 4000, 8000, 0.25);
  const double harmonic = harmonic_power(f0, 4000, 8000, amplitude);  // 17 harmonics
  ASSERT_NEAR(harmonic, 17 * amplitude * amplitude / 2, 1e-15);
  const std::vector<float> voiced = harmonics(f0, kRate / 2, amplitude, kSecond, rng);
  for (double true_db : {-10.0, 0.0, 10.0}) {
    // White noise of variance s^2 puts s^2 / 2 into 4-8 kHz.
    const double noise = harmonic / std::pow(10, true_db / 10);
    const std::vector<float> x = with_white_noise(voiced, std::sqrt(2 * noise), rng);
    EXPECT_NEAR(constant_track(x, f0).mean_db(), predicted_db(harmonic, noise, share), 1.0)
        << true_db << " dB";
  }
}

TEST(HarmonicNoiseRatio, OnlyTheBandAboveTheCutoffCounts) {
  Rng rng(14);
  const double f0 = 200;
  // Strong harmonics up to 3.8 kHz, weak white noise everywhere.
  const std::vector<float> x = with_white_noise(harmonics(f0, 3900, 0.1, kSecond, rng), 0.01, rng);
  const double above = constant_track(x, f0).mean_db();
  EXPECT_NEAR(above, 0, 0.5);  // noise alone, as in the white-noise case
  HarmonicNoiseOptions below;
  below.cutoff = 500;
  below.upper = 3700;
  // Per harmonic 0.1^2 / 2 against the noise's 0.01^2 * 100 / 8000 in its 200 Hz: 32 dB less
  // the window's leakage.
  EXPECT_GT(constant_track(x, f0, below).mean_db(), 20);
}

TEST(HarmonicNoiseRatio, TrackSkipsUnvoicedAndCountsSilentFrames) {
  Rng rng(15);
  const std::size_t silence = 3200;  // 0.2 s, then 0.3 s of harmonics
  std::vector<float> x(silence, 0.0f);
  const std::vector<float> voiced = harmonics(200, kRate / 2, 0.1, 4800, rng);
  x.insert(x.end(), voiced.begin(), voiced.end());
  std::vector<double> f0(100, 200.0);
  std::fill(f0.begin() + 50, f0.begin() + 60, 0.0);
  const HarmonicNoiseTotals summary = harmonic_noise_ratio_track(x, kRate, f0, kHop);
  // 480-sample windows: frames 0..37 end by sample 37 * 80 + 240 = 3200, in the silence.
  EXPECT_EQ(summary.silent_frames, 38u);
  EXPECT_EQ(summary.frames, 100u - 10u - 38u);

  HarmonicNoiseTotals pooled = summary;
  pooled += summary;
  EXPECT_EQ(pooled.frames, 2 * summary.frames);
  EXPECT_DOUBLE_EQ(pooled.mean_db(), summary.mean_db());
  EXPECT_TRUE(std::isnan(HarmonicNoiseTotals{}.mean_db()));
}

TEST(HarmonicNoiseRatio, BadInputIsRejected) {
  const std::vector<float> x(1000, 0.5f);
  HarmonicNoiseOptions o;
  EXPECT_THAT(error_of([&] { harmonic_noise_ratio(x, 500, 10, 100); }), HasSubstr("sample rate"));
  o.cutoff = 8000;
  EXPECT_THAT(error_of([&] { harmonic_noise_ratio(x, kRate, 10, 100, o); }), HasSubstr("cutoff"));
  o = {};
  o.upper = 3000;
  EXPECT_THAT(error_of([&] { harmonic_noise_ratio(x, kRate, 10, 100, o); }),
              HasSubstr("upper edge 3000 Hz"));
  o = {};
  o.periods = 0.5;
  EXPECT_THAT(error_of([&] { harmonic_noise_ratio(x, kRate, 10, 100, o); }), HasSubstr("periods"));
  o = {};
  o.half_width = 0.5;
  EXPECT_THAT(error_of([&] { harmonic_noise_ratio(x, kRate, 10, 100, o); }),
              HasSubstr("half-width"));
  EXPECT_THAT(error_of([&] { harmonic_noise_ratio(x, kRate, 10, 10); }),
              HasSubstr("F0 10 Hz is not in [20, 8000)"));
  EXPECT_THAT(error_of([&] { harmonic_noise_ratio(x, kRate, 10, std::nan("")); }), HasSubstr("F0"));
  EXPECT_THAT(error_of([&] { harmonic_noise_ratio(x, kRate, 1000, 100); }),
              HasSubstr("centre 1000 is past the signal's 1000 samples"));
  std::vector<float> bad = x;
  bad[700] = NAN;
  EXPECT_THAT(error_of([&] { harmonic_noise_ratio(bad, kRate, 600, 100); }),
              HasSubstr("sample 700 is not finite"));
  EXPECT_NO_THROW(harmonic_noise_ratio(bad, kRate, 100, 400));  // its window ends at 219

  EXPECT_THAT(
      error_of([&] { harmonic_noise_ratio_track(x, kRate, std::vector<double>(14, 100), kHop); }),
      HasSubstr("14 frames every 80 samples runs past"));
  EXPECT_THAT(
      error_of([&] { harmonic_noise_ratio_track(x, kRate, std::vector<double>(2, 100), 0); }),
      HasSubstr("hop of 0"));
  EXPECT_THAT(error_of([&] {
                harmonic_noise_ratio_track(x, kRate, std::vector<double>{0, -100}, kHop);
              }),
              HasSubstr("F0 -100 Hz of frame 1"));
  EXPECT_THAT(
      error_of([&] { harmonic_noise_ratio_track(bad, kRate, std::vector<double>{0}, kHop); }),
      HasSubstr("sample 700"));
}

}  // namespace
}  // namespace lasyn
