#pragma once

// corpus-stats.json: the statistics of a corpus (corpus/stats/corpus_stats.hpp) as `lasyn
// corpus stats --json` and `lasyn run` write them, and as the run report reads them back.
// NaN is written as null and read back as NaN.
#include <array>
#include <cstddef>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "core/distribution.hpp"

namespace lasyn {

struct PhoneTally {
  std::size_t count = 0;
  double seconds = 0;
};

struct CorpusStatsSummary {
  std::string corpus;  // the corpus's name
  std::size_t utterances = 0;
  double audio_rate = 0, motion_rate = 0;  // Hz
  double visual_seconds = 0;               // in all
  Distribution visual_seconds_per_utterance;
  double audible_seconds = 0;
  Distribution audible_seconds_per_utterance, audible_seconds_per_sounding_utterance;
  std::size_t silent_utterances = 0, duration_mismatches = 0, audio_mixed_down = 0;
  std::map<std::string, PhoneTally> phones;
  std::size_t bouts = 0, syllables = 0, voiceless_syllables = 0;
  Distribution syllable_rate, inhalation_seconds, f0;
  double voiced_fraction_of_audible_frames = 0;
  std::array<Distribution, 3> head_rotation_range_degrees;  // pitch, yaw, roll

  struct VisualClasses {
    std::string source;
    std::size_t fewer_than_three_classes = 0;
    std::array<double, 3> frame_fraction{};  // N, B, L
    std::array<Distribution, 3> lip_gap_cm;  // N, B, L
    std::map<std::string, std::size_t> sequences;
  };
  std::optional<VisualClasses> visual_classes;  // with visual transcriptions

  struct F0AgainstTruth {
    std::size_t frames = 0, both_voiced = 0;
    double gross_error_rate = 0, voicing_agreement = 0;
  };
  std::optional<F0AgainstTruth> f0_against_truth;  // with truth/f0
};

nlohmann::json corpus_stats_json(const CorpusStatsSummary& summary);
// The JSON, indented by two, atomically.
void write_corpus_stats(const std::filesystem::path& path, const CorpusStatsSummary& summary);
// Errors name `file` and the field.
CorpusStatsSummary parse_corpus_stats(std::string_view text, const std::string& file);
CorpusStatsSummary read_corpus_stats(const std::filesystem::path& path);

}  // namespace lasyn
