#include "analysis/condition_tests.hpp"

#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace lasyn {

namespace {

std::vector<std::vector<double>> scores_by_condition(const QuestionRatings& ratings) {
  std::vector<std::vector<double>> groups(ratings.conditions);
  for (std::size_t i = 0; i < ratings.score.size(); ++i)
    groups[ratings.condition[i]].push_back(ratings.score[i]);
  for (const auto& group : groups)
    if (group.empty()) throw Error("condition tests: a condition has no ratings");
  return groups;
}

CrossedMixedModelData cell_means_model(const QuestionRatings& ratings) {
  CrossedMixedModelData data;
  const auto rows = Eigen::Index(ratings.score.size());
  data.y = Eigen::Map<const Eigen::VectorXd>(ratings.score.data(), rows);
  data.x = Eigen::MatrixXd::Zero(rows, ratings.conditions);
  for (Eigen::Index i = 0; i < rows; ++i) data.x(i, ratings.condition[i]) = 1;
  data.level1 = ratings.participant;
  data.level2 = ratings.item;
  data.levels1 = ratings.participants;
  data.levels2 = ratings.items;
  return data;
}

// Contrasts between the condition means of the mixed model, Tukey-adjusted. Their reference
// distribution is asymptotic (df infinite), as emmeans' default for such models would be
// without a Kenward-Roger correction; with a thousand ratings the two hardly differ.
std::vector<PairComparison> mixed_model_pairs(const CrossedMixedModelFit& fit, double confidence) {
  const auto k = int(fit.beta.size());
  std::vector<double> estimates(fit.beta.data(), fit.beta.data() + k), se;
  for (int a = 0; a < k; ++a)
    for (int b = a + 1; b < k; ++b) {
      const Eigen::MatrixXd& v = fit.beta_covariance;
      se.push_back(std::sqrt(v(a, a) + v(b, b) - 2 * v(a, b)));
    }
  return tukey_adjusted_pairs(estimates, se, std::numeric_limits<double>::infinity(), confidence);
}

}  // namespace

ConditionTests test_conditions(const QuestionRatings& ratings, double confidence) {
  ConditionTests tests;
  const auto groups = scores_by_condition(ratings);
  tests.anova = one_way_anova(groups);
  tests.tukey = tukey_hsd(groups, confidence);
  tests.mixed = fit_crossed_mixed_model(cell_means_model(ratings));
  tests.mixed_pairs = mixed_model_pairs(tests.mixed, confidence);
  return tests;
}

}  // namespace lasyn
