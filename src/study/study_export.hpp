#pragma once

// lasyn study export: what a study collected, as CSV files for R, pandas or a spreadsheet
// (src/study/README.md lists their columns). Participants appear by their number, never by
// their session token; times are ISO 8601 UTC.
#include <filesystem>
#include <string>

namespace lasyn {

struct StudyExportResult {
  std::filesystem::path dir;
  std::size_t participants = 0, ratings = 0, training_ratings = 0, comments = 0,
              quality_failures = 0;
};

// Writes DIR/ratings.csv, training-ratings.csv, participants.csv, comments.csv and
// quality.csv, each atomically. Safe beside a running server: it reads one snapshot.
StudyExportResult export_study(const std::filesystem::path& study_dir,
                               const std::filesystem::path& out);

std::string format_study_export_summary(const StudyExportResult& result);

// "2026-12-24T05:23:00.123Z"
std::string iso_time(double seconds_since_1970);

}  // namespace lasyn
