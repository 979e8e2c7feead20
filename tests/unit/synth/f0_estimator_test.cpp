#include "synth/f0_estimator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "synth/pitch_tracking_dp.hpp"

namespace lasyn {
namespace {

constexpr double kRate = 16000;
constexpr double kHop = 80;  // samples per 5 ms frame
constexpr double kPi = std::numbers::pi;

// A signal whose instantaneous F0 is f0(t), made of harmonics with amplitudes 1/k^tilt up to
// 0.45 of the sample rate (tilt 0: a band-limited impulse train).
std::vector<float> harmonic_signal(double seconds, const std::function<double(double)>& f0,
                                   double tilt, double amplitude = 0.5) {
  const auto n = static_cast<std::size_t>(seconds * kRate);
  std::vector<float> out(n);
  double phase = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double f = f0(static_cast<double>(i) / kRate);
    double value = 0;
    for (int k = 1; k * f < 0.45 * kRate; ++k) value += std::cos(k * phase) / std::pow(k, tilt);
    out[i] = static_cast<float>(value);
    phase += 2 * kPi * f / kRate;
  }
  double peak = 0;
  for (float x : out) peak = std::max(peak, std::abs(static_cast<double>(x)));
  for (float& x : out) x = static_cast<float>(x * amplitude / peak);
  return out;
}

// Two-pole resonator (a formant) with centre frequency and bandwidth in Hz, peak-normalised.
std::vector<float> resonate(std::vector<float> x, double centre, double bandwidth) {
  const double r = std::exp(-kPi * bandwidth / kRate);
  const double a1 = 2 * r * std::cos(2 * kPi * centre / kRate);
  const double a2 = -r * r;
  double y1 = 0, y2 = 0, peak = 0;
  for (float& sample : x) {
    const double y = sample + a1 * y1 + a2 * y2;
    y2 = y1;
    y1 = y;
    sample = static_cast<float>(y);
    peak = std::max(peak, std::abs(y));
  }
  for (float& sample : x) sample = static_cast<float>(sample * 0.5 / peak);
  return x;
}

std::vector<float> tone(double seconds, double f) {
  std::vector<float> out(static_cast<std::size_t>(seconds * kRate));
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i] = static_cast<float>(0.5 * std::sin(2 * kPi * f * static_cast<double>(i) / kRate));
  }
  return out;
}

std::vector<float> white_noise(std::size_t n, double sd, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<float> out(n);
  for (float& x : out) x = static_cast<float>(rng.normal(0, sd));
  return out;
}

std::vector<double> estimate(const std::vector<float>& x, F0Options options = {}) {
  return F0Estimator(kRate, options).Run(x);
}

// Fraction of frames in [first, last) voiced and within `tolerance` of expected(frame time).
double fraction_close(const std::vector<double>& f0, std::size_t first, std::size_t last,
                      const std::function<double(double)>& expected, double tolerance) {
  std::size_t good = 0;
  for (std::size_t i = first; i < last; ++i) {
    const double want = expected(static_cast<double>(i) * kHop / kRate);
    if (f0[i] > 0 && std::abs(f0[i] / want - 1) < tolerance) ++good;
  }
  return static_cast<double>(good) / static_cast<double>(last - first);
}

class SteadyF0 : public ::testing::TestWithParam<double> {};

TEST_P(SteadyF0, PureToneWithinOnePercent) {
  const double f = GetParam();
  const auto constant = [f](double) { return f; };
  const std::vector<double> f0 = estimate(tone(1.0, f));
  ASSERT_EQ(f0.size(), 200u);
  // Away from the edges, where the windows reach past the signal, every frame is right.
  EXPECT_EQ(fraction_close(f0, 4, 196, constant, 0.01), 1.0);
}

TEST_P(SteadyF0, GlottalPulseTrainWithinOnePercent) {
  const double f = GetParam();
  const auto constant = [f](double) { return f; };
  // A band-limited impulse train through two formants, the resonances sharper than the
  // pulse spacing so that the formant periods also correlate.
  const std::vector<float> x =
      resonate(resonate(harmonic_signal(1.0, constant, 0), 700, 80), 1200, 100);
  const std::vector<double> f0 = estimate(x);
  EXPECT_EQ(fraction_close(f0, 4, 196, constant, 0.01), 1.0);
}

