#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/distribution.hpp"
#include "formats/corpus_manifest.hpp"
#include "formats/corpus_stats_file.hpp"
#include "formats/work_layout.hpp"

namespace lasyn {

// `lasyn corpus stats`: the statistics by which AV-LASYN is described (counts, durations,
// visual class proportions, phones, syllable rates, F0), for any corpus in the documented
// layout, real or generated. Where a corpus carries ground truth (truth/), the F0 estimate is
// also scored against it.
struct CorpusStatsOptions {
  // Visual transcriptions (NAME.lab with N/B/L labels) to count classes from; by default the
  // corpus's truth/visual when it has one (a real corpus has none until `lasyn prepare`).
  std::optional<std::filesystem::path> visual_labels;
  unsigned threads = 0;
};

// Per-utterance measurements, merged into CorpusStats.
struct UtteranceStats {
  std::string name;
  double motion_seconds = 0, audio_seconds = 0, audible_seconds = 0;
  std::string audio_conversion;  // what reading the audio did, e.g. "2 channels mixed down to mono"
  std::map<std::string, PhoneTally> phones;
  std::size_t bouts = 0, syllables = 0, voiceless_syllables = 0;
  std::vector<double> syllable_rates, inhalation_seconds;
  std::vector<double> f0;  // estimated F0 of voiced frames inside non-silence labels, Hz
  std::size_t audible_frames = 0, voiced_frames = 0;
  // Against truth/f0, when present: frames compared, voiced in both, of those off by more than
  // 20%, and frames whose voicing decisions agree.
  std::size_t truth_frames = 0, truth_both_voiced = 0, truth_gross_errors = 0,
              truth_voicing_agree = 0;
  std::array<std::size_t, 3> class_frames{};    // N, B, L
  std::string class_sequence;                   // e.g. "N B L B N"; empty without visual labels
  std::array<std::vector<double>, 3> lip_gap;   // cm, per class (all frames in [0] without labels)
  std::array<double, 3> head_rotation_range{};  // degrees, x (pitch), y (yaw), z (roll)
};

struct CorpusStats {
  std::filesystem::path directory;
  CorpusManifest manifest;
  std::string visual_source;  // where the classes came from, or empty
  bool has_f0_truth = false;
  std::vector<UtteranceStats> utterances;
};

CorpusStats compute_corpus_stats(const WorkLayout& layout, const CorpusStatsOptions& options);

std::string format_corpus_stats_summary(const CorpusStats& stats);  // human-readable summary
// What corpus-stats.json holds (formats/corpus_stats_file.hpp).
CorpusStatsSummary summarize_corpus_stats(const CorpusStats& stats);

}  // namespace lasyn
