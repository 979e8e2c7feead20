// pearson_correlation: r, its Fisher-z interval and its p-value on small samples.
#include "statistics/pearson_correlation.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"

namespace lasyn {
namespace {

// r = 6 / sqrt(10 * 6.0) = sqrt(0.6); p from scipy.stats.pearsonr.
TEST(PearsonCorrelation, FivePairs) {
  const Correlation c = pearson_correlation({1, 2, 3, 4, 5}, {2, 4, 5, 4, 5}, 0.95);
  EXPECT_EQ(c.n, 5);
  EXPECT_NEAR(c.r, std::sqrt(0.6), 1e-15);
  EXPECT_NEAR(c.p, 0.12402706265755462, 1e-13);
  const double spread = 1.959963984540054 / std::sqrt(2.0);
  EXPECT_NEAR(c.low, std::tanh(std::atanh(std::sqrt(0.6)) - spread), 1e-13);
  EXPECT_NEAR(c.high, std::tanh(std::atanh(std::sqrt(0.6)) + spread), 1e-13);
  EXPECT_NEAR(c.low, -0.34008203518751035, 1e-12);
}

TEST(PearsonCorrelation, SignFollowsTheSlopeAndPIsSymmetric) {
  const Correlation up = pearson_correlation({1, 2, 3, 4, 5}, {2, 4, 5, 4, 5}, 0.9);
  const Correlation down = pearson_correlation({1, 2, 3, 4, 5}, {-2, -4, -5, -4, -5}, 0.9);
  EXPECT_NEAR(down.r, -up.r, 1e-15);
  EXPECT_NEAR(down.p, up.p, 1e-15);
  EXPECT_NEAR(down.low, -up.high, 1e-15);
}

TEST(PearsonCorrelation, ExactLinesAreCertain) {
  const Correlation c = pearson_correlation({1, 2, 3, 4}, {3, 5, 7, 9}, 0.95);
  EXPECT_EQ(c.r, 1);
  EXPECT_EQ(c.p, 0);
}

TEST(PearsonCorrelation, ThreePairsHaveNoInterval) {
  const Correlation c = pearson_correlation({1, 2, 3}, {1, 3, 2}, 0.95);
  EXPECT_NEAR(c.r, 0.5, 1e-15);
  EXPECT_NEAR(c.p, 2.0 / 3, 1e-12);  // t = 1/sqrt(3) on 1 df: 1 - 2 atan(1/sqrt 3) / pi
  EXPECT_TRUE(std::isnan(c.low));
  EXPECT_TRUE(std::isnan(c.high));
}

TEST(PearsonCorrelation, AConstantSampleHasNoCorrelation) {
  const Correlation c = pearson_correlation({1, 2, 3, 4}, {2, 2, 2, 2}, 0.95);
  EXPECT_TRUE(std::isnan(c.r));
  EXPECT_TRUE(std::isnan(c.p));
}

TEST(PearsonCorrelation, RejectsInvalidInput) {
  EXPECT_THROW(pearson_correlation({1, 2, 3}, {1, 2}, 0.95), Error);
  EXPECT_THROW(pearson_correlation({1, 2}, {1, 2}, 0.95), Error);
  EXPECT_THROW(pearson_correlation({1, 2, 3}, {1, 3, 2}, 1.5), Error);
}

}  // namespace
}  // namespace lasyn
