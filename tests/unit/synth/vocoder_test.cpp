// The vocoder: frames x P samples; a flat mel-cepstrum is the gain exp(c(0)) alone, so unit-power
// excitation comes out at power exp(2 c(0)); a constant mel-cepstrum driven by a periodic pulse
// train gives harmonics on the warped-cepstrum envelope |H(w)| = exp(sum c(m) cos(m w~)),
// computed here directly from the definition rather than through the MLSA filter; the last
// frame is filtered with its own coefficients (as if repeated); bad inputs; determinism and
// which samples the seed reaches.
#include "synth/vocoder.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <iostream>
#include <numbers>
#include <vector>

#include "core/error.hpp"
#include "synth/pulse_noise_excitation.hpp"
#include "tests/unit/synth/residual_pulse.hpp"

namespace lasyn {
namespace {

constexpr double kRate = 16000;
constexpr int kFrame = 80;

VocoderOptions pulse_options(std::uint64_t seed = 1) {
  VocoderOptions o;
  o.sample_rate = kRate;
  o.frame_period = kFrame;
  o.alpha = 0.42;
  o.excitation = Excitation::Pulse;
  o.seed = seed;
  return o;
}

Eigen::MatrixXd constant_frames(int frames, const std::vector<double>& c) {
  Eigen::MatrixXd mc(frames, static_cast<Eigen::Index>(c.size()));
  for (int t = 0; t < frames; ++t)
    for (std::size_t m = 0; m < c.size(); ++m) mc(t, static_cast<Eigen::Index>(m)) = c[m];
  return mc;
}

double power(const std::vector<double>& x, std::size_t begin, std::size_t end) {
  double sum = 0;
  for (std::size_t n = begin; n < end; ++n) sum += x[n] * x[n];
  return sum / static_cast<double>(end - begin);
}

TEST(Vocoder, OutputIsFramesTimesFramePeriod) {
  for (int period : {80, 37}) {
    VocoderOptions o = pulse_options();
    o.frame_period = period;
    const std::vector<double> f0 = {120, 0, 0, 130, 140, 150, 0};
    const Eigen::MatrixXd mc = constant_frames(7, {-2, 0.3, 0.1});
    EXPECT_EQ(vocode(mc, f0, o).size(), 7u * period);
    o.excitation = Excitation::Dsm;
    EXPECT_EQ(vocode(mc, f0, o, residual_pulse()).size(), 7u * period);
  }
  // One frame: nothing to interpolate towards, still a whole frame.
  EXPECT_EQ(vocode(constant_frames(1, {0}), std::vector<double>{100.0}, pulse_options()).size(),
            80u);
}

TEST(Vocoder, FlatSpectrumIsTheGainExpC0) {
  // c = (c0, 0, ..., 0): b = c, so every basic filter is zero and the MLSA filter is exp(c0).
  const double c0 = -1.7;
  std::vector<double> f0(100, 130.0);  // period 123.08 samples: about 65 pulses
  for (int t = 40; t < 70; ++t) f0[t] = 0;
  const Eigen::MatrixXd mc = constant_frames(100, {c0, 0, 0, 0, 0});
  const std::vector<double> y = vocode(mc, f0, pulse_options(5));
  const std::vector<double> x = pulse_noise_excitation(f0, {kRate, kFrame, 5});
  ASSERT_EQ(y.size(), x.size());
  for (std::size_t n = 0; n < y.size(); ++n) ASSERT_NEAR(y[n], std::exp(c0) * x[n], 1e-12) << n;
  // Unit-power excitation, both halves: pulses sqrt(T) every T samples and unit-variance noise.
  const double expected = std::exp(2 * c0);
  const double voiced = power(y, 0, 40 * kFrame), unvoiced = power(y, 40 * kFrame, 70 * kFrame);
  std::cout << "power / exp(2 c0): voiced " << voiced / expected << ", unvoiced "
            << unvoiced / expected << "\n";
  EXPECT_NEAR(voiced / expected, 1.0, 0.03);    // whole pulses over 3200 samples: within 1/26
  EXPECT_NEAR(unvoiced / expected, 1.0, 0.06);  // 2400 noise samples: sd 0.029
}

TEST(Vocoder, HarmonicsFollowTheMelCepstralEnvelope) {
  // F0 160 Hz: T = 100 samples exactly, so after the first pulse's transient the output is
  // periodic and one period's DFT holds the harmonics sqrt(T) H(2 pi k / T).
  const std::vector<double> c = {-1.0, 0.8, -0.3, 0.2, 0.1, -0.05, 0.03};
  const double alpha = 0.42;
  const Eigen::MatrixXd mc = constant_frames(80, c);
  const std::vector<double> f0(80, 160.0);
  const std::vector<double> y = vocode(mc, f0, pulse_options());
  constexpr int kPeriod = 100;
  const std::size_t start = 60 * kFrame + 1;  // a pulse sits at 99 + 100 j
  double worst_db = 0;
  for (int k = 1; k < kPeriod / 2; ++k) {
    const double w = 2 * std::numbers::pi * k / kPeriod;
    std::complex<double> bin = 0;
    for (int n = 0; n < kPeriod; ++n) bin += y[start + n] * std::polar(1.0, -w * n);
    const double warped = std::atan2((1 - alpha * alpha) * std::sin(w),
                                     (1 + alpha * alpha) * std::cos(w) - 2 * alpha);
    double log_h = 0;
    for (std::size_t m = 0; m < c.size(); ++m) log_h += c[m] * std::cos(m * warped);
    const double error_db =
        20 * std::log10(std::abs(bin) / std::sqrt(double(kPeriod))) - 20 * log_h / std::log(10.0);
    worst_db = std::max(worst_db, std::abs(error_db));
  }
  std::cout << "worst harmonic vs envelope: " << worst_db << " dB\n";
  EXPECT_LT(worst_db, 0.05);
}

TEST(Vocoder, LastFrameIsFilteredWithItsOwnCoefficients) {
  // Frames A, B and A, B, B agree over their first two frames: frame 1 moves from B to B.
  const std::vector<double> a = {-1.0, 0.9, -0.2, 0.1}, b = {-0.5, -0.4, 0.3, -0.1};
  Eigen::MatrixXd two(2, 4), three(3, 4);
  two << Eigen::RowVectorXd::Map(a.data(), 4), Eigen::RowVectorXd::Map(b.data(), 4);
  three << two, Eigen::RowVectorXd::Map(b.data(), 4);
  const std::vector<double> f0_two = {150, 150}, f0_three = {150, 150, 150};
  const std::vector<double> short_one = vocode(two, f0_two, pulse_options());
  const std::vector<double> long_one = vocode(three, f0_three, pulse_options());
  ASSERT_EQ(short_one.size(), 160u);
  for (std::size_t n = 0; n < short_one.size(); ++n)
    EXPECT_DOUBLE_EQ(short_one[n], long_one[n]) << n;
  // And frame 1 does differ from what a constant A would give: B is used.
  const std::vector<double> all_a = vocode(constant_frames(2, a), f0_two, pulse_options());
  double difference = 0;
  for (std::size_t n = 80; n < 160; ++n) difference += std::abs(all_a[n] - short_one[n]);
  EXPECT_GT(difference, 0.1);
}

TEST(Vocoder, Errors) {
  const Eigen::MatrixXd mc = constant_frames(4, {-1, 0.2});
  const std::vector<double> f0 = {100, 100, 0, 100};
  EXPECT_THROW(vocode(mc, std::vector<double>{100, 100, 0}, pulse_options()), Error);
  EXPECT_THROW(vocode(mc, std::vector<double>{100, 100, 0, 100, 1}, pulse_options()), Error);
  EXPECT_THROW(vocode(Eigen::MatrixXd(0, 2), std::vector<double>{}, pulse_options()), Error);
  EXPECT_THROW(vocode(Eigen::MatrixXd(4, 0), f0, pulse_options()), Error);
  VocoderOptions dsm = pulse_options();
  dsm.excitation = Excitation::Dsm;
  EXPECT_THROW(vocode(mc, f0, dsm), Error);
  EXPECT_NO_THROW(vocode(mc, f0, dsm, residual_pulse()));
  VocoderOptions bad = pulse_options();
  bad.frame_period = 0;
  EXPECT_THROW(vocode(mc, f0, bad), Error);
  bad = pulse_options();
  bad.alpha = 1.0;
  EXPECT_THROW(vocode(mc, f0, bad), Error);
  EXPECT_THROW(vocode(mc, std::vector<double>{100, -5, 0, 100}, pulse_options()), Error);
  Eigen::MatrixXd nan = mc;
  nan(2, 1) = std::nan("");
  EXPECT_THROW(vocode(nan, f0, pulse_options()), Error);
  EXPECT_STREQ(excitation_name(Excitation::Pulse), "pulse");
  EXPECT_STREQ(excitation_name(Excitation::Dsm), "dsm");
}

TEST(Vocoder, SeedReachesOnlyTheNoise) {
  const Eigen::MatrixXd mc = constant_frames(30, {-1.0, 0.6, -0.2, 0.1});
  std::vector<double> voiced(30, 180.0), mixed = voiced;
  for (int t = 12; t < 18; ++t) mixed[t] = 0;
  for (Excitation excitation : {Excitation::Pulse, Excitation::Dsm}) {
    VocoderOptions one = pulse_options(1), two = pulse_options(2);
    one.excitation = two.excitation = excitation;
    const auto e = residual_pulse();
    EXPECT_EQ(vocode(mc, mixed, one, e), vocode(mc, mixed, one, e)) << excitation_name(excitation);
    const std::vector<double> y1 = vocode(mc, mixed, one, e), y2 = vocode(mc, mixed, two, e);
    // The unvoiced frames are seeded noise in both excitations.
    EXPECT_NE(std::vector<double>(y1.begin() + 12 * kFrame, y1.begin() + 18 * kFrame),
              std::vector<double>(y2.begin() + 12 * kFrame, y2.begin() + 18 * kFrame));
    if (excitation == Excitation::Pulse) {
      // Pulses are deterministic; the causal filter has seen no noise before frame 12.
      EXPECT_EQ(vocode(mc, voiced, one), vocode(mc, voiced, two));
      EXPECT_TRUE(std::equal(y1.begin(), y1.begin() + 12 * kFrame, y2.begin()));
    } else {
      // DSM's voiced high band is noise too.
      EXPECT_NE(vocode(mc, voiced, one, e), vocode(mc, voiced, two, e));
    }
  }
}

}  // namespace
}  // namespace lasyn
