// Audio feature extraction: SPTK's framing and mcep recipe frame by frame, F0 on a synthetic
// vowel, and the HTS observation layout with MSD log F0 whose deltas stay inside voiced runs.
// Both spectrum methods: bitwise independent of the thread count, their names, and CheapTrick's
// envelope at 400 Hz staying near the filter's where the fixed window's follows the harmonics.

#include "synth/audio_features.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>
#include <vector>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "corpus/demo/glottal_source.hpp"
#include "corpus/demo/resonator.hpp"
#include "synth/dynamic_features.hpp"
#include "synth/mel_cepstrum.hpp"

namespace lasyn {
namespace {

constexpr double kRate = 16000;

// 0.3 s of a 200 Hz KLGLOTT88 vowel through /a/-like formants, then 0.2 s of silence.
std::vector<float> vowel_then_silence() {
  Rng rng(11);
  GlottalOptions settings;
  settings.jitter = 0.002;
  settings.shimmer_db = 0.1;
  GlottalSource source(kRate, settings);
  Resonator f1(700, 130, kRate), f2(1220, 70, kRate), f3(2600, 160, kRate);
  std::vector<float> out;
  for (int i = 0; i < 4800; ++i) {
    const GlottalSample g = source.next(200, rng);
    out.push_back(static_cast<float>(f3.process(f2.process(f1.process(g.voice)))));
  }
  float peak = 0;
  for (float v : out) peak = std::max(peak, std::abs(v));
  for (float& v : out) v *= 0.5f / peak;
  out.resize(8000, 0.0f);
  return out;
}

std::vector<float> noise(std::size_t n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<float> out(n);
  for (float& x : out) x = static_cast<float>(rng.normal(0, 0.1));
  return out;
}

AudioFeatureOptions small_options() {
  AudioFeatureOptions o;
  o.order = 12;
  return o;
}

TEST(AudioFeatures, FrameCountAndRate) {
  const std::vector<float> x = noise(1000, 1);
  const AudioFeatures f = analyse_audio(x, kRate, small_options());
  // ceil(1000 / 80) = 13 frames, centred on samples 0, 80, ..., 960.
  EXPECT_EQ(f.mel_cepstrum.rows(), 13);
  EXPECT_EQ(f.mel_cepstrum.cols(), 13);
  EXPECT_EQ(f.f0.size(), 13u);
  EXPECT_DOUBLE_EQ(f.frame_rate, 200);
  const AudioFeatures g = analyse_audio(std::vector<float>(1040, 0.1f), kRate, small_options());
  EXPECT_EQ(g.mel_cepstrum.rows(), 13);
  EXPECT_EQ(analyse_audio(std::vector<float>(1041, 0.1f), kRate, small_options()).f0.size(), 14u);
}

TEST(AudioFeatures, FrameCentredOnItsSample) {
  // An odd window (401 samples) is symmetric about its middle sample, so an impulse at the
  // centre of frame 10 (sample 800) is seen equally by frames 9 and 11, most by frame 10.
  std::vector<float> x(2000, 0.0f);
  x[800] = 1.0f;
  AudioFeatureOptions o = small_options();
  o.spectrum = SpectrumMethod::Mcep;  // the fixed window is the one centred on the frame
  o.window_length = 401 / kRate;
  const AudioFeatures f = analyse_audio(x, kRate, o);
  const auto c0 = f.mel_cepstrum.col(0);
  EXPECT_NEAR(c0(9), c0(11), 1e-9);
  EXPECT_GT(c0(10), c0(9) + 0.1);
  EXPECT_NEAR(c0(8), c0(12), 1e-9);
  EXPECT_GT(c0(9), c0(8) + 0.1);
}

TEST(AudioFeatures, RowsAreMcepOfSptkFrames) {
  const std::vector<float> x = noise(3000, 2);
  AudioFeatureOptions o = small_options();
  o.spectrum = SpectrumMethod::Mcep;
  const AudioFeatures f = analyse_audio(x, kRate, o);
  const std::vector<double> signal(x.begin(), x.end());
  const auto frames = sptk_frames(signal, 400, 80);
  ASSERT_EQ(static_cast<std::size_t>(f.mel_cepstrum.rows()), frames.size());
  const std::vector<double> window = sptk_window(400);
  MelCepstrumOptions m;
  m.order = 12;
  m.alpha = 0.42;
  m.fft_length = 512;
  m.small_value = 1e-8;
  for (std::size_t t = 0; t < frames.size(); ++t) {
    std::vector<double> w(400);
    for (std::size_t i = 0; i < 400; ++i) w[i] = frames[t][i] * window[i];
    const std::vector<double> c = mel_cepstrum(w, m);
    for (std::size_t j = 0; j < c.size(); ++j)
      ASSERT_EQ(f.mel_cepstrum(static_cast<Eigen::Index>(t), static_cast<Eigen::Index>(j)), c[j])
          << t << " " << j;
  }
}

TEST(AudioFeatures, VowelVoicedAtItsF0SilenceUnvoiced) {
  for (SpectrumMethod method : {SpectrumMethod::Mcep, SpectrumMethod::CheapTrick}) {
    AudioFeatureOptions o = small_options();
    o.spectrum = method;
    const AudioFeatures f = analyse_audio(vowel_then_silence(), kRate, o);
    ASSERT_EQ(f.f0.size(), 100u);
    // The vowel covers frames 0-59 (0-0.3 s); keep clear of its onset and offset.
    for (std::size_t t = 4; t < 56; ++t) {
      ASSERT_GT(f.f0[t], 0) << t;
      EXPECT_NEAR(f.f0[t], 200, 4) << t;
    }
    for (std::size_t t = 64; t < 100; ++t) EXPECT_EQ(f.f0[t], 0) << t;
    // Silence has the flat periodogram 1e-8 (mcep -e), whose mel-cepstrum is c0 = ln(1e-8) / 2
    // alone; CheapTrick's envelope of silence is its own floor 1e-12, to which the fit adds
    // that 1e-8. The vowel is far louder.
    const double floor = method == SpectrumMethod::Mcep ? 1e-8 : 1e-8 + 1e-12;
    EXPECT_NEAR(f.mel_cepstrum(80, 0), 0.5 * std::log(floor), 1e-9);
    EXPECT_NEAR(f.mel_cepstrum.row(80).tail(12).cwiseAbs().maxCoeff(), 0, 1e-9);
    EXPECT_GT(f.mel_cepstrum(30, 0), f.mel_cepstrum(80, 0) + 3);
  }
}

TEST(AudioFeatures, ObservationsLayoutAndMsd) {
  AudioFeatures f;
  Rng rng(5);
  f.mel_cepstrum.resize(12, 3);
  for (Eigen::Index t = 0; t < 12; ++t)
    for (Eigen::Index j = 0; j < 3; ++j) f.mel_cepstrum(t, j) = rng.normal(0, 1);
  f.f0 = {0, 100, 120, 150, 0, 0, 200, 0, 300, 310, 0, 0};
  f.frame_rate = 200;
  const Eigen::MatrixXd obs = audio_observations(f);
  const ObservationLayout layout = audio_layout(2);
  ASSERT_EQ(layout.width(), 12);
  ASSERT_EQ(obs.cols(), layout.width());
  ASSERT_EQ(obs.rows(), 12);
  EXPECT_EQ(layout.offset(1), 9);
  EXPECT_TRUE(obs.leftCols(9) == append_dynamic_features(f.mel_cepstrum));
  for (Eigen::Index t : {0, 4, 5, 7, 10, 11})
    for (int k = 9; k < 12; ++k) EXPECT_EQ(obs(t, k), -1e10) << t;
  // Run 100, 120, 150 by hand: deltas (l1 - l0)/2, (l2 - l0)/2, (l2 - l1)/2; delta-deltas
  // l1 - l0, l0 - 2 l1 + l2, l1 - l2.
  const double l0 = std::log(100.0), l1 = std::log(120.0), l2 = std::log(150.0);
  EXPECT_DOUBLE_EQ(obs(1, 9), l0);
  EXPECT_DOUBLE_EQ(obs(1, 10), (l1 - l0) / 2);
  EXPECT_DOUBLE_EQ(obs(2, 10), (l2 - l0) / 2);
  EXPECT_DOUBLE_EQ(obs(3, 10), (l2 - l1) / 2);
  EXPECT_DOUBLE_EQ(obs(1, 11), l1 - l0);
  EXPECT_NEAR(obs(2, 11), l0 - 2 * l1 + l2, 1e-15);
  EXPECT_DOUBLE_EQ(obs(3, 11), l1 - l2);
  // A one-frame run has zero dynamics; each run equals append_dynamic_features of itself.
  EXPECT_DOUBLE_EQ(obs(6, 9), std::log(200.0));
  EXPECT_EQ(obs(6, 10), 0);
  EXPECT_EQ(obs(6, 11), 0);
  Eigen::MatrixXd run(2, 1);
  run << std::log(300.0), std::log(310.0);
  EXPECT_TRUE(obs.block(8, 9, 2, 3) == append_dynamic_features(run));
  for (Eigen::Index t = 0; t < 12; ++t)
    EXPECT_EQ(frame_present(layout, 1, obs.row(t)), f.f0[static_cast<std::size_t>(t)] > 0) << t;
}

TEST(AudioFeatures, ObservationsOfAnalysedAudio) {
  const AudioFeatures f = analyse_audio(vowel_then_silence(), kRate, AudioFeatureOptions{});
  const Eigen::MatrixXd obs = audio_observations(f);
  EXPECT_EQ(obs.rows(), 100);
  EXPECT_EQ(obs.cols(), audio_layout(34).width());
  EXPECT_EQ(obs.cols(), 108);
  EXPECT_EQ(obs(90, 105), kUnvoicedValue);
  EXPECT_NEAR(obs(30, 105), std::log(200.0), 0.02);
}

TEST(AudioFeatures, ThreadCountDoesNotChangeResults) {
  std::vector<float> x = vowel_then_silence();
  const std::vector<float> tail = noise(8000, 3);
  x.insert(x.end(), tail.begin(), tail.end());
  AudioFeatureOptions o = small_options();
  o.threads = 1;
  const AudioFeatures one = analyse_audio(x, kRate, o);
  o.threads = 3;
  const AudioFeatures three = analyse_audio(x, kRate, o);
  ASSERT_EQ(one.mel_cepstrum.rows(), 200);  // several blocks of frames
  EXPECT_TRUE(one.mel_cepstrum == three.mel_cepstrum);
  EXPECT_EQ(one.f0, three.f0);
}

TEST(AudioFeatures, BothMethodsBitwiseEqualForOneAndTwoThreads) {
  std::vector<float> x = vowel_then_silence();
  const std::vector<float> tail = noise(8000, 6);
  x.insert(x.end(), tail.begin(), tail.end());
  for (SpectrumMethod method : {SpectrumMethod::CheapTrick, SpectrumMethod::Mcep}) {
    AudioFeatureOptions o;
    o.spectrum = method;
    o.threads = 1;
    const AudioFeatures one = analyse_audio(x, kRate, o);
    o.threads = 2;
    const AudioFeatures two = analyse_audio(x, kRate, o);
    ASSERT_EQ(one.mel_cepstrum.rows(), 200) << spectrum_method_name(method);  // 4 blocks
    EXPECT_TRUE(one.mel_cepstrum == two.mel_cepstrum) << spectrum_method_name(method);
    EXPECT_EQ(one.f0, two.f0) << spectrum_method_name(method);
  }
}

TEST(AudioFeatures, SpectrumMethodNamesRoundTrip) {
  for (SpectrumMethod method : {SpectrumMethod::CheapTrick, SpectrumMethod::Mcep})
    EXPECT_EQ(spectrum_method_from_name(spectrum_method_name(method)), method);
  EXPECT_STREQ(spectrum_method_name(SpectrumMethod::CheapTrick), "cheaptrick");
  EXPECT_STREQ(spectrum_method_name(SpectrumMethod::Mcep), "mcep");
  EXPECT_EQ(AudioFeatureOptions{}.spectrum, SpectrumMethod::CheapTrick);
  for (const char* name : {"", "CheapTrick", "world", "mcep "})
    EXPECT_THROW(spectrum_method_from_name(name), Error) << name;
}

// Equal-amplitude harmonics of f0 (a pulse train's, amplitude 2 / T0) through /a/-like formants,
// 0.1 s of warm-up dropped, 0.5 s kept.
std::vector<float> harmonics_through_formants(double f0) {
  Resonator f1(700, 130, kRate), f2(1220, 70, kRate), f3(2600, 160, kRate);
  const double amplitude = 2 * f0 / kRate;
  std::vector<float> out;
  for (int n = 0; n < 9600; ++n) {
    double x = 0;
    for (int k = 1; k * f0 < kRate / 2; ++k)
      x += amplitude * std::cos(2 * std::numbers::pi * k * f0 * n / kRate);
    const double y = f3.process(f2.process(f1.process(x)));
    if (n >= 1600) out.push_back(static_cast<float>(y));
  }
  return out;
}

// Mean MCD (dB, c(0) left out) between the rows of a and b over frames [first, end).
double mean_mcd(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, int first, int end) {
  double sum = 0;
  for (int t = first; t < end; ++t) {
    const auto d = a.row(t).tail(a.cols() - 1) - b.row(t).tail(b.cols() - 1);
    sum += 10 / std::log(10.0) * std::sqrt(2 * d.squaredNorm());
  }
  return sum / (end - first);
}

TEST(AudioFeatures, CheapTrickKeepsTheEnvelopeAtHighF0) {
  // The 400 Hz voice's mel-cepstrum against the 120 Hz one of the same filter, by each method;
  // and both against the filter's own: the mel-cepstral fit of its |H|^2 on the same 512 bins.
  AudioFeatureOptions o;
  o.threads = 1;
  Resonator f1(700, 130, kRate), f2(1220, 70, kRate), f3(2600, 160, kRate);
  std::vector<double> envelope(257);
  for (std::size_t k = 0; k < envelope.size(); ++k) {
    const double f = k * kRate / 512;
    envelope[k] = std::pow(f1.gain_at(f, kRate) * f2.gain_at(f, kRate) * f3.gain_at(f, kRate), 2);
  }
  MelCepstrumOptions m;
  m.alpha = default_alpha(kRate);
  m.fft_length = 512;
  const std::vector<double> truth =
      MelCepstrumAnalyzer(m).analyse_power_spectrum(envelope).coefficients;
  const int first = 10, end = 90;  // clear of the edges' zero padding
  Eigen::MatrixXd truth_rows(end, static_cast<Eigen::Index>(truth.size()));
  for (int t = 0; t < end; ++t)
    truth_rows.row(t) =
        Eigen::RowVectorXd::Map(truth.data(), static_cast<Eigen::Index>(truth.size()));

  double to_low[2], to_truth_high[2], to_truth_low[2];
  for (int i = 0; i < 2; ++i) {
    o.spectrum = i == 0 ? SpectrumMethod::CheapTrick : SpectrumMethod::Mcep;
    const AudioFeatures high = analyse_audio(harmonics_through_formants(400), kRate, o);
    const AudioFeatures low = analyse_audio(harmonics_through_formants(120), kRate, o);
    ASSERT_EQ(high.mel_cepstrum.rows(), 100);
    for (int t = first; t < end; ++t) {
      ASSERT_NEAR(high.f0[t], 400, 4) << t;
      ASSERT_NEAR(low.f0[t], 120, 2) << t;
    }
    to_low[i] = mean_mcd(high.mel_cepstrum, low.mel_cepstrum, first, end);
    to_truth_high[i] = mean_mcd(high.mel_cepstrum, truth_rows, first, end);
    to_truth_low[i] = mean_mcd(low.mel_cepstrum, truth_rows, first, end);
  }
  std::cout << "MCD 400 Hz vs 120 Hz: cheaptrick " << to_low[0] << " dB, mcep " << to_low[1]
            << " dB; vs the filter at 400 Hz: " << to_truth_high[0] << ", " << to_truth_high[1]
            << "; at 120 Hz: " << to_truth_low[0] << ", " << to_truth_low[1] << "\n";
  // Measured: 4.9 against 21.9 dB to the 120 Hz analysis, 4.5 against 23.4 dB to the filter
  // (at 120 Hz itself 2.9 and 4.0 dB): the fixed window's fit follows the 400 Hz harmonics.
  EXPECT_LT(to_low[0], 6.5);
  EXPECT_GT(to_low[1], 15);
  EXPECT_LT(to_truth_high[0], 6);
  EXPECT_GT(to_truth_high[1], 15);
  EXPECT_LT(to_truth_low[0], 4);
  EXPECT_LT(to_truth_low[1], 5.5);
}

TEST(AudioFeatures, Errors) {
  const std::vector<float> x = noise(1000, 4);
  AudioFeatureOptions o = small_options();
  o.frame_period = 0.00501;  // 80.16 samples
  EXPECT_THROW(analyse_audio(x, kRate, o), Error);
  o = small_options();
  EXPECT_THROW(analyse_audio(x, 22050, o), Error);      // 5 ms is 110.25 samples
  EXPECT_EQ(analyse_audio(x, 48000, o).f0.size(), 5u);  // 240 samples (to rounding)
  EXPECT_THROW(analyse_audio({}, kRate, o), Error);
  EXPECT_THROW(analyse_audio(x, 500, o), Error);
  std::vector<float> bad = x;
  bad[500] = std::nanf("");
  EXPECT_THROW(analyse_audio(bad, kRate, o), Error);
  o.order = -1;
  EXPECT_THROW(analyse_audio(x, kRate, o), Error);
  o = small_options();
  o.window_length = 1e-5;
  EXPECT_THROW(analyse_audio(x, kRate, o), Error);
  o = small_options();
  o.alpha = 1.5;
  EXPECT_THROW(analyse_audio(x, kRate, o), Error);
  o = small_options();
  o.frame_period = std::nan("");
  EXPECT_THROW(analyse_audio(x, kRate, o), Error);

  AudioFeatures f;
  f.mel_cepstrum = Eigen::MatrixXd::Zero(3, 2);
  f.f0 = {0, 100};
  EXPECT_THROW(audio_observations(f), Error);
  f.f0 = {0, -1, 100};
  EXPECT_THROW(audio_observations(f), Error);
  f.f0 = {0, 1, 100};
  f.mel_cepstrum(1, 1) = std::nan("");
  EXPECT_THROW(audio_observations(f), Error);
  EXPECT_THROW(audio_layout(-1), Error);
}

}  // namespace
}  // namespace lasyn
