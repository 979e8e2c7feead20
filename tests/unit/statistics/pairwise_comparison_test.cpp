// tukey_hsd on a textbook example, and tukey_adjusted_pairs' k = 2 identity with the t-test.
#include "statistics/pairwise_comparison.hpp"

#include <gtest/gtest.h>

#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace lasyn {
namespace {

// scipy.stats.tukey_hsd's documented example (its statistic is mean_i - mean_j, ours
// mean_b - mean_a).
TEST(TukeyHsd, ScipysExample) {
  const std::vector<PairComparison> pairs = tukey_hsd({{24.5, 23.5, 26.4, 27.1, 29.9},
                                                       {28.4, 34.2, 29.5, 32.2, 30.1},
                                                       {26.1, 28.3, 24.3, 26.2, 27.8}},
                                                      0.95);
  ASSERT_EQ(pairs.size(), 3u);
  const double expected[3][4] = {{4.6, 0.950841, 8.249159, 0.01444833},
                                 {0.26, -3.389159, 3.909159, 0.98031072},
                                 {-4.34, -7.989159, -0.690841, 0.02033114}};
  const int a[3] = {0, 0, 1}, b[3] = {1, 2, 2};
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(pairs[i].a, a[i]);
    EXPECT_EQ(pairs[i].b, b[i]);
    EXPECT_NEAR(pairs[i].difference, expected[i][0], 1e-12);
    EXPECT_NEAR(pairs[i].low, expected[i][1], 1e-6);
    EXPECT_NEAR(pairs[i].high, expected[i][2], 1e-6);
    EXPECT_NEAR(pairs[i].p_adjusted, expected[i][3], 1e-8);
  }
  EXPECT_TRUE(pairs[0].significant);
  EXPECT_FALSE(pairs[1].significant);
  EXPECT_TRUE(pairs[2].significant);
}

// With two estimates the studentized range of sqrt(2)|d|/se is |t|: Tukey's p is the two-sided
// t-test's and the interval is d -+ t_(1 - a/2) se.
TEST(TukeyAdjustedPairs, TwoEstimatesAreATTest) {
  const double df = 17, d = 1.3, se = 0.55;
  const std::vector<PairComparison> pairs = tukey_adjusted_pairs({2.0, 2.0 + d}, {se}, df, 0.99);
  ASSERT_EQ(pairs.size(), 1u);
  const boost::math::students_t t(df);
  EXPECT_NEAR(pairs[0].p_adjusted, 2 * boost::math::cdf(boost::math::complement(t, d / se)), 1e-10);
  const double critical = boost::math::quantile(t, 0.995);
  EXPECT_NEAR(pairs[0].low, d - critical * se, 1e-9);
  EXPECT_NEAR(pairs[0].high, d + critical * se, 1e-9);
  EXPECT_FALSE(pairs[0].significant);  // p ~ 0.03 > 0.01
  EXPECT_EQ(pairs[0].se, se);
}

TEST(TukeyAdjustedPairs, PairsComeInOrderWithTheirOwnErrors) {
  const std::vector<PairComparison> pairs = tukey_adjusted_pairs(
      {0, 1, 3, 6}, {1, 2, 3, 4, 5, 6}, std::numeric_limits<double>::infinity(), 0.95);
  ASSERT_EQ(pairs.size(), 6u);
  const int a[6] = {0, 0, 0, 1, 1, 2}, b[6] = {1, 2, 3, 2, 3, 3};
  const double differences[6] = {1, 3, 6, 2, 5, 3};
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(pairs[i].a, a[i]);
    EXPECT_EQ(pairs[i].b, b[i]);
    EXPECT_EQ(pairs[i].difference, differences[i]);
    EXPECT_EQ(pairs[i].se, i + 1);
    // Every interval has the same half-width in units of its own se.
    EXPECT_NEAR((pairs[i].high - pairs[i].low) / pairs[i].se,
                (pairs[0].high - pairs[0].low) / pairs[0].se, 1e-12);
  }
}

TEST(TukeyHsd, GroupsWithoutVariance) {
  const std::vector<PairComparison> pairs = tukey_hsd({{1, 1}, {2, 2}, {1, 1}}, 0.95);
  EXPECT_EQ(pairs[0].p_adjusted, 0);
  EXPECT_TRUE(pairs[0].significant);
  EXPECT_EQ(pairs[1].p_adjusted, 1);
  EXPECT_FALSE(pairs[1].significant);
}

TEST(TukeyAdjustedPairs, RejectsInvalidInput) {
  EXPECT_THROW(tukey_adjusted_pairs({1}, {}, 10, 0.95), Error);
  EXPECT_THROW(tukey_adjusted_pairs({1, 2, 3}, {1, 1}, 10, 0.95), Error);
  EXPECT_THROW(tukey_adjusted_pairs({1, 2}, {-1}, 10, 0.95), Error);
  EXPECT_THROW(tukey_adjusted_pairs({1, 2}, {1}, 10, 1), Error);
  EXPECT_THROW(tukey_hsd({{1, 2}}, 0.95), Error);
}

}  // namespace
}  // namespace lasyn
