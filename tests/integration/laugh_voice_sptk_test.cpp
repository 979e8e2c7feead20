// SPTK 3's pitch trackers (RAPT and SWIPE') as an independent oracle of the acoustic
// generator's pitch: the demo corpus's F0 ground truth is plan.f0_at every 5 ms, so what SPTK
// hears in the synthesized laugh must agree with it.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/rng.hpp"
#include "corpus/demo/laugh_voice.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/pitch_score.hpp"
#include "tests/support/scratch_dir.hpp"
#include "tests/support/sptk_pitch.hpp"
#include "tests/unit/corpus/demo/laugh_voice_plans.hpp"

namespace lasyn {
namespace {
using testing_support::missing_programs;
using testing_support::oracle_missing;

using testing_support::PitchScore;
using testing_support::ScratchDir;
using testing_support::sptk_pitch;
using testing_support::SptkPitch;

constexpr double kRate = 16000;
constexpr int kShift = 80;  // samples: 5 ms, the corpus's F0 frame shift

// A sawtooth whose F0 glides exponentially from 100 to 400 Hz and back, 2 s each way.
double glide_f0(double t) { return 100 * std::pow(4.0, t < 2 ? t / 2 : (4 - t) / 2); }

std::vector<float> gliding_sawtooth() {
  std::vector<float> x(static_cast<std::size_t>(4 * kRate));
  double phase = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    phase += glide_f0(static_cast<double>(i) / kRate) / kRate;
    phase -= std::floor(phase);
    x[i] = static_cast<float>(0.5 * (phase - 0.5));
  }
  return x;
}

// The time shift, in quarter frames from -2 to +2 frames, that best aligns SPTK's track of the
// gliding sawtooth with its true F0.
double best_alignment(const std::vector<double>& f0) {
  double best = 0, best_error = INFINITY;
  for (int quarter = -8; quarter <= 8; ++quarter) {
    double error = 0;
    for (std::size_t i = 10; i + 10 < f0.size(); ++i) {
      if (f0[i] <= 0) continue;
      const double t = (static_cast<double>(i) + quarter / 4.0) * kShift / kRate;
      error += std::pow(std::log(f0[i] / glide_f0(t)), 2);
    }
    if (error < best_error) best_error = error, best = quarter / 4.0;
  }
  return best;
}

// sptk_pitch aligns both trackers' frames with lasyn's (frame i centred on sample i * shift):
// the best fit to the known glide must need no further shift.
TEST(LaughVoiceSptk, PitchFramesLieWhereTheComparisonAssumes) {
  if (oracle_missing(missing_programs({"sptk"}))) return;
  ScratchDir dir("voice_sptk_glide");
  const std::vector<float> x = gliding_sawtooth();
  for (SptkPitch algorithm : {SptkPitch::Rapt, SptkPitch::Swipe}) {
    const std::vector<double> f0 = sptk_pitch(x, kRate, algorithm, dir.path());
    ASSERT_EQ(f0.size(), x.size() / kShift);  // one frame per started shift
    EXPECT_NEAR(best_alignment(f0), 0.0, 0.5) << "algorithm " << static_cast<int>(algorithm);
  }
}

// Realistic laughs: bouts of 6-10 syllables at 4-6 per second, F0 decaying from about 450 to
// 250 Hz, a voiceless syllable, a nasal one, inhalations.
std::vector<LaughPlan> laughs() {
  return {
      testing::laugh_voice_plan("laugh_a", {{8, 5.0, Phone::A, 450, 250, 5, -1, 0.4}}),
      testing::laugh_voice_plan("laugh_ax_e", {{10, 6.0, Phone::Ax, 470, 260, 7, 3, 0.3},
                                               {6, 4.0, Phone::E, 400, 240, 4, -1, 0.5}}),
      testing::laugh_voice_plan("laugh_o_i", {{7, 4.5, Phone::O, 430, 250, 2, -1, 0.25},
                                              {9, 5.5, Phone::I, 440, 260, 6, 1, 0.6}}),
  };
}

TEST(LaughVoiceSptk, RaptAndSwipeHearThePlannedPitch) {
  if (oracle_missing(missing_programs({"sptk"}))) return;
  ScratchDir dir("voice_sptk_laughs");
  Rng rng(2024);
  for (const LaughPlan& plan : laughs()) {
    const std::vector<float> audio = synthesize_laugh_voice(plan, kRate, rng);
    std::vector<double> truth((audio.size() + kShift - 1) / kShift);
    for (std::size_t i = 0; i < truth.size(); ++i)
      truth[i] = plan.f0_at(static_cast<double>(i) * kShift / kRate);
    for (SptkPitch algorithm : {SptkPitch::Rapt, SptkPitch::Swipe}) {
      const char* name = algorithm == SptkPitch::Rapt ? "RAPT" : "SWIPE'";
      const std::vector<double> f0 = sptk_pitch(audio, kRate, algorithm, dir.path());
      ASSERT_EQ(f0.size(), truth.size()) << name;
      PitchScore score;
      score.add(f0, truth);
      std::printf(
          "%s %-7s: gross pitch errors %.2f%% of %zu frames voiced in both, voicing "
          "agreement %.1f%% of %zu frames; fine error %.1f cents RMS, %.1f mean absolute, "
          "%+.1f bias\n",
          plan.name.c_str(), name, 100 * score.gross_error_rate(), score.both_voiced,
          100 * score.voicing_agreement(), score.frames, score.rms_cents(),
          score.mean_absolute_cents(), score.mean_cents());
      EXPECT_GT(score.both_voiced, 100u) << plan.name << " " << name;
      EXPECT_LT(score.gross_error_rate(), 0.05) << plan.name << " " << name;
      EXPECT_GT(score.voicing_agreement(), 0.90) << plan.name << " " << name;
      EXPECT_LT(score.rms_cents(), testing_support::kFineRmsLimitCents) << plan.name << " " << name;
      EXPECT_LT(std::abs(score.mean_cents()), testing_support::kBiasLimitCents)
          << plan.name << " " << name;
    }
  }
}

}  // namespace
}  // namespace lasyn