INSTANTIATE_TEST_SUITE_P(F0Estimator, SteadyF0, ::testing::Values(100.0, 220.0, 440.0));

TEST(F0Estimator, TracksFastChirp) {
  // 200 -> 450 Hz in 150 ms, as at the start of a laugh pulse, between 50 ms silences.
  const auto chirp_f0 = [](double t) { return 200 + 250 * std::clamp(t - 0.05, 0.0, 0.15) / 0.15; };
  std::vector<float> x = harmonic_signal(0.25, chirp_f0, 1);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double t = static_cast<double>(i) / kRate;
    if (t < 0.05 || t >= 0.2) x[i] = 0;
  }
  const std::vector<double> f0 = estimate(x);
  // Frames 12..38 are centred 10 ms or more inside the chirp.
  EXPECT_GE(fraction_close(f0, 12, 39, chirp_f0, 0.02), 0.95);
  for (std::size_t i = 0; i < 8; ++i) EXPECT_EQ(f0[i], 0) << "frame " << i;
  for (std::size_t i = 43; i < f0.size(); ++i) EXPECT_EQ(f0[i], 0) << "frame " << i;
}

TEST(F0Estimator, WhiteNoiseIsUnvoiced) {
  const std::vector<double> f0 = estimate(white_noise(5 * 16000, 0.1, 7));
  std::size_t voiced = 0;
  for (double f : f0) voiced += f > 0;
  EXPECT_LT(static_cast<double>(voiced), 0.05 * static_cast<double>(f0.size()));
}

TEST(F0Estimator, SilenceIsUnvoiced) {
  const std::vector<double> f0 = estimate(std::vector<float>(12345, 0.0f));
  ASSERT_EQ(f0.size(), 155u);  // ceil(12345 / 80)
  for (double f : f0) EXPECT_EQ(f, 0);
}

// A laugh caricature: voiced pulses of 100 ms at 300-450 Hz, F0 falling a little within each,
// separated by 80 ms of breath noise a third of their level.
TEST(F0Estimator, LaughCaricature) {
  Rng rng(2024);
  std::vector<float> x;
  std::vector<double> truth;  // per sample, 0 in noise
  for (int pulse = 0; pulse < 12; ++pulse) {
    const double start = rng.uniform(300, 450);
    const auto falling = [start](double t) { return start * (1 - 0.8 * t); };
    std::vector<float> vowel = resonate(harmonic_signal(0.1, falling, 0), 800, 120);
    for (std::size_t i = 0; i < vowel.size(); ++i) {
      x.push_back(vowel[i]);
      truth.push_back(falling(static_cast<double>(i) / kRate));
    }
    for (float n : white_noise(1280, 0.04, static_cast<std::uint64_t>(pulse))) {
      x.push_back(n);
      truth.push_back(0);
    }
  }
  const std::vector<double> f0 = estimate(x);
  ASSERT_EQ(f0.size(), (x.size() + 79) / 80);
  std::size_t agree = 0, both = 0, gross = 0;
  for (std::size_t i = 0; i < f0.size(); ++i) {
    const double want = truth[i * 80];
    agree += (want > 0) == (f0[i] > 0);
    if (want > 0 && f0[i] > 0) {
      ++both;
      gross += std::abs(f0[i] / want - 1) > 0.2;
    }
  }
  EXPECT_GT(static_cast<double>(agree), 0.9 * static_cast<double>(f0.size()));
  EXPECT_LT(static_cast<double>(gross), 0.05 * static_cast<double>(both));
  EXPECT_GT(both, f0.size() / 2);
}

// Glottal pulses (single-sample impulses at the given times) through one formant.
std::vector<float> pulses(std::size_t n, const std::vector<std::pair<double, double>>& times_gains,
                          double formant) {
  std::vector<float> x(n, 0.0f);
  for (const auto& [time, gain] : times_gains) {
    const auto i = static_cast<std::size_t>(std::llround(time * kRate));
    if (i < n) x[i] = static_cast<float>(gain);
  }
  return resonate(std::move(x), formant, 150);
}

