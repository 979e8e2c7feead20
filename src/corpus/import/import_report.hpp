#pragma once

// What `lasyn corpus import` did to each utterance, for import.json and the summary it prints.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace lasyn {

struct LongGap {
  std::string marker;
  long first_frame = 0;  // in the file's frames, counted from 0
  long frames = 0;
};

struct UtteranceReport {
  std::string name;
  std::string motion_file, audio_file, label_file;  // the sources
  std::string units;                                // as used: the file's, or --units
  double centimetres_per_unit = 1;
  std::string up, forward;                           // the file's axes ("z", "-y", ...)
  bool up_detected = true, forward_detected = true;  // false: given on the command line
  double source_rate = 100;                          // Hz, as used: the file's, or --rate
  bool resampled = false;
  long source_frames = 0, frames = 0;  // before and after resampling
  long gaps = 0, gap_frames = 0, rigid_fills = 0, cubic_fills = 0;
  std::vector<LongGap> long_gaps;
  std::vector<std::pair<long, long>> flagged_frames;  // output frame ranges [first, last]
  std::vector<std::string> markers;  // the corpus's markers: the template's it has, then kept
  std::vector<std::string> rigid, kept, dropped, unmapped;
  double audio_rate = 0, audio_seconds = 0, motion_seconds = 0;
  std::string warning;  // empty, or a sync warning
};

struct ImportReport {
  std::vector<UtteranceReport> utterances;
  std::vector<std::string> unpaired;  // warnings: audio or labels without motion
  double seconds = 0;                 // wall clock of the import
};

nlohmann::json import_report_json(const ImportReport& report);

// One line per utterance and a total line, as the command prints them.
std::string format_import_summary(const ImportReport& report);

// [first, last] ranges of the true entries.
std::vector<std::pair<long, long>> flagged_ranges(const std::vector<bool>& flags);

}  // namespace lasyn
