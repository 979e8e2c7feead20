#include "cli/study_analyse_command.hpp"

#include <cstdio>
#include <memory>
#include <optional>

#include "cli/threads_flag.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "report/perception_analysis.hpp"
#include "study/screening_rules.hpp"

namespace lasyn {

namespace {

struct AnalyseArguments {
  std::string study, ratings, participants, design, out;
  std::optional<std::string> exclude;
  double confidence = 0.99;
  unsigned threads = 0;
};

ScreeningRules exclude_rules(const std::string& text) {
  try {
    return parse_screening_rules(text == "none" ? "" : text);
  } catch (const Error& e) {
    throw Error(std::string("--exclude: ") + e.what());
  }
}

void analyse(const AnalyseArguments& a) {
  if (a.study.empty() == a.ratings.empty())
    throw Error("lasyn study analyse: give either --study or --ratings");
  if (!a.study.empty() && !(a.participants.empty() && a.design.empty()))
    throw Error(
        "lasyn study analyse: --participants and --design go with --ratings; a study "
        "brings its own");
  PerceptionAnalysisInput input{a.study, a.ratings, a.participants, a.design, {}, a.confidence};
  if (a.exclude) input.exclude = exclude_rules(*a.exclude);
  const ThreadLimit limit(a.threads);
  const StudyAnalysis analysis = analyse_perception_test(input, a.out);
  std::fputs(format_perception_analysis_summary(analysis, a.out).c_str(), stdout);
}

}  // namespace

void add_study_analyse_command(CLI::App& study) {
  auto args = std::make_shared<AnalyseArguments>();
  CLI::App* command = study.add_subcommand(
      "analyse",
      "Analyse the ratings: Figure 5's means, correlations, ANOVA and Tukey HSD, the mixed model");
  command->add_option("--study", args->study, "Study directory (its ratings are exported first)");
  command->add_option("--ratings", args->ratings, "ratings.csv (long format, as study export)");
  command->add_option("--participants", args->participants,
                      "participants.csv (questionnaires, quality checks), with --ratings");
  command->add_option("--design", args->design,
                      "Design whose questions give the scales, with --ratings (default: the "
                      "paper's)");
  command->add_option("--out", args->out, "Directory to write (replaced as a whole)")->required();
  command->add_option("--confidence", args->confidence, "Confidence of the Tukey tests")
      ->check(CLI::Range(0.5, 0.9999))
      ->capture_default_str();
  command->add_option("--exclude", args->exclude,
                      "Screening rules, e.g. trapping,gold,not-ended,fast=1,straightlining=0.15,"
                      "video-correlation=0.75,condition-correlation=0.75, or none (default: the "
                      "design's, which has none unless it says so)");
  add_threads_option(*command, args->threads);
  command->callback([args] { analyse(*args); });
}

}  // namespace lasyn