// Fast, high laughter: 70 ms nuclei at 400-550 Hz, each after 60 ms of /h/ (noise through
// the vowel's formant, swelling towards the vowel). The nuclei must be found and the
// aspiration before them must stay unvoiced.
TEST(F0Estimator, ShortNucleiAfterBreathyOnsets) {
  Rng rng(77);
  std::vector<float> x;
  std::vector<double> truth;  // per sample, 0 outside nuclei
  std::vector<std::size_t> starts;
  for (int syllable = 0; syllable < 24; ++syllable) {
    const double formant = rng.uniform(700, 1000);
    std::vector<float> h = resonate(white_noise(960, 1, 10 + syllable), formant, 300);
    for (std::size_t i = 0; i < h.size(); ++i) {
      x.push_back(h[i] * 0.3f * static_cast<float>(i) / static_cast<float>(h.size()));
      truth.push_back(0);
    }
    const double f = rng.uniform(400, 550);
    starts.push_back(x.size());
    std::vector<std::pair<double, double>> times;
    for (double t = 0; t < 0.07; t += 1 / f) times.emplace_back(t, 1.0);
    for (float v : pulses(1120, times, formant)) {
      x.push_back(v);
      truth.push_back(f);
    }
  }
  const std::vector<double> f0 = estimate(x);
  std::size_t nucleus_frames = 0, found = 0, breath_frames = 0, breath_voiced = 0;
  for (std::size_t i = 0; i < f0.size(); ++i) {
    const std::size_t sample = i * 80;
    const double want = truth[sample];
    if (want > 0) {
      ++nucleus_frames;
      found += f0[i] > 0 && std::abs(f0[i] / want - 1) < 0.02;
      continue;
    }
    // Aspiration at least 10 ms before the next nucleus and after the previous one.
    const bool near_nucleus = std::any_of(starts.begin(), starts.end(), [&](std::size_t start) {
      return sample + 160 > start && sample < start + 1120 + 160;
    });
    if (near_nucleus) continue;
    ++breath_frames;
    breath_voiced += f0[i] > 0;
  }
  EXPECT_GT(static_cast<double>(found), 0.9 * static_cast<double>(nucleus_frames));
  EXPECT_LT(static_cast<double>(breath_voiced), 0.05 * static_cast<double>(breath_frames));
  EXPECT_GT(breath_frames, 200u);
}

// Laughter's irregular phonation: alternate pulses 30 % weaker (shimmer) and 1 % jitter make
// the two-period lag correlate better than the single period; the F0 must still not halve.
TEST(F0Estimator, ShimmerDoesNotHalveF0) {
  Rng rng(5);
  std::vector<std::pair<double, double>> times;
  int k = 0;
  for (double t = 0; t < 0.5; t += (1 + 0.01 * rng.normal()) / 350, ++k) {
    times.emplace_back(t, k % 2 ? 0.7 : 1.0);
  }
  const std::vector<double> f0 = estimate(pulses(8000, times, 700));
  for (std::size_t i = 4; i < 96; ++i) {
    EXPECT_NEAR(f0[i], 350, 350 * 0.05) << "frame " << i;
  }
}

TEST(F0Estimator, FrameCountIsCeilOfSamplesOverHop) {
  F0Estimator at16k(kRate, {});
  EXPECT_EQ(at16k.Run(std::vector<float>{}).size(), 0u);
  EXPECT_EQ(at16k.Run(std::vector<float>(1)).size(), 1u);
  EXPECT_EQ(at16k.Run(std::vector<float>(80)).size(), 1u);
  EXPECT_EQ(at16k.Run(std::vector<float>(81)).size(), 2u);
  // 44.1 kHz: a hop of 220.5 samples.
  F0Estimator at44k(44100, {});
  EXPECT_EQ(at44k.Run(std::vector<float>(441)).size(), 2u);
  EXPECT_EQ(at44k.Run(std::vector<float>(442)).size(), 3u);
}

TEST(F0Estimator, OtherRatesAgree) {
  // The same 300 Hz glottal train at 44.1 kHz (hop 220.5 samples) and 8 kHz.
  for (double rate : {8000.0, 44100.0}) {
    const auto n = static_cast<std::size_t>(rate);
    std::vector<float> x(n);
    double phase = 0;
    for (std::size_t i = 0; i < n; ++i) {
      double value = 0;
      for (int k = 1; k * 300 < 0.45 * rate; ++k) value += std::cos(k * phase) / k;
      x[i] = static_cast<float>(0.1 * value);
      phase += 2 * kPi * 300 / rate;
    }
    const std::vector<double> f0 = F0Estimator(rate, {}).Run(x);
    ASSERT_EQ(f0.size(), 200u) << rate;
    for (std::size_t i = 4; i < 196; ++i) EXPECT_NEAR(f0[i], 300, 3) << rate << " frame " << i;
  }
}

