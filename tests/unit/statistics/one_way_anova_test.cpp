// one_way_anova on a hand-worked example and its degenerate cases.
#include "statistics/one_way_anova.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"

namespace lasyn {
namespace {

// Means 2, 5 and 7, grand mean 61/12: SS between (3 * 37^2 + 4 * 1^2 + 5 * 23^2) / 144 =
// 6756 / 144, SS within 2 + 20 + 16 = 38 on 9 df; p from scipy.stats.f_oneway.
TEST(OneWayAnova, UnequalGroups) {
  const Anova a = one_way_anova({{1, 2, 3}, {2, 4, 6, 8}, {5, 5, 7, 9, 9}});
  EXPECT_EQ(a.df_between, 2);
  EXPECT_EQ(a.df_within, 9);
  EXPECT_NEAR(a.ss_between, 6756.0 / 144, 1e-12);
  EXPECT_NEAR(a.ss_within, 38, 1e-12);
  EXPECT_NEAR(a.ms_within, 38.0 / 9, 1e-14);
  EXPECT_NEAR(a.f, 6756.0 / 288 / (38.0 / 9), 1e-12);
  EXPECT_NEAR(a.f, 5.55592105263158, 1e-12);
  EXPECT_NEAR(a.p, 0.026826126238482552, 1e-13);
}

TEST(OneWayAnova, NoVarianceWithin) {
  const Anova differ = one_way_anova({{1, 1}, {2, 2}});
  EXPECT_TRUE(std::isinf(differ.f));
  EXPECT_EQ(differ.p, 0);
  const Anova same = one_way_anova({{3, 3}, {3, 3, 3}});
  EXPECT_EQ(same.f, 0);
  EXPECT_EQ(same.p, 1);
}

TEST(OneWayAnova, RejectsTooLittleData) {
  EXPECT_THROW(one_way_anova({{1, 2, 3}}), Error);
  EXPECT_THROW(one_way_anova({{1, 2}, {}}), Error);
  EXPECT_THROW(one_way_anova({{1}, {2}}), Error);
}

}  // namespace
}  // namespace lasyn
