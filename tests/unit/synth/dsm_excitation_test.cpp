// The DSM excitation: its power per sample (about 1, as the pulse train's), a harmonic
// spectrum below the maximum voiced frequency and a noise-like one above it (harmonic-to-noise
// ratios measured by an FFT of an exactly periodic stretch: energy on the harmonic bins against
// the bins between them, compared with the pulse train's), glottal pulses at the pulse/noise
// excitation's pitch marks, unvoiced noise shared with it, determinism and bad inputs.
#include "synth/dsm_excitation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <iostream>
#include <limits>
#include <numbers>
#include <vector>

#include "core/error.hpp"
#include "synth/pulse_noise_excitation.hpp"
#include "tests/unit/synth/residual_pulse.hpp"

namespace lasyn {
namespace {

constexpr double kRate = 16000;
constexpr int kFrame = 80;

double power(const std::vector<double>& x, std::size_t begin, std::size_t end) {
  double sum = 0;
  for (std::size_t n = begin; n < end; ++n) sum += x[n] * x[n];
  return sum / (end - begin);
}

std::vector<std::complex<double>> fft(std::vector<std::complex<double>> a) {
  const std::size_t n = a.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  for (std::size_t length = 2; length <= n; length <<= 1) {
    const std::complex<double> root = std::polar(1.0, -2 * std::numbers::pi / length);
    for (std::size_t i = 0; i < n; i += length) {
      std::complex<double> w = 1;
      for (std::size_t k = 0; k < length / 2; ++k, w *= root) {
        const std::complex<double> u = a[i + k], v = a[i + k + length / 2] * w;
        a[i + k] = u + v;
        a[i + k + length / 2] = u - v;
      }
    }
  }
  return a;
}

struct Hnr {
  double below, above;  // dB
};

// F0 250 Hz (T = 64 samples) throughout: pulses at 0, 63, 127, ..., so 16384 samples from
// sample 8191 hold 256 whole periods and each harmonic falls on a bin, a multiple of 256. The
// ratio of energy on those bins to that on the others, below Fm - 600 Hz and above Fm + 600 Hz
// (clear of the filters' transition band), DC left out.
Hnr harmonic_to_noise(const std::vector<double>& x, double fm) {
  constexpr std::size_t kLength = 16384, kStart = 8191, kHarmonicBins = kLength / 64;
  std::vector<std::complex<double>> a(kLength);
  for (std::size_t n = 0; n < kLength; ++n) a[n] = x[kStart + n];
  const auto spectrum = fft(a);
  double harmonic[2] = {0, 0}, noise[2] = {0, 0};
  for (std::size_t k = 1; k <= kLength / 2; ++k) {
    const double f = k * kRate / kLength;
    const int band = f < fm - 600 ? 0 : f > fm + 600 ? 1 : -1;
    if (band < 0) continue;
    (k % kHarmonicBins == 0 ? harmonic : noise)[band] += std::norm(spectrum[k]);
  }
  auto db = [](double h, double n) { return 10 * std::log10(h / std::max(n, 1e-300)); };
  return {db(harmonic[0], noise[0]), db(harmonic[1], noise[1])};
}

TEST(DsmExcitation, HarmonicBelowFmNoiseAbove) {
  const std::vector<double> f0(400, 250.0);
  const ExcitationOptions options{kRate, kFrame, 3};
  const Hnr dsm = harmonic_to_noise(dsm_excitation(f0, residual_pulse(), options, 4000), 4000);
  const Hnr pulse = harmonic_to_noise(pulse_noise_excitation(f0, options), 4000);
  std::cout << "HNR below/above Fm: DSM " << dsm.below << " / " << dsm.above << " dB, pulse "
            << pulse.below << " / " << pulse.above << " dB\n";
  EXPECT_GT(pulse.below, 100);
  EXPECT_GT(pulse.above, 100);
  EXPECT_GT(dsm.below, 20);
  // Pure noise puts 1/256 of its energy on harmonic bins: -24 dB.
  EXPECT_LT(dsm.above, -15);
  EXPECT_GT(dsm.above, -30);
}

TEST(DsmExcitation, UnitPowerPerSample) {
  // Constant 250 Hz, then a glide 80 -> 320 Hz (periods 200 -> 50 samples, across the
  // eigenresidual's N = 100), then unvoiced.
  std::vector<double> f0(300, 0.0);
  for (int t = 0; t < 100; ++t) f0[t] = 250;
  for (int t = 100; t < 250; ++t) f0[t] = 80 + 1.6 * (t - 100);
  const std::vector<double> x = dsm_excitation(f0, residual_pulse(), {kRate, kFrame, 9});
  const double constant = power(x, 800, 8000), glide = power(x, 8000, 20000),
               unvoiced = power(x, 20000, 24000);
  std::cout << "power per sample: constant " << constant << ", glide " << glide << ", unvoiced "
            << unvoiced << "\n";
  EXPECT_NEAR(constant, 1.0, 0.1);
  EXPECT_NEAR(glide, 1.0, 0.1);
  EXPECT_NEAR(unvoiced, 1.0, 0.07);
}

TEST(DsmExcitation, AtTheEigenresidualsPeriodFramesAreItsCopies) {
  // F0 160 Hz: T = N = 100, so each frame is e itself, scaled to energy T; with Fm near
  // Nyquist (e has almost nothing above 7.7 kHz) the low-pass and the noise change little.
  // Marks at 0, 99, 199, ...: in between, the sum of the two overlapping copies.
  const std::vector<double> e = residual_pulse();
  double energy = 0;
  for (double v : e) energy += v * v;
  const double gain = std::sqrt(100 / energy);
  const std::vector<double> f0(40, 160.0);
  const std::vector<double> x = dsm_excitation(f0, e, {kRate, kFrame, 1}, 7990);
  double worst = 0;
  for (std::size_t n = 1000; n < 2000; ++n) {
    double expected = 0;
    for (std::size_t mark = 99; mark < 2200; mark += 100) {
      const std::ptrdiff_t d = static_cast<std::ptrdiff_t>(n) - static_cast<std::ptrdiff_t>(mark);
      if (std::abs(d) < 100) expected += gain * e[100 + d];
    }
    worst = std::max(worst, std::abs(x[n] - expected));
  }
  std::cout << "largest deviation from the copies: " << worst << " (gain " << gain << ")\n";
  // What is left is mostly e's Nyquist term, which the resampling drops (~2e-4 of e).
  EXPECT_LT(worst, 5e-4 * gain);
}

TEST(DsmExcitation, GlottalPulsesAtPitchMarks) {
  // A high Fm leaves little noise, so each pulse's negative peak stands out.
  std::vector<double> f0(200, 0.0);
  for (int t = 0; t < 200; ++t) f0[t] = t % 60 < 50 ? 110 + 1.2 * t : 0.0;
  const std::vector<double> x = dsm_excitation(f0, residual_pulse(), {kRate, kFrame, 2}, 6500);
  const std::vector<double> pulses = pulse_noise_excitation(f0, {kRate, kFrame, 2});
  const std::vector<PitchMark> marks = pitch_marks(f0, kRate, kFrame);
  ASSERT_GT(marks.size(), 100u);
  for (const PitchMark& mark : marks) {
    ASSERT_NE(pulses[mark.sample], 0.0);
    const std::size_t reach = static_cast<std::size_t>(mark.period / 4);
    std::size_t lowest = mark.sample;
    for (std::size_t n = mark.sample > reach ? mark.sample - reach : 0;
         n <= mark.sample + reach && n < x.size(); ++n) {
      if (f0[n / kFrame] > 0 && x[n] < x[lowest]) lowest = n;
    }
    EXPECT_EQ(lowest, mark.sample);
  }
}

TEST(DsmExcitation, UnvoicedSamplesAreThePulseNoiseOnes) {
  const std::vector<double> f0 = {0, 0, 150, 150, 150, 0, 0, 200, 0};
  const ExcitationOptions options{kRate, kFrame, 4};
  const auto dsm = dsm_excitation(f0, residual_pulse(), options);
  const auto baseline = pulse_noise_excitation(f0, options);
  ASSERT_EQ(dsm.size(), f0.size() * kFrame);
  for (std::size_t n = 0; n < dsm.size(); ++n) {
    if (f0[n / kFrame] == 0) {
      EXPECT_EQ(dsm[n], baseline[n]) << n;
    }
  }
}

TEST(DsmExcitation, SeededNoise) {
  const std::vector<double> f0 = {0, 0, 150, 150, 150, 0};
  const auto a = dsm_excitation(f0, residual_pulse(), {kRate, kFrame, 4});
  EXPECT_EQ(a, dsm_excitation(f0, residual_pulse(), {kRate, kFrame, 4}));
  const auto b = dsm_excitation(f0, residual_pulse(), {kRate, kFrame, 5});
  std::size_t voiced_differing = 0, unvoiced_differing = 0;
  for (std::size_t n = 0; n < a.size(); ++n) {
    (f0[n / kFrame] > 0 ? voiced_differing : unvoiced_differing) += a[n] != b[n];
  }
  EXPECT_GT(voiced_differing, 200u);
  EXPECT_EQ(unvoiced_differing, 240u);
}

TEST(DsmExcitation, RejectsBadInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> f0 = {100, 120, 0};
  const std::vector<double> e = residual_pulse();
  EXPECT_THROW(dsm_excitation(f0, std::vector<double>{}), Error);
  EXPECT_THROW(dsm_excitation(f0, std::vector<double>{0.5, -1, 0.2}), Error);  // odd
  EXPECT_THROW(dsm_excitation(f0, std::vector<double>(8, 0.0)), Error);
  EXPECT_THROW(dsm_excitation(f0, std::vector<double>{0.1, nan}), Error);
  for (double fm : {0.0, -100.0, 8000.0, 9000.0, nan}) {
    EXPECT_THROW(dsm_excitation(f0, e, {kRate, kFrame, 1}, fm), Error) << fm;
  }
  for (double bad : {-1.0, nan, std::numeric_limits<double>::infinity()}) {
    const std::vector<double> bad_f0 = {100, bad};
    EXPECT_THROW(dsm_excitation(bad_f0, e), Error) << bad;
  }
  EXPECT_THROW(dsm_excitation(f0, e, {kRate, 0, 1}), Error);
  EXPECT_NO_THROW(dsm_excitation(f0, e, {kRate, kFrame, 1}, 7999));
}

}  // namespace
}  // namespace lasyn