TEST(F0Estimator, IsDeterministic) {
  const std::vector<float> x = white_noise(16000, 0.2, 3);
  EXPECT_EQ(estimate(x), estimate(x));
}

TEST(F0Estimator, RejectsInvalidSettings) {
  const auto make = [](double rate, F0Options options) { F0Estimator estimator(rate, options); };
  EXPECT_THROW(make(0, {}), Error);
  EXPECT_THROW(make(-16000, {}), Error);
  EXPECT_THROW(make(NAN, {}), Error);
  EXPECT_THROW(make(INFINITY, {}), Error);
  EXPECT_THROW(make(16000, {.min_f0 = 300, .max_f0 = 300}), Error);
  EXPECT_THROW(make(16000, {.min_f0 = 400, .max_f0 = 300}), Error);
  EXPECT_THROW(make(16000, {.min_f0 = 10}), Error);
  EXPECT_THROW(make(16000, {.min_f0 = NAN}), Error);
  EXPECT_THROW(make(16000, {.max_f0 = NAN}), Error);
  EXPECT_THROW(make(16000, {.max_f0 = 4001}), Error);  // above Nyquist / 2
  EXPECT_THROW(make(2000, {}), Error);                 // 600 Hz above 500
  EXPECT_THROW(make(16000, {.frame_period = 0}), Error);
  EXPECT_THROW(make(16000, {.frame_period = 1e-5}), Error);  // under one sample
  EXPECT_THROW(make(16000, {.frame_period = INFINITY}), Error);
  EXPECT_THROW(make(16000, {.voicing_threshold = 0}), Error);
  EXPECT_THROW(make(16000, {.voicing_threshold = 1}), Error);
  EXPECT_THROW(make(16000, {.voicing_threshold = NAN}), Error);
  EXPECT_NO_THROW(make(16000, {.max_f0 = 4000}));
  EXPECT_NO_THROW(make(16000, {.frame_period = 1 / 16000.0}));
}

TEST(F0Estimator, RejectsNonFiniteSamples) {
  std::vector<float> x(1000, 0.1f);
  x[500] = NAN;
  try {
    estimate(x);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "F0Estimator: sample 500 is not finite");
  }
}

// The tracker alone: frame 1's best local candidate is an octave up, but continuity wins.
TEST(PitchTracking, PrefersContinuityOverOneFrameOctaveJump) {
  PitchLattice lattice;
  const PitchCandidate steady{200, 0.1};
  for (int i = 0; i < 5; ++i) {
    if (i == 2) {
      const PitchCandidate octave[] = {{400, 0.05}, {200, 0.3}};
      lattice.add_frame(octave, 1.0, 0.5, 0.5);
    } else {
      lattice.add_frame({&steady, 1}, 1.0, 0.5, 0.5);
    }
  }
  EXPECT_EQ(track_pitch(lattice, {0.5, 1.5}), std::vector<double>(5, 200));
  // Without a jump cost the locally best candidate is taken.
  EXPECT_EQ(track_pitch(lattice, {0, 0}), (std::vector<double>{200, 200, 400, 200, 200}));
}

TEST(PitchTracking, SwitchCostSuppressesOneFrameVoicing) {
  PitchLattice lattice;
  const PitchCandidate weak{300, 0.5};
  for (int i = 0; i < 5; ++i) {
    // Frame 2 alone favours voicing by 0.1, less than switching on and off again.
    lattice.add_frame({&weak, 1}, i == 2 ? 0.6 : 0.0, 0.2, 0.2);
  }
  EXPECT_EQ(track_pitch(lattice, {}), std::vector<double>(5, 0));
}

TEST(PitchTracking, RejectsBadCandidates) {
  PitchLattice lattice;
  const PitchCandidate zero{0, 0.1};
  const PitchCandidate nan_cost{100, NAN};
  EXPECT_THROW(lattice.add_frame({&zero, 1}, 0, 0, 0), Error);
  EXPECT_THROW(lattice.add_frame({&nan_cost, 1}, 0, 0, 0), Error);
  EXPECT_THROW(lattice.add_frame({}, INFINITY, 0, 0), Error);
  EXPECT_EQ(track_pitch(lattice, {}).size(), 0u);
}

}  // namespace
}  // namespace lasyn
