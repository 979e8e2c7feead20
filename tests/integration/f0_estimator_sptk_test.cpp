// F0Estimator against SPTK 3's two pitch trackers (`pitch -a 0`, RAPT, and `pitch -a 1`,
// SWIPE') on speech that is not ours: espeak-ng sentences, from a low male voice up to a
// high female one in the F0 range of laughter, resampled to 16 kHz by sox.
//
// The references are not ground truth, and they disagree with each other: RAPT misses whole
// voiced stretches of the high female voice that SWIPE' and we find (smooth F0 near 300 Hz),
// and with a 70-600 Hz range both halve F0 on parts of it. So SPTK gets what an HTS recipe
// gives it, a per-speaker F0 range, and SWIPE' a voicing threshold of 0.2 instead of 0.3
// (at 0.3 it drops long stretches of the low male voice that RAPT tracks smoothly); ours runs
// with its defaults, 70-600 Hz, for every voice. The assertions then read:
//  - gross pitch errors (> 20 %) under 5 % of the frames voiced in both, against each;
//  - voicing agreement over 90 % against each reference, or, where the two references agree
//    with each other less than that, within 2 points of their mutual agreement (ours may not
//    agree with RAPT worse than SWIPE' does);
//  - on the frames where RAPT and SWIPE' agree (both unvoiced, or both voiced within 20 %),
//    voicing agreement over 95 % and gross errors under 2 %;
//  - on the other frames voiced in both, the fine error against each reference and their
//    consensus: RMS under 50 cents and a mean signed error within 9 cents, the limits of
//    pitch_score.hpp, taken from what a listener hears (a steady 15 % bias, 242 cents, fails).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "core/files.hpp"
#include "formats/audio_file.hpp"
#include "synth/f0_estimator.hpp"
#include "tests/support/command.hpp"
#include "tests/support/float32_file.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/pitch_score.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {

using testing_support::missing_programs;
using testing_support::oracle_missing;
using testing_support::PitchScore;
using testing_support::read_float32_as_double;
using testing_support::run_checked;
using testing_support::ScratchDir;

namespace fs = std::filesystem;

// SPTK's RAPT starts each analysis window on its frame's sample, so its frame i describes the
// signal about one frame later than ours (measured on chirps: centred at 80 i + 75..95 samples
// over 150-500 Hz). Its SWIPE' frames are centred like ours (80 i +- 2 samples). Offsets in
// frames: ours[i] is compared with theirs[i - offset].
constexpr int kRaptOffset = 1;
constexpr int kSwipeOffset = 0;

struct Utterance {
  std::string name;
  std::string voice;       // espeak-ng options
  std::string sptk_range;  // pitch -L/-H for this speaker
  std::string text;
};

const std::vector<Utterance> kUtterances = {
    {"male", "-v en", "-L 60 -H 240",
     "The quick brown fox jumps over the lazy dog, and then it laughs out loud."},
    {"male_high", "-v en -p 99", "-L 80 -H 300",
     "Nobody expected the joke to be that funny, but everyone in the room was laughing."},
    {"female", "-v en+f3", "-L 100 -H 400",
     "She said hello, waved at the camera, and asked whether the recording had started."},
    {"female_high", "-v en+f3 -p 99", "-L 200 -H 600",
     "Oh really? That is wonderful news! Ha ha, I can hardly believe it happened today."},
};

bool gross_error(double a, double b) { return std::abs(a / b - 1) > 0.2; }

// theirs[i - offset], or nothing outside their track.
const double* frame_at(const std::vector<double>& theirs, std::size_t i, int offset) {
  const auto j = static_cast<std::ptrdiff_t>(i) - offset;
  if (j < 0 || j >= static_cast<std::ptrdiff_t>(theirs.size())) return nullptr;
  return &theirs[static_cast<std::size_t>(j)];
}

// ours[i] against theirs[i - offset], over the frames both have.
PitchScore compare(const std::vector<double>& ours, const std::vector<double>& theirs, int offset) {
  PitchScore a;
  for (std::size_t i = 0; i < ours.size(); ++i) {
    if (const double* reference = frame_at(theirs, i, offset)) a.count(ours[i], *reference);
  }
  return a;
}

struct Tracks {
  std::vector<double> ours, rapt, swipe;
  double seconds = 0;
  double analysis_seconds = 0;
};

// Ours against the frames where RAPT and SWIPE' agree, taking their mean F0 there.
PitchScore compare_consensus(const Tracks& t) {
  PitchScore a;
  for (std::size_t i = 0; i < t.ours.size(); ++i) {
    const double* r = frame_at(t.rapt, i, kRaptOffset);
    const double* s = frame_at(t.swipe, i, kSwipeOffset);
    if (r == nullptr || s == nullptr || (*r > 0) != (*s > 0)) continue;
    if (*r > 0 && gross_error(*r, *s)) continue;
    a.count(t.ours[i], (*r + *s) / 2);
  }
  return a;
}

