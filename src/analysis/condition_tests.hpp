#pragma once

// The tests between conditions that the perception test's analysis reports per question, and
// that its power planning repeats on simulated studies: the paper's (one-way ANOVA over all
// ratings, then Tukey HSD) and the mixed model's (condition + a random intercept per
// participant and per video, with Tukey-adjusted contrasts).
#include <vector>

#include "statistics/crossed_mixed_model.hpp"
#include "statistics/one_way_anova.hpp"
#include "statistics/pairwise_comparison.hpp"

namespace lasyn {

// The ratings of one question: row i is participant[i]'s score of item[i] (a video, or a
// laugh when each participant sees one condition per laugh) in condition[i]. All indices are
// 0-based and below their counts; every condition has ratings.
struct QuestionRatings {
  std::vector<double> score;
  std::vector<int> condition, participant, item;
  int conditions = 0, participants = 0, items = 0;
};

struct ConditionTests {
  Anova anova;
  std::vector<PairComparison> tukey;  // the paper's Tukey HSD
  CrossedMixedModelFit mixed;         // beta: one mean per condition (cell-means coding)
  std::vector<PairComparison> mixed_pairs;
};

// Throws Error when a condition has no ratings or the model cannot be fitted.
ConditionTests test_conditions(const QuestionRatings& ratings, double confidence);

}  // namespace lasyn
