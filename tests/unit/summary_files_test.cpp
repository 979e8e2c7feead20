// The JSON summaries the stages write and the run report reads back (formats/*_file.hpp,
// formats/stimulus_manifest.hpp): what `lasyn run` wrote reads back and writes the same bytes
// again, values a careless reader would lose (NaN, empty lists, absent optional parts) survive,
// and a broken field is an error naming the file and the field.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include "core/files.hpp"
#include "formats/corpus_stats_file.hpp"
#include "formats/run_timings_file.hpp"
#include "formats/stimulus_manifest.hpp"
#include "formats/visual_summary_file.hpp"
#include "formats/voice_summary_file.hpp"
#include "tests/unit/error_text.hpp"

namespace lasyn {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Files `lasyn run --quick` wrote, kept as the fuzz targets' seeds.
std::string seed(const std::string& target, const std::string& file) {
  return read_file(fs::path(LASYN_SOURCE_DIR) / "tests" / "fuzz" / "seeds" / target / file);
}

// The first field `key` of a JSON text given `value` instead (up to the next comma).
void set_field(std::string& json, const std::string& key, const std::string& value) {
  const std::size_t at = json.find("\"" + key + "\": ") + key.size() + 4;
  json.replace(at, json.find(',', at) - at, value);
}

TEST(SummaryFiles, WhatARunWroteReadsBackToTheSameBytes) {
  const std::string stats = seed("corpus_stats_file_fuzz", "corpus-stats.json");
  EXPECT_EQ(corpus_stats_json(parse_corpus_stats(stats, "s.json")).dump(2) + "\n", stats);
  const std::string visual = seed("visual_summary_file_fuzz", "summary.json");
  EXPECT_EQ(visual_summary_json(parse_visual_summary(visual, "v.json")).dump(2) + "\n", visual);
  for (const char* file : {"visual.json", "audio.json"}) {
    const std::string voice = seed("voice_summary_file_fuzz", file);
    EXPECT_EQ(voice_summary_json(parse_voice_summary(voice, file)).dump(2) + "\n", voice) << file;
  }
  const std::string timings = seed("run_timings_file_fuzz", "timings.json");
  EXPECT_EQ(run_timings_json(parse_run_timings(timings, "t.json")).dump(2) + "\n", timings);
  const std::string manifest = seed("stimulus_manifest_fuzz", "manifest.json");
  EXPECT_EQ(stimulus_manifest_json(parse_stimulus_manifest(manifest, "m.json")), manifest);
}

TEST(SummaryFiles, TheReadValuesAreTheWrittenOnes) {
  const CorpusStatsSummary s =
      parse_corpus_stats(seed("corpus_stats_file_fuzz", "corpus-stats.json"), "s.json");
  EXPECT_EQ(s.utterances, 8u);
  ASSERT_TRUE(s.visual_classes);
  ASSERT_TRUE(s.f0_against_truth);
  EXPECT_GT(s.f0.median, 150);
  EXPECT_EQ(s.phones.count("sil"), 1u);
  const StimulusManifest m =
      parse_stimulus_manifest(seed("stimulus_manifest_fuzz", "manifest.json"), "m.json");
  ASSERT_EQ(m.conditions.size(), 4u);
  EXPECT_TRUE(m.conditions[3].synthesized_motion && m.conditions[3].synthesized_audio);
  EXPECT_FALSE(m.conditions[1].synthesized_motion);
  EXPECT_EQ(m.videos.size(), 4 * m.eligible);
  EXPECT_EQ(m.eligible + m.left_out.size(), m.utterances);
}

TEST(SummaryFiles, NaNAndAbsentPartsSurvive) {
  VisualPrepareSummary v;
  v.corpus = "c";
  v.components = 2;
  v.rmse_cm = {kNaN, 0.5};
  v.gmm_mean_log_likelihood = kNaN;
  const VisualPrepareSummary back = parse_visual_summary(visual_summary_json(v).dump(), "v");
  EXPECT_TRUE(std::isnan(back.rmse_cm[0]));
  EXPECT_EQ(back.rmse_cm[1], 0.5);
  EXPECT_TRUE(std::isnan(back.gmm_mean_log_likelihood));
  EXPECT_FALSE(back.truth);
  EXPECT_TRUE(back.left_out_of_training.empty());

  VoiceTrainingSummary voice;  // no units and no stages: the writer leaves both lists out
  voice.tree_leaves["FACE"] = {1, 2, 3, 4, 5};
  voice.duration_tree_leaves = 7;
  const nlohmann::json written = voice_summary_json(voice);
  EXPECT_FALSE(written.contains("units"));
  const VoiceTrainingSummary again = parse_voice_summary(written.dump(), "voice");
  EXPECT_EQ(again.tree_leaves, voice.tree_leaves);
  EXPECT_EQ(again.duration_tree_leaves, 7u);
  EXPECT_FALSE(again.eigenresidual);

  CorpusStatsSummary stats;
  stats.corpus = "c";
  stats.f0_against_truth = CorpusStatsSummary::F0AgainstTruth{10, 4, kNaN, 0.5};
  const CorpusStatsSummary read = parse_corpus_stats(corpus_stats_json(stats).dump(), "s");
  ASSERT_TRUE(read.f0_against_truth);
  EXPECT_TRUE(std::isnan(read.f0_against_truth->gross_error_rate));
  EXPECT_FALSE(read.visual_classes);

  RunTimings timings{"0.1.0", "c", 3, false, "", {{"corpus", kNaN, true}}};
  const RunTimings t = parse_run_timings(run_timings_json(timings).dump(), "t");
  EXPECT_TRUE(std::isnan(t.stages[0].seconds));
  EXPECT_TRUE(t.stages[0].skipped);
}

TEST(SummaryFiles, ABrokenFieldNamesTheFileAndTheField) {
  EXPECT_EQ(error_of([] { parse_run_timings(R"({"lasyn_version": "1"})", "t.json"); }),
            "t.json: /corpus: is missing");
  EXPECT_EQ(error_of([] {
              parse_run_timings(
                  R"({"lasyn_version": "1", "corpus": "", "utterances": -2, "quick": false,
                      "stages": []})",
                  "t.json");
            }),
            "t.json: /utterances: must be a whole number, 0 or more");
  std::string visual = seed("visual_summary_file_fuzz", "summary.json");
  set_field(visual, "converged", "3");
  EXPECT_EQ(error_of([&] { parse_visual_summary(visual, "v.json"); }),
            "v.json: /gmm/converged: must be true or false");
  std::string manifest = seed("stimulus_manifest_fuzz", "manifest.json");
  set_field(manifest, "videos", "1");
  EXPECT_THAT(error_of([&] { parse_stimulus_manifest(manifest, "m.json"); }),
              HasSubstr("m.json: /videos: says 1 videos, the list holds"));
  EXPECT_THAT(error_of([] { read_voice_summary("/nonexistent/summary.json"); }),
              HasSubstr("/nonexistent/summary.json"));
}

}  // namespace
}  // namespace lasyn
