#pragma once

// What `lasyn study analyse` writes into its directory: the analysis's CSV tables, Figure 5 as
// SVG, and report.html, a page that shows them all (inline SVG, nothing from outside).
#include <filesystem>
#include <functional>
#include <string>

#include "analysis/study_analysis.hpp"

namespace lasyn {

struct AnalysisReportOptions {
  std::string source;      // what was analysed, for the page: "study demo/study"
  bool simulated = false;  // every participant was made by `lasyn study simulate`
};

std::string study_analysis_html(const StudyAnalysis& analysis, const std::string& figure5,
                                const AnalysisReportOptions& options);

// Replaces `dir` as a whole (it is complete or as it was); `extra` may add files of its own to
// the staging directory first (the study's export, for one).
void write_study_analysis(const std::filesystem::path& dir, const StudyAnalysis& analysis,
                          const AnalysisReportOptions& options,
                          const std::function<void(const std::filesystem::path&)>& extra = {});

}  // namespace lasyn
