// The generated corpus's pitch against its F0 ground truth (truth/f0): the truth must be what
// SPTK 3's RAPT and SWIPE' find in its audio, and what lasyn's own estimator finds there (the
// one `lasyn corpus stats` scores against the truth), gross errors, voicing and fine error.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/files.hpp"
#include "core/text_lines.hpp"
#include "corpus/demo/demo_corpus.hpp"
#include "formats/audio_file.hpp"
#include "synth/f0_estimator.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/pitch_score.hpp"
#include "tests/support/scratch_dir.hpp"
#include "tests/support/sptk_pitch.hpp"

namespace lasyn {
namespace {

using namespace testing_support;

std::vector<double> read_truth(const fs::path& path) {
  std::vector<double> values;
  const std::string text = read_file(path);
  TextLines lines(text, path.string());
  while (const auto line = lines.next()) {
    if (!line->empty()) values.push_back(*parse_finite_double(*line));
  }
  return values;
}

TEST(DemoCorpusF0, TheTruthIsWhatRaptAndSwipeFind) {
  if (oracle_missing(missing_programs({"sptk"}))) return;
  ScratchDir dir("corpus_sptk");
  const CorpusManifest manifest = write_demo_corpus(dir.path(), {.utterances = 12, .seed = 4});
  PitchScore rapt, swipe;
  for (const CorpusUtterance& u : manifest.utterances) {
    const Audio audio = read_audio(dir / u.wav);
    const std::vector<double> truth = read_truth(dir / ("truth/f0/" + u.name + ".f0"));
    rapt.add(sptk_pitch(audio.samples, audio.sample_rate, SptkPitch::Rapt, dir / "scratch"), truth);
    swipe.add(sptk_pitch(audio.samples, audio.sample_rate, SptkPitch::Swipe, dir / "scratch"),
              truth);
  }
  for (const auto& [name, score] : {std::pair{"RAPT", rapt}, {"SWIPE'", swipe}}) {
    std::printf(
        "%-7s gross pitch errors %.2f%% of %zu frames voiced in both; voicing agreement %.1f%%; "
        "fine error %.1f cents RMS, %.1f mean absolute, %+.1f bias\n",
        name, 100 * score.gross_error_rate(), score.both_voiced, 100 * score.voicing_agreement(),
        score.rms_cents(), score.mean_absolute_cents(), score.mean_cents());
    EXPECT_GT(score.both_voiced, 1000u) << name;
    EXPECT_LT(score.gross_error_rate(), 0.05) << name;
    EXPECT_GT(score.voicing_agreement(), 0.90) << name;
    EXPECT_LT(score.rms_cents(), kFineRmsLimitCents) << name;
    EXPECT_LT(std::abs(score.mean_cents()), kBiasLimitCents) << name;
  }
}

// As corpus stats measure it: F0Estimator with its defaults on every utterance. The fine-error
// limits are pitch_score.hpp's; the gross-error and voicing bars are corpus stats' own.
TEST(DemoCorpusF0, TheEstimatorFindsTheTruth) {
  ScratchDir dir("corpus_f0_estimator");
  const CorpusManifest manifest = write_demo_corpus(dir.path(), {.utterances = 12, .seed = 4});
  PitchScore score;
  for (const CorpusUtterance& u : manifest.utterances) {
    const Audio audio = read_audio(dir / u.wav);
    const F0Estimator estimator(audio.sample_rate, F0Options{});
    score.add(estimator.Run(audio.samples), read_truth(dir / ("truth/f0/" + u.name + ".f0")));
  }
  std::printf(
      "F0Estimator: gross pitch errors %.2f%% of %zu frames voiced in both; voicing agreement "
      "%.1f%%; fine error %.1f cents RMS, %.1f mean absolute, %+.1f bias\n",
      100 * score.gross_error_rate(), score.both_voiced, 100 * score.voicing_agreement(),
      score.rms_cents(), score.mean_absolute_cents(), score.mean_cents());
  EXPECT_GT(score.both_voiced, 1000u);
  EXPECT_LT(score.gross_error_rate(), 0.05);
  EXPECT_GT(score.voicing_agreement(), 0.90);
  EXPECT_LT(score.rms_cents(), kFineRmsLimitCents);
  EXPECT_LT(std::abs(score.mean_cents()), kBiasLimitCents);
}

}  // namespace
}  // namespace lasyn
