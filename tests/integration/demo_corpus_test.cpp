// The demo corpus generator end to end: bytes, layout, consistency between audio, motion and
// transcriptions, and the published statistics of AV-LASYN at full size.
#include "corpus/demo/demo_corpus.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "core/error.hpp"
#include "corpus/stats/corpus_stats.hpp"
#include "face/face_bvh.hpp"
#include "formats/audio_file.hpp"
#include "formats/htk_label.hpp"
#include "test_support.hpp"

namespace lasyn {
namespace {

using testing_support::TempDir;
using testing_support::tree_contents;

TEST(DemoCorpus, SameSeedSameBytesWhateverTheThreadCount) {
  TempDir one("corpus_t1"), two("corpus_t2"), other("corpus_seed");
  write_demo_corpus(one.path(), {.utterances = 8, .seed = 5, .threads = 1});
  write_demo_corpus(two.path(), {.utterances = 8, .seed = 5, .threads = 2});
  write_demo_corpus(other.path(), {.utterances = 8, .seed = 6, .threads = 2});
  const auto a = tree_contents(one.path()), b = tree_contents(two.path()),
             c = tree_contents(other.path());
  ASSERT_GE(a.size(), 8u * 5);  // bvh, wav, lab, truth/visual, truth/f0 per utterance at least
  EXPECT_TRUE(a == b) << "thread count changed the output";
  EXPECT_NE(a.at("wav/laugh_001.wav"), c.at("wav/laugh_001.wav"));
  EXPECT_NE(a.at("bvh/laugh_001.bvh"), c.at("bvh/laugh_001.bvh"));
}

TEST(DemoCorpus, AudioMotionAndTranscriptionsAgree) {
  TempDir dir("corpus_consistency");
  const CorpusManifest manifest = write_demo_corpus(dir.path(), {.utterances = 10, .seed = 2});
  ASSERT_EQ(manifest.utterances.size(), 10u);
  const CorpusManifest reread = read_corpus_manifest(dir.path());
  EXPECT_EQ(reread.markers.size(), 33u);
  for (const CorpusUtterance& u : reread.utterances) {
    SCOPED_TRACE(u.name);
    const Audio audio = read_audio(dir / u.wav, 16000);
    const FaceMotion motion = read_face_motion(dir / u.bvh);
    const std::vector<Label> phones = read_labels(dir / u.lab);
    const std::vector<Label> visual = read_labels(dir / ("truth/visual/" + u.name + ".lab"));
    const std::int64_t duration = phones.back().end;
    // Synchronous by construction: the same duration to the sample and to the frame.
    EXPECT_EQ(static_cast<std::int64_t>(audio.samples.size()) * kHtkUnitsPerSecond / 16000,
              duration);
    EXPECT_EQ(static_cast<std::int64_t>(motion.frames()) * kHtkUnitsPerSecond / 100, duration);
    EXPECT_EQ(visual.back().end, duration);
    EXPECT_EQ(phones.front().start, 0);
    for (std::size_t i = 1; i < phones.size(); ++i) EXPECT_EQ(phones[i].start, phones[i - 1].end);
    for (const Label& v : visual) {
      EXPECT_EQ(v.start % 100000, 0) << "visual boundaries fall on 10 ms frames";
      EXPECT_TRUE(v.name == "N" || v.name == "B" || v.name == "L");
    }
    const std::string f0 = read_file(dir / ("truth/f0/" + u.name + ".f0"));
    EXPECT_EQ(static_cast<std::int64_t>(std::count(f0.begin(), f0.end(), '\n')), duration / 50000);
    // The audio is silent (room noise only) outside the labelled sound.
    double peak_in_silence = 0;
    for (const Label& p : phones) {
      if (p.name != "sil") continue;
      const auto begin = static_cast<std::size_t>(p.start * 16000 / kHtkUnitsPerSecond);
      const auto end = static_cast<std::size_t>(p.end * 16000 / kHtkUnitsPerSecond);
      for (std::size_t s = begin + 160; s + 160 < end; ++s) {  // 10 ms clear of each boundary
        peak_in_silence =
            std::max(peak_in_silence, static_cast<double>(std::abs(audio.samples[s])));
      }
    }
    EXPECT_LT(peak_in_silence, 0.01);
  }
}

TEST(DemoCorpus, OtherSampleRates) {
  TempDir dir("corpus_44k");
  write_demo_corpus(dir.path(), {.utterances = 2, .seed = 3, .audio_rate = 44100});
  const CorpusManifest m = read_corpus_manifest(dir.path());
  EXPECT_EQ(m.audio_rate, 44100);
  const Audio audio = read_audio(dir / m.utterances[0].wav, 44100);
  const FaceMotion motion = read_face_motion(dir / m.utterances[0].bvh);
  EXPECT_EQ(audio.samples.size(), motion.frames() * 441);
  EXPECT_THROW(write_demo_corpus(dir.path(), {.utterances = 2, .audio_rate = 12345}), Error);
  EXPECT_THROW(write_demo_corpus(dir.path(), {.utterances = 0}), Error);
}

// At its default size the corpus has AV-LASYN's published make-up: 251 laughs, 48 min of
// visual and 13 min of audible laughter, 46 without sound, 15 more with fewer than three
// visual classes.
TEST(DemoCorpus, FullSizeMatchesThePublishedStatistics) {
  TempDir dir("corpus_full");
  write_demo_corpus(dir.path(), {});
  const nlohmann::json s = corpus_stats_json(
      summarize_corpus_stats(compute_corpus_stats(WorkLayout::of_work(dir.path(), {}), {})));
  EXPECT_EQ(s["utterances"], 251);
  EXPECT_EQ(s["silent_utterances"], 46);
  EXPECT_EQ(s["visual_classes"]["fewer_than_three_classes"], 61);
  EXPECT_NEAR(s["visual_seconds"]["total"].get<double>() / 60, 48, 2.0);
  EXPECT_NEAR(s["audible_seconds"]["total"].get<double>() / 60, 13, 1.0);
  EXPECT_EQ(s["duration_mismatches"], 0);
  const double rate = s["syllable_rate"]["median"];
  EXPECT_GT(rate, 4.0);
  EXPECT_LT(rate, 6.0);
  const double inhale = s["inhalation_seconds"]["median"];
  EXPECT_GT(inhale, 0.2);
  EXPECT_LT(inhale, 0.6);
  // Male laughter F0, as estimated from the audio, not as planned.
  const double f0 = s["f0"]["median"];
  EXPECT_GT(f0, 200);
  EXPECT_LT(f0, 500);
  EXPECT_LT(s["f0_against_truth"]["gross_error_rate"].get<double>(), 0.05);
  EXPECT_GT(s["f0_against_truth"]["voicing_agreement"].get<double>(), 0.90);
  // The mouth is closed in N and B and open in L.
  const auto gap = [&](const char* c) {
    return s["visual_classes"]["lip_gap_cm"][c]["median"].get<double>();
  };
  EXPECT_LT(std::abs(gap("B") - gap("N")), 0.3);
  EXPECT_GT(gap("L") - gap("B"), 0.7);
}

}  // namespace
}  // namespace lasyn
