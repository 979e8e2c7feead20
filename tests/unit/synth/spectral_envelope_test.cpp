// The pitch-adaptive envelope against signals whose envelope is known: harmonic sums shaped by
// an all-pole vocal tract (the steady state of a pulse train through it) and white noise; its
// mel-cepstrum against plain mcep of 25 ms Blackman frames; and the power-spectrum entry of
// MelCepstrumAnalyzer against its frame entry.
#include "synth/spectral_envelope.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <iostream>
#include <numbers>
#include <vector>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "synth/mel_cepstrum.hpp"

namespace lasyn {
namespace {

using cd = std::complex<double>;
constexpr double kPi = std::numbers::pi;
constexpr double kRate = 16000;
constexpr double kDb = 10 / std::numbers::ln10;  // dB per neper of power

struct Formant {
  double frequency, bandwidth;
};
// An open /a/ with laughter's wide bandwidths.
const std::vector<Formant> kVowel = {{700, 130}, {1220, 150}, {2600, 200}, {3500, 250}};

// H(f) = prod (1 - 2 r cos theta + r^2) / (1 - 2 r cos theta z^-1 + r^2 z^-2), unit gain at 0 Hz.
cd vocal_tract(double f) {
  const cd z1 = std::polar(1.0, -2 * kPi * f / kRate);
  cd h = 1;
  for (const Formant& formant : kVowel) {
    const double r = std::exp(-kPi * formant.bandwidth / kRate);
    const double c = 2 * r * std::cos(2 * kPi * formant.frequency / kRate);
    h *= (1 - c + r * r) / (1.0 - c * z1 + r * r * z1 * z1);
  }
  return h;
}

// Unit pulses every T0 = fs / f0 samples through the vocal tract, in the steady state (each
// harmonic of amplitude 2 / T0 times H), scaled by sqrt(T0) so that the envelope the header
// promises, |H|^2 / T0 times T0, is |H(f)|^2 whatever the F0.
std::vector<double> voiced_vowel(double f0, std::size_t length) {
  const double period = kRate / f0;
  std::vector<double> x(length, 0.0);
  for (int h = 1; h * f0 < kRate / 2 - 1; ++h) {
    const cd gain = vocal_tract(h * f0) * (2 / std::sqrt(period));
    for (std::size_t n = 0; n < length; ++n)
      x[n] += std::abs(gain) *
              std::cos(2 * kPi * h * f0 * static_cast<double>(n) / kRate + std::arg(gain));
  }
  return x;
}

double level_db_at(const std::vector<double>& envelope, double f) {
  const double bin = f * static_cast<double>(2 * (envelope.size() - 1)) / kRate;
  const auto k = static_cast<std::size_t>(bin);
  const double t = bin - static_cast<double>(k);
  return kDb * ((1 - t) * std::log(envelope[k]) + t * std::log(envelope[k + 1]));
}

// RMS over the harmonics up to 7 kHz of the envelope's level minus 10 log10 |H|^2, dB.
double harmonic_rms_error_db(const std::vector<double>& envelope, double f0) {
  double sum = 0;
  int count = 0;
  for (int h = 1; h * f0 <= 7000; ++h) {
    const double truth = kDb * std::log(std::norm(vocal_tract(h * f0)));
    sum += std::pow(level_db_at(envelope, h * f0) - truth, 2);
    ++count;
  }
  return std::sqrt(sum / count);
}

MelCepstrumOptions mcep_options(int fft_length) {
  MelCepstrumOptions o;
  o.alpha = 0.42;
  o.fft_length = fft_length;
  return o;
}

// Mel-cepstral distortion without c~(0), dB: (10 / ln 10) sqrt(2 sum (a(m) - b(m))^2).
double distortion_db(const std::vector<double>& a, const std::vector<double>& b) {
  double sum = 0;
  for (std::size_t m = 1; m < a.size(); ++m) sum += (a[m] - b[m]) * (a[m] - b[m]);
  return kDb * std::sqrt(2 * sum);
}

// The mel-cepstrum of 25 ms Blackman frames centred on `centre`, as analyse_audio computes it.
std::vector<double> blackman_mcep(const std::vector<double>& x, std::size_t centre) {
  const std::vector<double> window = sptk_window(400);
  std::vector<double> frame(400);
  for (std::size_t i = 0; i < 400; ++i) frame[i] = x[centre - 200 + i] * window[i];
  return mel_cepstrum(frame, mcep_options(512));
}

// The same mel-cepstral analysis of the exact |H|^2 on the DFT grid: what any envelope
// estimate aims at.
std::vector<double> true_mcep(int fft_length) {
  std::vector<double> power(static_cast<std::size_t>(fft_length / 2 + 1));
  for (std::size_t k = 0; k < power.size(); ++k)
    power[k] = std::norm(vocal_tract(static_cast<double>(k) * kRate / fft_length));
  return MelCepstrumAnalyzer(mcep_options(fft_length)).analyse_power_spectrum(power).coefficients;
}

TEST(SpectralEnvelope, ChoosesTheFftLengthForThreePeriodsOfMinF0) {
  EXPECT_EQ(SpectralEnvelopeAnalyzer({}).fft_length(), 1024u);  // 687 samples at 16 kHz
  EXPECT_EQ(SpectralEnvelopeAnalyzer({.sample_rate = 22050}).fft_length(), 1024u);  // 947
  EXPECT_EQ(SpectralEnvelopeAnalyzer({.sample_rate = 48000}).fft_length(), 4096u);  // 2059
  EXPECT_EQ(SpectralEnvelopeAnalyzer({.min_f0 = 100}).fft_length(), 512u);          // 481
  EXPECT_EQ(SpectralEnvelopeAnalyzer({}).analyse(std::vector<double>(10, 1.0), 5, 0).size(), 513u);
}

// Between the harmonics the envelope is unknown, and a formant peak falling there is flattened,
// so the mel-cepstrum, which describes the whole spectrum, drifts from the truth as F0 rises
// while the envelope at the harmonics stays within a dB. The limits say so: at the harmonics,
// where the truth is known, the goal, 1 dB RMS at every F0; for the mel-cepstrum and its c~(0),
// the analysis the envelope replaces as the baseline it must beat, mcep of a 25 ms Blackman frame
// of the same signal. Measured, envelope (Blackman): at 120 Hz 0.19 dB at the harmonics, 0.24 dB
// distortion (2.58), c0 off by 0.010 (0.090); at 250 Hz 0.37 dB, 1.68 dB (13.5), 0.056 (0.58);
// at 400 Hz 0.68 dB, 4.14 dB (24.1), 0.162 (1.90).
constexpr double kHarmonicRmsLimitDb = 1.0;

TEST(SpectralEnvelope, FollowsTheVocalTractAtTheHarmonicsWhateverTheF0) {
  SpectralEnvelopeAnalyzer analyzer({});
  MelCepstrumAnalyzer mcep(mcep_options(1024));
  const std::vector<double> truth = true_mcep(1024);
  for (const double f0 : {120.0, 250.0, 400.0}) {
    const std::vector<double> x = voiced_vowel(f0, 2400);
    double worst = 0;
    // Frames at several phases of the period.
    for (std::size_t centre : {1000u, 1013u, 1029u, 1100u, 1177u}) {
      const std::vector<double> envelope = analyzer.analyse(x, centre, f0);
      worst = std::max(worst, harmonic_rms_error_db(envelope, f0));
    }
    const std::vector<double> c =
        mcep.analyse_power_spectrum(analyzer.analyse(x, 1000, f0)).coefficients;
    const std::vector<double> baseline = blackman_mcep(x, 1000);
    std::cout << "F0 " << f0 << " Hz: worst RMS error at the harmonics " << worst
              << " dB; mel-cepstral distortion from the true envelope's " << distortion_db(c, truth)
              << " dB (Blackman " << distortion_db(baseline, truth) << "), c0 " << c[0]
              << " (Blackman " << baseline[0] << ") vs " << truth[0] << "\n";
    EXPECT_LT(worst, kHarmonicRmsLimitDb) << f0;
    EXPECT_LT(distortion_db(c, truth), distortion_db(baseline, truth)) << f0;
    EXPECT_LT(std::abs(c[0] - truth[0]), std::abs(baseline[0] - truth[0])) << f0;
  }
}

TEST(SpectralEnvelope, ItsMelCepstrumVariesFarLessWithF0ThanBlackmanFrames) {
  SpectralEnvelopeAnalyzer analyzer({});
  MelCepstrumAnalyzer mcep(mcep_options(1024));
  const std::vector<double> low = voiced_vowel(120, 2400), high = voiced_vowel(400, 2400);
  const double envelope_distance =
      distortion_db(mcep.analyse_power_spectrum(analyzer.analyse(low, 1000, 120)).coefficients,
                    mcep.analyse_power_spectrum(analyzer.analyse(high, 1000, 400)).coefficients);
  const double blackman_distance =
      distortion_db(blackman_mcep(low, 1000), blackman_mcep(high, 1000));
  const std::vector<double> truth = true_mcep(1024);
  std::cout << "mel-cepstral distortion between F0 120 and 400 Hz: envelope " << envelope_distance
            << " dB, 25 ms Blackman frames " << blackman_distance
            << " dB; Blackman at 400 Hz from the truth "
            << distortion_db(blackman_mcep(high, 1000), truth) << " dB\n";
  // "Far less": under a quarter of the Blackman frames' variation, the baseline measured here
  // (4.03 against 23.5 dB).
  EXPECT_LT(envelope_distance, 0.25 * blackman_distance);
}

// The envelope's log sits below the variance (a log taken after little averaging), but its
// linear average does not, and mcep of the envelope, which keeps the arithmetic mean, gives
// the c~(0) that mcep of Blackman frames gives.
TEST(SpectralEnvelope, WhiteNoiseSitsNearItsVariance) {
  constexpr double kSd = 0.05;
  Rng rng(7);
  std::vector<double> x(16000);
  for (double& v : x) v = rng.normal(0, kSd);
  SpectralEnvelopeAnalyzer analyzer({});
  MelCepstrumAnalyzer mcep(mcep_options(1024));
  for (double f0 : {0.0, 200.0}) {
    std::vector<double> mean(513, 0.0);
    double c0_envelope = 0, c0_blackman = 0, log_level = 0;
    int frames = 0;
    for (std::size_t centre = 400; centre + 400 <= x.size(); centre += 160, ++frames) {
      const std::vector<double> envelope = analyzer.analyse(x, centre, f0);
      for (std::size_t k = 0; k < mean.size(); ++k) {
        mean[k] += envelope[k];
        log_level += kDb * std::log(envelope[k] / (kSd * kSd));
      }
      c0_envelope += mcep.analyse_power_spectrum(envelope).coefficients[0];
      c0_blackman += blackman_mcep(x, centre)[0];
    }
    double low = 1e9, high = -1e9;
    for (double m : mean) {
      const double db = kDb * std::log(m / frames / (kSd * kSd));
      low = std::min(low, db);
      high = std::max(high, db);
    }
    log_level /= frames * 513.0;
    c0_envelope /= frames;
    c0_blackman /= frames;
    std::cout << "white noise, F0 " << f0 << ": mean log level " << log_level
              << " dB re variance; frame-averaged bins " << low << " .. " << high
              << " dB; mean c0 envelope " << c0_envelope << ", Blackman " << c0_blackman << "\n";
    EXPECT_GT(log_level, -2.2) << f0;
    EXPECT_LT(log_level, -1.0) << f0;
    EXPECT_GT(low, -1.8) << f0;
    EXPECT_LT(high, 1.2) << f0;
    EXPECT_NEAR(c0_envelope, c0_blackman, 0.08) << f0;
  }
}

TEST(SpectralEnvelope, SilenceIsFlatAtTheSmallValue) {
  const std::vector<double> envelope =
      SpectralEnvelopeAnalyzer({}).analyse(std::vector<double>(2000, 0.0), 1000, 300);
  for (double v : envelope) EXPECT_NEAR(v, 1e-12, 1e-20);
}

TEST(SpectralEnvelope, FramesTheSignalAsSptkDoesAndIgnoresTheThreadCount) {
  Rng rng(3);
  std::vector<double> x = voiced_vowel(180, 1001);
  for (double& v : x) v += rng.normal(0, 0.01);
  std::vector<double> f0(13, 0.0);  // ceil(1001 / 80)
  for (std::size_t i = 3; i < 10; ++i) f0[i] = 170 + 5 * static_cast<double>(i);
  const auto one = spectral_envelopes(x, f0, 80, {}, 1);
  const auto three = spectral_envelopes(x, f0, 80, {}, 3);
  ASSERT_EQ(one.size(), 13u);
  EXPECT_EQ(one, three);
  SpectralEnvelopeAnalyzer analyzer({});
  for (std::size_t i = 0; i < one.size(); ++i)
    EXPECT_EQ(one[i], analyzer.analyse(x, i * 80, f0[i]));
  // Zeros beyond the ends: frame 0 is the frame of a signal padded with zeros in front.
  std::vector<double> padded(2100, 0.0);
  std::copy(x.begin(), x.end(), padded.begin() + 1000);
  const std::vector<double> shifted = analyzer.analyse(padded, 1000, 0);
  for (std::size_t k = 0; k < shifted.size(); ++k)
    EXPECT_NEAR(one[0][k], shifted[k], 1e-12 * shifted[k]);
}

TEST(SpectralEnvelope, RejectsBadInput) {
  const std::vector<double> x(1000, 0.1);
  SpectralEnvelopeAnalyzer analyzer({});
  EXPECT_THROW(analyzer.analyse(x, 500, -1), Error);
  EXPECT_THROW(analyzer.analyse(x, 500, NAN), Error);
  EXPECT_THROW(analyzer.analyse(x, 500, INFINITY), Error);
  EXPECT_THROW(analyzer.analyse(x, 500, 50), Error);    // below min_f0: window beyond the FFT
  EXPECT_THROW(analyzer.analyse(x, 500, 4001), Error);  // above fs / 4
  EXPECT_THROW(analyzer.analyse({}, 0, 100), Error);
  EXPECT_THROW(analyzer.analyse(x, 1000, 100), Error);
  std::vector<double> bad = x;
  bad[510] = NAN;
  EXPECT_THROW(analyzer.analyse(bad, 500, 100), Error);
  EXPECT_NO_THROW(analyzer.analyse(bad, 100, 300));  // the NaN is outside this window
  EXPECT_THROW(SpectralEnvelopeAnalyzer({.fft_length = 512}), Error);  // 687-sample window
  EXPECT_THROW(SpectralEnvelopeAnalyzer({.fft_length = 1000}), Error);
  EXPECT_THROW(SpectralEnvelopeAnalyzer({.sample_rate = 500}), Error);
  EXPECT_THROW(SpectralEnvelopeAnalyzer({.min_f0 = 0}), Error);
  EXPECT_THROW(SpectralEnvelopeAnalyzer({.min_f0 = 1e-3}), Error);  // window beyond 2^20
  EXPECT_THROW(SpectralEnvelopeAnalyzer({.unvoiced_f0 = 60}), Error);
  EXPECT_THROW(SpectralEnvelopeAnalyzer({.small_value = 0}), Error);
  EXPECT_THROW(spectral_envelopes({}, {}, 80, {}), Error);
  EXPECT_THROW(spectral_envelopes(x, std::vector<double>(12, 0.0), 80, {}), Error);  // 13 frames
  EXPECT_THROW(spectral_envelopes(x, std::vector<double>(13, 0.0), 0, {}), Error);
}

TEST(MelCepstrumOfPowerSpectrum, EqualsTheFrameAnalysisOfTheSamePeriodogram) {
  Rng rng(11);
  const std::vector<double> window = sptk_window(400);
  const std::vector<double> vowel = voiced_vowel(230, 400);
  std::vector<double> frame(400);
  for (std::size_t i = 0; i < 400; ++i) frame[i] = (vowel[i] + rng.normal(0, 0.02)) * window[i];
  // Periodogram by a naive DFT, so it does not share the analyser's FFT.
  std::vector<double> power(257);
  for (std::size_t k = 0; k < power.size(); ++k) {
    cd sum = 0;
    for (std::size_t n = 0; n < frame.size(); ++n)
      sum += frame[n] * std::polar(1.0, -2 * kPi * static_cast<double>(k * n) / 512);
    power[k] = std::norm(sum);
  }
  MelCepstrumAnalyzer analyzer(mcep_options(512));
  const MelCepstrumResult a = analyzer.analyse(frame), b = analyzer.analyse_power_spectrum(power);
  EXPECT_EQ(a.iterations, b.iterations);
  for (std::size_t m = 0; m < a.coefficients.size(); ++m)
    EXPECT_NEAR(a.coefficients[m], b.coefficients[m], 1e-9) << m;
  // fft_length 0 takes it from the bin count.
  EXPECT_EQ(MelCepstrumAnalyzer(mcep_options(0)).analyse_power_spectrum(power).coefficients,
            b.coefficients);
}

TEST(MelCepstrumOfPowerSpectrum, RejectsSpectraThatDoNotFit) {
  MelCepstrumAnalyzer analyzer(mcep_options(512));
  EXPECT_THROW(analyzer.analyse_power_spectrum(std::vector<double>(513, 1.0)), Error);
  EXPECT_THROW(
      MelCepstrumAnalyzer(mcep_options(0)).analyse_power_spectrum(std::vector<double>(200, 1.0)),
      Error);
  EXPECT_THROW(
      MelCepstrumAnalyzer(mcep_options(0)).analyse_power_spectrum(std::vector<double>(33, 1.0)),
      Error);  // 34 >= 32
  EXPECT_THROW(analyzer.analyse_power_spectrum({}), Error);
  std::vector<double> power(257, 1.0);
  power[9] = -1;
  EXPECT_THROW(analyzer.analyse_power_spectrum(power), Error);
  power[9] = NAN;
  EXPECT_THROW(analyzer.analyse_power_spectrum(power), Error);
  MelCepstrumOptions unfloored = mcep_options(512);
  unfloored.small_value = 0;
  power[9] = 0;
  EXPECT_THROW(MelCepstrumAnalyzer(unfloored).analyse_power_spectrum(power), Error);
}

}  // namespace
}  // namespace lasyn
