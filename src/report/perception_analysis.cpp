#include "report/perception_analysis.hpp"

#include <fmt/format.h>

#include "core/files.hpp"
#include "report/study_analysis_report.hpp"
#include "study/study_export.hpp"
#include "study/study_schema.hpp"

namespace lasyn {

namespace {

namespace fs = std::filesystem;

// Removes a scratch directory however its scope is left.
struct ScratchDirectory {
  fs::path path;
  ~ScratchDirectory() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
};

bool all_simulated(const StudyAnalysis& a) {
  return a.participants.simulated > 0 && a.participants.simulated == a.participants.participants;
}

AnalysisOptions analysis_options(const PerceptionAnalysisInput& input, const StudyDesign& design) {
  AnalysisOptions options;
  options.confidence = input.confidence;
  options.screening = input.exclude.value_or(design.screening);
  return options;
}

StudyAnalysis from_study(const PerceptionAnalysisInput& input, const fs::path& out) {
  StudyDesign design;
  {
    SqliteDatabase db = open_study_database(input.study);
    design = stored_study_design(db);
  }
  create_parent_directories(out);
  ScratchDirectory exported{temporary_sibling(out)};
  export_study(input.study, exported.path);
  const StudyAnalysis analysis =
      analyse_study(read_ratings_csv(exported.path / "ratings.csv"),
                    read_participants_csv(exported.path / "participants.csv"), design.questions,
                    analysis_options(input, design));
  write_study_analysis(
      out, analysis,
      {"Study " + input.study.string() + " (its export: export/)", all_simulated(analysis)},
      [&exported](const fs::path& staging) { fs::rename(exported.path, staging / "export"); });
  return analysis;
}

StudyAnalysis from_files(const PerceptionAnalysisInput& input, const fs::path& out) {
  const StudyDesign design =
      input.design.empty() ? default_study_design()
                           : parse_study_design(read_file(input.design), input.design.string());
  std::optional<std::vector<ParticipantRecord>> participants;
  if (!input.participants.empty()) participants = read_participants_csv(input.participants);
  const StudyAnalysis analysis = analyse_study(read_ratings_csv(input.ratings), participants,
                                               design.questions, analysis_options(input, design));
  write_study_analysis(out, analysis,
                       {"Ratings " + input.ratings.string(), all_simulated(analysis)});
  return analysis;
}

std::string significant_pairs(const StudyAnalysis& a, const std::vector<PairComparison>& pairs) {
  std::vector<std::string> names;
  for (const auto& p : pairs)
    if (p.significant) names.push_back(a.conditions[p.a] + "-" + a.conditions[p.b]);
  return fmt::format("{} of {}{}{}", names.size(), pairs.size(), names.empty() ? "" : ": ",
                     fmt::join(names, " "));
}

}  // namespace

StudyAnalysis analyse_perception_test(const PerceptionAnalysisInput& input, const fs::path& out) {
  return input.study.empty() ? from_files(input, out) : from_study(input, out);
}

std::string format_perception_analysis_summary(const StudyAnalysis& a, const fs::path& out) {
  std::string text =
      fmt::format("{}, {} scores; {} screening entries\n", participant_sentence(a.participants),
                  a.ratings, a.screening.entries.size());
  for (std::size_t q = 0; q < a.questions.size(); ++q) {
    text += fmt::format("  {}:", a.questions[q].id);
    for (std::size_t c = 0; c < a.conditions.size(); ++c)
      text += fmt::format(" {} {:.2f}", a.conditions[c], a.means[q][c].mean);
    text += fmt::format("\n    significant at {:g} %: Tukey HSD {}; mixed model {}\n",
                        100 * a.options.confidence, significant_pairs(a, a.tests[q].tukey),
                        significant_pairs(a, a.tests[q].mixed_pairs));
  }
  return text + fmt::format("analysis in {} (report.html)\n", out.string());
}

}  // namespace lasyn
