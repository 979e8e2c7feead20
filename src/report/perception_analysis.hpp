#pragma once

// `lasyn study analyse` from end to end: the ratings (a study's own export, or CSV files),
// the scales they were given on, the analysis, and its directory.
#include <filesystem>
#include <optional>
#include <string>

#include "analysis/study_analysis.hpp"

namespace lasyn {

// Either `study` (its design and its export, which lands in OUT/export) or `ratings`
// (with `participants` and `design` optional: the default design's scales). The screening
// rules are `exclude`'s, or else the design's.
struct PerceptionAnalysisInput {
  std::filesystem::path study, ratings, participants, design;
  std::optional<ScreeningRules> exclude;
  double confidence = 0.99;
};

StudyAnalysis analyse_perception_test(const PerceptionAnalysisInput& input,
                                      const std::filesystem::path& out);

// What the command prints: the participants' sentence, per question the means and which
// pairs each analysis finds significant, and where the report is.
std::string format_perception_analysis_summary(const StudyAnalysis& analysis,
                                               const std::filesystem::path& out);

}  // namespace lasyn
