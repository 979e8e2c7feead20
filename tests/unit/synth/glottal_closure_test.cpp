// GCI detection on synthetic voiced speech whose closures are known: glottal pulses gliding and
// wobbling between 150 and 450 Hz, with shimmer, through a three-formant all-pole filter, plus
// aspiration and recording noise, with an unvoiced noise stretch between two voiced ones. The
// residual is the filter's exact inverse (FIR) applied to the noisy speech.
#include "synth/glottal_closure.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace lasyn {
namespace {

constexpr double kRate = 16000;
constexpr double kFramePeriod = 80;  // 5 ms

struct Voiced {
  double start, end;             // s
  double (*f0)(double seconds);  // Hz
};

double glide(double t) { return 150 + 300 * (t - 0.05) / 0.3; }  // 150 -> 450 Hz
double wobble(double t) { return 300 + 150 * std::sin(2 * std::numbers::pi * 6 * t); }  // 150-450

const Voiced kSegments[] = {{0.05, 0.35, glide}, {0.45, 0.80, wobble}};
constexpr double kDuration = 0.9;

struct Synthetic {
  std::vector<double> speech, residual, f0;
  std::vector<std::size_t> pulses;
};

// All-pole filter 1 / A(z), A the product of one resonator per formant.
std::vector<double> formant_polynomial() {
  std::vector<double> a = {1.0};
  for (auto [frequency, bandwidth] : {std::pair{500.0, 80.0}, {1500.0, 120.0}, {2500.0, 160.0}}) {
    const double r = std::exp(-std::numbers::pi * bandwidth / kRate);
    const double c = -2 * r * std::cos(2 * std::numbers::pi * frequency / kRate);
    std::vector<double> next(a.size() + 2, 0.0);
    for (std::size_t i = 0; i < a.size(); ++i) {
      next[i] += a[i];
      next[i + 1] += c * a[i];
      next[i + 2] += r * r * a[i];
    }
    a = next;
  }
  return a;
}

// One KLGLOTT88 cycle of the glottal flow derivative (flow x^2 (1 - x) over the open phase,
// which takes the cycle's last 60 %), closing at sample `closure` with a drop to -amplitude.
void add_cycle(std::vector<double>& excitation, std::size_t opening, std::size_t closure,
               double amplitude) {
  const double open = static_cast<double>(closure - opening);
  for (std::size_t n = opening + 1; n <= closure; ++n) {
    const double x = static_cast<double>(n - opening) / open;
    excitation[n] += amplitude * (2 * x - 3 * x * x);
  }
}

Synthetic make_signal(double polarity, std::uint64_t seed) {
  Rng rng(seed);
  const auto length = static_cast<std::size_t>(kDuration * kRate);
  Synthetic s;
  std::vector<double> excitation(length, 0.0);
  for (const Voiced& segment : kSegments) {
    for (double t = segment.start; t < segment.end; t += 1 / segment.f0(t)) {
      const auto closure = static_cast<std::size_t>(std::lround(t * kRate));
      const auto opening = closure - static_cast<std::size_t>(0.6 * kRate / segment.f0(t));
      s.pulses.push_back(closure);
      add_cycle(excitation, opening, closure, rng.uniform(0.7, 1.0));
    }
  }
  // Aspiration throughout, 26 dB under the pulses' peak (breath noise alone in the gap).
  for (double& v : excitation) v += 0.05 * rng.normal();
  const std::vector<double> a = formant_polynomial();
  s.speech.assign(length, 0.0);
  for (std::size_t n = 0; n < length; ++n) {
    double v = excitation[n];
    for (std::size_t i = 1; i < a.size() && i <= n; ++i) v -= a[i] * s.speech[n - i];
    s.speech[n] = v;
  }
  double power = 0;
  for (double v : s.speech) power += v * v / length;
  // Recording noise 80 dB under the speech: the inverse filter lifts it by some 26 dB, to about
  // a tenth of the pulses' peak.
  for (double& v : s.speech) v += 1e-4 * std::sqrt(power) * rng.normal();
  s.residual.assign(length, 0.0);
  for (std::size_t n = 0; n < length; ++n) {
    for (std::size_t i = 0; i < a.size() && i <= n; ++i) s.residual[n] += a[i] * s.speech[n - i];
  }
  for (double& v : s.speech) v *= polarity;
  for (double& v : s.residual) v *= polarity;
  const auto frames = static_cast<std::size_t>(std::ceil(length / kFramePeriod));
  s.f0.assign(frames, 0.0);
  for (std::size_t i = 0; i < frames; ++i) {
    const double t = i * kFramePeriod / kRate;
    for (const Voiced& segment : kSegments) {
      if (t >= segment.start && t <= segment.end) s.f0[i] = segment.f0(t);
    }
  }
  return s;
}

// Distance from n to the nearest element of the sorted `values`.
std::size_t nearest_distance(const std::vector<std::size_t>& values, std::size_t n) {
  auto it = std::lower_bound(values.begin(), values.end(), n);
  std::size_t best = std::numeric_limits<std::size_t>::max();
  if (it != values.end()) best = *it - n;
  if (it != values.begin()) best = std::min(best, n - *(it - 1));
  return best;
}

struct Score {
  double hit_rate, false_alarm_rate;
  std::size_t in_unvoiced;
};

Score score(const Synthetic& s, const std::vector<std::size_t>& detected) {
  constexpr std::size_t kTolerance = 8;  // 0.5 ms
  std::size_t hits = 0, false_alarms = 0, in_unvoiced = 0;
  for (std::size_t pulse : s.pulses) hits += nearest_distance(detected, pulse) <= kTolerance;
  for (std::size_t gci : detected) {
    false_alarms += nearest_distance(s.pulses, gci) > kTolerance;
    const auto frame = static_cast<std::size_t>(std::lround(gci / kFramePeriod));
    in_unvoiced += frame >= s.f0.size() || s.f0[frame] == 0;
  }
  return {static_cast<double>(hits) / s.pulses.size(),
          static_cast<double>(false_alarms) / detected.size(), in_unvoiced};
}

TEST(GlottalClosure, FindsKnownPulsesAcross150To450Hz) {
  const Synthetic s = make_signal(1, 7);
  const std::vector<std::size_t> detected =
      detect_glottal_closures(s.speech, s.residual, kRate, s.f0, kFramePeriod);
  ASSERT_TRUE(std::is_sorted(detected.begin(), detected.end()));
  const Score result = score(s, detected);
  RecordProperty("hit_rate", std::to_string(result.hit_rate));
  RecordProperty("false_alarm_rate", std::to_string(result.false_alarm_rate));
  EXPECT_GT(result.hit_rate, 0.95) << s.pulses.size() << " pulses";
  EXPECT_LT(result.false_alarm_rate, 0.03) << detected.size() << " detections";
  EXPECT_EQ(result.in_unvoiced, 0u);
}

TEST(GlottalClosure, InvertedRecordingGivesTheSameInstants) {
  const Synthetic s = make_signal(1, 7);
  const Synthetic inverted = make_signal(-1, 7);
  const auto upright = detect_glottal_closures(s.speech, s.residual, kRate, s.f0, kFramePeriod);
  EXPECT_EQ(
      detect_glottal_closures(inverted.speech, inverted.residual, kRate, inverted.f0, kFramePeriod),
      upright);
  // Forcing the wrong polarity finds the positive noise peaks instead, nowhere near the pulses.
  GciOptions wrong;
  wrong.polarity = ResidualPolarity::positive;
  const Score forced =
      score(s, detect_glottal_closures(s.speech, s.residual, kRate, s.f0, kFramePeriod, wrong));
  EXPECT_LT(forced.hit_rate, 0.5);
}

TEST(GlottalClosure, FloatSpeechAndFractionalFramePeriod) {
  const Synthetic s = make_signal(1, 11);
  const std::vector<float> speech(s.speech.begin(), s.speech.end());
  EXPECT_GT(
      score(s, detect_glottal_closures(speech, s.residual, kRate, s.f0, kFramePeriod)).hit_rate,
      0.95);
  // The same F0 on frames 79.5 samples apart still finds the pulses of the voiced frames.
  std::vector<double> f0;
  for (double t = 0; t * 79.5 < s.speech.size(); ++t) {
    f0.push_back(
        s.f0[std::min<std::size_t>(std::lround(t * 79.5 / kFramePeriod), s.f0.size() - 1)]);
  }
  EXPECT_GT(score(s, detect_glottal_closures(s.speech, s.residual, kRate, f0, 79.5)).hit_rate,
            0.95);
}

TEST(GlottalClosure, NothingWhenUnvoicedOrEmpty) {
  const Synthetic s = make_signal(1, 3);
  const std::vector<double> unvoiced(s.f0.size(), 0.0);
  EXPECT_TRUE(detect_glottal_closures(s.speech, s.residual, kRate, unvoiced, kFramePeriod).empty());
  EXPECT_TRUE(detect_glottal_closures(std::span<const double>(), std::span<const double>(), kRate,
                                      s.f0, kFramePeriod)
                  .empty());
}

TEST(GlottalClosure, RejectsBadInput) {
  Synthetic s = make_signal(1, 3);
  auto detect = [&](double rate, double period, const GciOptions& options = {}) {
    return detect_glottal_closures(s.speech, s.residual, rate, s.f0, period, options);
  };
  EXPECT_THROW(detect(500, kFramePeriod), Error);
  EXPECT_THROW(detect(kRate, 0.5), Error);
  GciOptions options;
  options.window_periods = 5;
  EXPECT_THROW(detect(kRate, kFramePeriod, options), Error);
  s.f0[40] = 10;  // below 20 Hz
  EXPECT_THROW(detect(kRate, kFramePeriod), Error);
  s.f0[40] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(detect(kRate, kFramePeriod), Error);
  s.f0[40] = 200;
  s.residual[100] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(detect(kRate, kFramePeriod), Error);
  s.residual[100] = 0;
  s.speech[100] = std::numeric_limits<double>::quiet_NaN();
  try {
    detect(kRate, kFramePeriod);
    FAIL() << "no error";
  } catch (const Error& error) {
    EXPECT_STREQ(error.what(), "GCI detection: speech sample 100 is not finite");
  }
}

}  // namespace
}  // namespace lasyn
