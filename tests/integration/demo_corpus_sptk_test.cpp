// The generated corpus's pitch, as SPTK 3 hears it: its F0 ground truth (truth/f0) must be what
// RAPT and SWIPE' find in its audio.
#include <gtest/gtest.h>

#include <cstdio>

#include "core/files.hpp"
#include "core/text_lines.hpp"
#include "corpus/demo/demo_corpus.hpp"
#include "formats/audio_file.hpp"
#include "tests/support/scratch_dir.hpp"
#include "tests/support/pitch_score.hpp"
#include "tests/support/sptk_pitch.hpp"
#include "tests/support/oracles.hpp"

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

TEST(DemoCorpusSptk, F0TruthIsWhatRaptAndSwipeFind) {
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
        "%-7s gross pitch errors %.2f%% of %zu frames voiced in both; voicing agreement %.1f%%\n",
        name, 100 * score.gross_error_rate(), score.both_voiced, 100 * score.voicing_agreement());
    EXPECT_GT(score.both_voiced, 1000u) << name;
    EXPECT_LT(score.gross_error_rate(), 0.05) << name;
    EXPECT_GT(score.voicing_agreement(), 0.90) << name;
  }
}

}  // namespace
}  // namespace lasyn