class F0AgainstSptk : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { scratch_ = std::make_unique<ScratchDir>("f0_sptk"); }
  static void TearDownTestSuite() { scratch_.reset(); }

  void SetUp() override {
    if (oracle_missing(missing_programs({"sptk", "espeak-ng", "sox"}))) return;
  }

  static Tracks analyse(const Utterance& u) {
    const std::string base = (scratch_->path() / u.name).string();
    run_checked("espeak-ng " + u.voice + " -w '" + base + "_22k.wav' '" + u.text + "'");
    // -D: no dither, so the file and every figure below are reproducible.
    run_checked("sox -D '" + base + "_22k.wav' -r 16000 -b 16 -e signed-integer -c 1 '" + base +
                ".wav'");
    run_checked("sox '" + base + ".wav' -t raw '" + base + ".raw'");
    Tracks t;
    run_checked("sptk x2x +sf '" + base + ".raw' | sptk pitch -a 0 -s 16 -p 80 " + u.sptk_range +
                " -o 1 > '" + base + ".rapt'");
    run_checked("sptk x2x +sf '" + base + ".raw' | sptk pitch -a 1 -t 0.2 -s 16 -p 80 " +
                u.sptk_range + " -o 1 > '" + base + ".swipe'");
    t.rapt = read_float32_as_double(base + ".rapt");
    t.swipe = read_float32_as_double(base + ".swipe");
    const Audio audio = read_audio(base + ".wav", 16000.0);
    const F0Estimator estimator(16000, {});
    const auto start = std::chrono::steady_clock::now();
    t.ours = estimator.Run(audio.samples);
    t.analysis_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    t.seconds = audio.duration();
    return t;
  }

  static inline std::unique_ptr<ScratchDir> scratch_;
};

void report(const std::string& what, const PitchScore& a) {
  std::cout << what << ": voicing agreement " << 100 * a.voicing_agreement() << " %, GPE "
            << 100 * a.gross_error_rate() << " % of " << a.both_voiced << " frames voiced in both ("
            << a.frames << " frames); fine error " << a.rms_cents() << " cents RMS, "
            << a.mean_absolute_cents() << " mean absolute, " << a.mean_cents() << " bias\n";
}

// At least 90 %, or no more than 2 points below how well the references agree with each
// other.
double voicing_bar(const PitchScore& yardstick) {
  return std::min(0.9, yardstick.voicing_agreement() - 0.02);
}

TEST_F(F0AgainstSptk, AgreesWithRaptAndSwipe) {
  PitchScore rapt_total, swipe_total, yardstick_total, consensus_total;
  double seconds = 0, analysis = 0;
  for (const Utterance& u : kUtterances) {
    const Tracks t = analyse(u);
    // Same frame count as SPTK: ceil(samples / 80).
    EXPECT_EQ(t.ours.size(), t.rapt.size()) << u.name;
    EXPECT_EQ(t.ours.size(), t.swipe.size()) << u.name;
    const PitchScore rapt = compare(t.ours, t.rapt, kRaptOffset);
    const PitchScore swipe = compare(t.ours, t.swipe, kSwipeOffset);
    const PitchScore yardstick = compare(t.swipe, t.rapt, kRaptOffset - kSwipeOffset);
    const PitchScore consensus = compare_consensus(t);
    report(u.name + " vs RAPT", rapt);
    report(u.name + " vs SWIPE'", swipe);
    report(u.name + " RAPT vs SWIPE' (yardstick)", yardstick);
    report(u.name + " vs consensus", consensus);
    EXPECT_LT(rapt.gross_error_rate(), 0.05) << u.name;
    EXPECT_LT(swipe.gross_error_rate(), 0.05) << u.name;
    EXPECT_GT(rapt.voicing_agreement(), voicing_bar(yardstick)) << u.name;
    EXPECT_GT(swipe.voicing_agreement(), voicing_bar(yardstick)) << u.name;
    EXPECT_GT(consensus.voicing_agreement(), 0.95) << u.name;
    EXPECT_LT(consensus.gross_error_rate(), 0.02) << u.name;
    EXPECT_GT(consensus.both_voiced, consensus.frames / 3) << u.name;
    for (const auto& [reference, score] :
         {std::pair{"RAPT", &rapt}, {"SWIPE'", &swipe}, {"consensus", &consensus}}) {
      EXPECT_LT(score->rms_cents(), testing_support::kFineRmsLimitCents)
          << u.name << " " << reference;
      EXPECT_LT(std::abs(score->mean_cents()), testing_support::kBiasLimitCents)
          << u.name << " " << reference;
    }
    rapt_total.add(rapt);
    swipe_total.add(swipe);
    yardstick_total.add(yardstick);
    consensus_total.add(consensus);
    seconds += t.seconds;
    analysis += t.analysis_seconds;
  }
  report("all vs RAPT", rapt_total);
  report("all vs SWIPE'", swipe_total);
  report("all RAPT vs SWIPE' (yardstick)", yardstick_total);
  report("all vs consensus", consensus_total);
  std::cout << "speed: " << seconds / analysis << " x real time (" << seconds << " s of audio)\n";
}

// The frame alignment stated above is the one that fits best: shifting SPTK's track by a
// frame either way makes its F0 differ more from ours where both are voiced.
TEST_F(F0AgainstSptk, FrameAlignmentFitsBest) {
  const Tracks t = analyse(kUtterances.back());
  for (const auto& [name, theirs, offset] :
       {std::tuple{"RAPT", &t.rapt, kRaptOffset}, std::tuple{"SWIPE'", &t.swipe, kSwipeOffset}}) {
    const double aligned = compare(t.ours, *theirs, offset).mean_absolute_cents();
    for (int other : {offset - 1, offset + 1}) {
      const double shifted = compare(t.ours, *theirs, other).mean_absolute_cents();
      std::cout << name << " mean absolute fine error (cents) at offset " << offset << ": "
                << aligned << ", at " << other << ": " << shifted << "\n";
      EXPECT_LT(aligned, shifted) << name << " offset " << other;
    }
  }
}

}  // namespace
}  // namespace lasyn
