#pragma once

// The analysis of a perception test's ratings (section 4.3 of the paper, and what a reviewer
// asks for today): who took part and who was screened out, Figure 5's mean scores per
// condition and question, Pearson's r between the questions, and per question the paper's
// one-way ANOVA with Tukey HSD beside the crossed mixed model's contrasts.
#include <optional>
#include <string>
#include <vector>

#include "analysis/condition_tests.hpp"
#include "analysis/participant_summary.hpp"
#include "analysis/rating_table.hpp"
#include "analysis/screening.hpp"
#include "statistics/pearson_correlation.hpp"
#include "statistics/score_summary.hpp"
#include "study/study_design.hpp"

namespace lasyn {

struct AnalysisOptions {
  double confidence = 0.99;           // of the Tukey tests, as the paper's
  double interval_confidence = 0.95;  // of the means' and correlations' intervals
  ScreeningRules screening;
};

struct QuestionCorrelation {
  std::string a, b;
  Correlation correlation;
};

struct StudyAnalysis {
  AnalysisOptions options;
  std::vector<RatingQuestion> questions;  // those rated, in the design's order
  std::vector<std::string> conditions;    // sorted: C1, C2, ...
  ParticipantSummary participants;
  ScreeningResult screening;
  int ratings = 0;  // analysed scores (a video rated on three questions counts three)
  std::vector<std::vector<ScoreSummary>> means;  // [question][condition]
  std::vector<QuestionCorrelation> correlations;
  // The mixed model's item: "video", or "laugh" when no participant saw two conditions of one.
  std::string item;
  std::vector<ConditionTests> tests;  // [question]
};

// `questions` gives the scales (the study's design, or the default design's); a question id in
// the ratings that it lacks is an Error, as is a score outside its scale. Throws Error when no
// rating is left after screening.
StudyAnalysis analyse_study(const std::vector<Rating>& ratings,
                            const std::optional<std::vector<ParticipantRecord>>& participants,
                            const std::vector<RatingQuestion>& questions,
                            const AnalysisOptions& options);

}  // namespace lasyn
