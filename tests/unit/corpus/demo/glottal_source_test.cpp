#include "corpus/demo/glottal_source.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "tests/support/audio_probes.hpp"

namespace lasyn {
namespace {

// Cycle start times (seconds, interpolated between samples from the phase) of a source run for
// `seconds` at fundamental f0(t).
template <typename F0>
std::vector<double> cycle_starts(GlottalSource& source, double rate, double seconds, F0 f0,
                                 Rng& rng, std::vector<double>* voice = nullptr) {
  std::vector<double> starts;
  double previous = source.phase();
  for (std::size_t n = 0; n < static_cast<std::size_t>(seconds * rate); ++n) {
    const GlottalSample s = source.next(f0(static_cast<double>(n) / rate), rng);
    if (voice) voice->push_back(s.voice);
    if (source.phase() < previous) {
      const double fraction = (1 - previous) / (1 - previous + source.phase());
      starts.push_back((static_cast<double>(n) - 1 + fraction) / rate);
    }
    previous = source.phase();
  }
  return starts;
}

// Over a glide from 450 to 250 Hz the pulses number the integral of f0, to within a cycle:
// jitter perturbs periods, not the mean rate.
TEST(GlottalSource, PulseRateIsExactlyTheMeanF0) {
  for (double rate : {16000.0, 44100.0}) {
    GlottalSource source(rate);
    Rng rng(5);
    const auto f0 = [](double t) { return 450 * std::pow(250.0 / 450, t / 2); };
    cycle_starts(source, rate, 2.0, f0, rng);
    const double expected = (450 - 250) * 2 / std::log(450.0 / 250);  // integral of f0 over 2 s
    EXPECT_NEAR(static_cast<double>(source.cycles()), expected, 1.5) << rate;
  }
}

// Jitter: mean |T[k+1] - T[k]| / mean T, measured on the cycle boundaries at a high rate.
TEST(GlottalSource, JitterIsAboutOnePercent) {
  GlottalSource source(192000);
  Rng rng(6);
  const std::vector<double> starts = cycle_starts(
      source, 192000, 2.0, [](double) { return 200.0; }, rng);
  double differences = 0, periods = 0;
  for (std::size_t k = 2; k < starts.size(); ++k) {
    differences += std::abs((starts[k] - starts[k - 1]) - (starts[k - 1] - starts[k - 2]));
    periods += starts[k] - starts[k - 1];
  }
  const double jitter = differences / periods;
  EXPECT_GT(jitter, 0.008);
  EXPECT_LT(jitter, 0.02);
  EXPECT_NEAR(periods / static_cast<double>(starts.size() - 2), 1 / 200.0, 2e-5);
}

// Shimmer: mean |20 log10(A[k+1] / A[k])| of the closure peaks (each cycle's most negative
// sample), at a high rate so that sampling does not disturb the peaks.
TEST(GlottalSource, ShimmerIsUnderOneDecibel) {
  GlottalSource source(192000);
  Rng rng(7);
  std::vector<double> voice;
  const std::vector<double> starts = cycle_starts(
      source, 192000, 2.0, [](double) { return 200.0; }, rng, &voice);
  std::vector<double> peaks;
  for (std::size_t k = 1; k < starts.size(); ++k) {
    const auto from = static_cast<std::size_t>(starts[k - 1] * 192000) + 1;
    const auto to = static_cast<std::size_t>(starts[k] * 192000);
    double peak = 0;
    for (std::size_t n = from; n < to; ++n) peak = std::min(peak, voice[n]);
    peaks.push_back(-peak);
  }
  double sum = 0;
  for (std::size_t k = 1; k < peaks.size(); ++k)
    sum += std::abs(20 * std::log10(peaks[k] / peaks[k - 1]));
  const double shimmer = sum / static_cast<double>(peaks.size() - 1);
  EXPECT_GT(shimmer, 0.4);
  EXPECT_LT(shimmer, 1.0);
}

// The glottis is open for the open quotient of each cycle: the flow derivative is silent for
// the rest (up to the tilt filter's short decay).
TEST(GlottalSource, OpenPhaseIsBreathyLong) {
  GlottalOptions settings;
  settings.jitter = 0;
  settings.shimmer_db = 0;
  GlottalSource source(192000, settings);
  Rng rng(8);
  std::vector<double> voice;
  for (int n = 0; n < 192000 / 5; ++n) voice.push_back(source.next(150, rng).voice);
  double peak = 0;
  for (double v : voice) peak = std::max(peak, std::abs(v));
  std::size_t active = 0;
  for (double v : voice) active += std::abs(v) > 0.01 * peak;
  EXPECT_NEAR(static_cast<double>(active) / voice.size(), settings.open_quotient, 0.04);
  EXPECT_GT(settings.open_quotient, 0.65);  // modal speech is 0.5-0.6
}

// pulse_harmonic agrees with the DFT of the generated pulses, and a longer open phase gives the
// larger H1-H2 of breathy voice.
TEST(GlottalSource, HarmonicsMatchTheirSeries) {
  GlottalOptions settings;
  settings.jitter = 0;
  settings.shimmer_db = 0;
  for (double rate : {16000.0, 48000.0}) {
    GlottalSource source(rate, settings);
    Rng rng(9);
    std::vector<float> voice;
    for (int n = 0; n < static_cast<int>(rate); ++n)
      voice.push_back(static_cast<float>(source.next(200, rng).voice));
    const auto steady = testing_support::seconds(voice, rate, 0.1, 0.9);
    for (int k = 1; k <= 12; ++k) {
      const double measured = 2 * testing_support::dft_magnitude(steady, 200.0 * k, rate);
      EXPECT_NEAR(testing_support::db(measured / pulse_harmonic(settings, k, 200)), 0, 0.5)
          << "harmonic " << k << " at " << rate;
    }
  }
  GlottalOptions modal = settings;
  modal.open_quotient = 0.5;
  const auto h1_h2 = [](const GlottalOptions& s) {
    return testing_support::db(pulse_harmonic(s, 1, 200) / pulse_harmonic(s, 2, 200));
  };
  EXPECT_GT(h1_h2(settings), h1_h2(modal) + 3);
}

// Aspiration has unit RMS at 16 kHz (the same power per hertz elsewhere) and is strongest while
// the glottis is open.
TEST(GlottalSource, AspirationFollowsTheCycle) {
  for (double rate : {16000.0, 48000.0}) {
    GlottalSource source(rate);
    Rng rng(10);
    double open = 0, closed = 0, all = 0;
    int open_count = 0, closed_count = 0;
    const int n = static_cast<int>(2 * rate);
    for (int i = 0; i < n; ++i) {
      const double a = source.next(200, rng).aspiration;
      all += a * a;
      const bool is_open = source.phase() < GlottalOptions{}.open_quotient;
      (is_open ? open : closed) += a * a;
      ++(is_open ? open_count : closed_count);
    }
    EXPECT_NEAR(std::sqrt(all / n), std::sqrt(rate / 16000), 0.05 * std::sqrt(rate / 16000));
    EXPECT_GT(open / open_count, 3 * closed / closed_count);
  }
}

}  // namespace
}  // namespace lasyn
