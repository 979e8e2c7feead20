// summarize_scores: the mean, SD, SE and both intervals of hand-checkable samples.
#include "statistics/score_summary.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"

namespace lasyn {
namespace {

TEST(ScoreSummary, FiveScoresOnAFivePointScale) {
  const ScoreSummary s = summarize_scores({1, 2, 3, 4, 5}, 0.95, 1, 5);
  EXPECT_EQ(s.n, 5);
  EXPECT_DOUBLE_EQ(s.mean, 3);
  EXPECT_NEAR(s.sd, std::sqrt(2.5), 1e-15);
  EXPECT_NEAR(s.se, std::sqrt(0.5), 1e-15);
  // t_(0.975, 4) = 2.7764451051977987.
  EXPECT_NEAR(s.t_low, 3 - 2.7764451051977987 * std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(s.t_high, 3 + 2.7764451051977987 * std::sqrt(0.5), 1e-12);
  // 2.5 "successes" of 5: beta quantiles (scipy.stats.beta.ppf(0.025, 2.5, 3.5) and
  // beta.ppf(0.975, 3.5, 2.5)) mapped back onto [1, 5].
  EXPECT_NEAR(s.bounded_low, 1 + 4 * 0.09439032734434406, 1e-12);
  EXPECT_NEAR(s.bounded_high, 1 + 4 * 0.905609672655656, 1e-12);
}

// Whole successes give the textbook Clopper-Pearson interval: 5 of 10, [0.1871, 0.8129].
TEST(ScoreSummary, BinaryScoresGiveClopperPearson) {
  const ScoreSummary s = summarize_scores({1, 0, 1, 0, 1, 0, 1, 0, 1, 0}, 0.95, 0, 1);
  EXPECT_NEAR(s.bounded_low, 0.18708602844739855, 1e-12);
  EXPECT_NEAR(s.bounded_high, 0.8129139715526015, 1e-12);
}

// The t interval crosses the scale's top; the bounded one reaches it exactly and no further.
TEST(ScoreSummary, TheBoundedIntervalStaysOnTheScale) {
  const ScoreSummary top = summarize_scores({5, 5, 5, 4}, 0.95, 1, 5);
  EXPECT_GT(top.t_high, 5);
  EXPECT_LE(top.bounded_high, 5);
  EXPECT_GT(top.bounded_low, 1);
  const ScoreSummary all_top = summarize_scores({5, 5, 5}, 0.95, 1, 5);
  EXPECT_EQ(all_top.bounded_high, 5);
  EXPECT_LT(all_top.bounded_low, 5);
  EXPECT_EQ(all_top.sd, 0);
  const ScoreSummary all_bottom = summarize_scores({1, 1}, 0.9, 1, 5);
  EXPECT_EQ(all_bottom.bounded_low, 1);
  EXPECT_GT(all_bottom.bounded_high, 1);
}

TEST(ScoreSummary, HigherConfidenceWidensBothIntervals) {
  const std::vector<double> scores = {2, 3, 3, 4, 4, 4, 5};
  const ScoreSummary narrow = summarize_scores(scores, 0.9, 1, 5);
  const ScoreSummary wide = summarize_scores(scores, 0.99, 1, 5);
  EXPECT_LT(wide.t_low, narrow.t_low);
  EXPECT_GT(wide.t_high, narrow.t_high);
  EXPECT_LT(wide.bounded_low, narrow.bounded_low);
  EXPECT_GT(wide.bounded_high, narrow.bounded_high);
}

TEST(ScoreSummary, OneScoreHasNoSpreadAndNoTInterval) {
  const ScoreSummary s = summarize_scores({3}, 0.95, 1, 5);
  EXPECT_EQ(s.n, 1);
  EXPECT_EQ(s.mean, 3);
  EXPECT_EQ(s.sd, 0);
  EXPECT_EQ(s.se, 0);
  EXPECT_TRUE(std::isnan(s.t_low));
  EXPECT_TRUE(std::isnan(s.t_high));
  // Half a success of one trial: beta.ppf(0.025, 0.5, 1.5) and beta.ppf(0.975, 1.5, 0.5).
  EXPECT_GT(s.bounded_low, 1);
  EXPECT_LT(s.bounded_high, 5);
  EXPECT_NEAR((s.bounded_low - 1) + (s.bounded_high - 1), 4, 1e-12);  // symmetric about 3
}

TEST(ScoreSummary, RejectsInvalidInput) {
  EXPECT_THROW(summarize_scores({}, 0.95, 1, 5), Error);
  EXPECT_THROW(summarize_scores({0.5, 3}, 0.95, 1, 5), Error);
  EXPECT_THROW(summarize_scores({3, 5.5}, 0.95, 1, 5), Error);
  EXPECT_THROW(summarize_scores({3}, 0, 1, 5), Error);
  EXPECT_THROW(summarize_scores({3}, 1, 1, 5), Error);
}

}  // namespace
}  // namespace lasyn
