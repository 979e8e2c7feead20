// The studentized range's CDF, upper tail and quantile against table values, the k = 2 identity
// with Student's t, and their limits, monotonicity and errors.
#include "statistics/studentized_range.hpp"

#include <gtest/gtest.h>

#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace lasyn {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Harter's tables (as printed in most statistics texts) give three decimals.
TEST(StudentizedRange, QuantilesMatchPrintedTables) {
  EXPECT_NEAR(studentized_range_quantile(0.95, 3, 10), 3.877, 5e-4);
  EXPECT_NEAR(studentized_range_quantile(0.99, 4, 20), 5.018, 5e-4);
  EXPECT_NEAR(studentized_range_quantile(0.95, 2, kInf), 2.772, 5e-4);
  EXPECT_NEAR(studentized_range_quantile(0.95, 10, 30), 4.824, 5e-4);
  EXPECT_NEAR(studentized_range_quantile(0.95, 5, 1), 37.08, 5e-3);
  EXPECT_NEAR(studentized_range_quantile(0.99, 3, 2), 19.02, 5e-3);
  EXPECT_NEAR(studentized_range_quantile(0.95, 20, 120), 5.13, 5e-3);
}

// Tails are relatively accurate down to ~1e-15; integrands below ~1e-22 are dropped, so
// tinier tails are only absolutely so.
constexpr double kTailFloor = 1e-20;

// For k = 2 the range is |Z1 - Z2|, sqrt(2) times a standard normal, so Q / sqrt(2) is |t|
// with df degrees of freedom: cdf(q) = 2 T_df(q / sqrt 2) - 1.
TEST(StudentizedRange, TwoMeansAreStudentsT) {
  for (const double df : {1.0, 2.0, 3.5, 7.0, 30.0, 1000.0, 1e6}) {
    const boost::math::students_t t(df);
    for (const double q : {0.01, 0.3, 1.0, 2.5, 4.0, 8.0, 20.0, 60.0}) {
      const double upper = 2 * boost::math::cdf(boost::math::complement(t, q / std::sqrt(2.0)));
      EXPECT_NEAR(studentized_range_cdf(q, 2, df), 1 - upper, 1e-12) << q << " " << df;
      EXPECT_NEAR(studentized_range_upper_tail(q, 2, df), upper, 1e-9 * upper + kTailFloor)
          << q << " " << df;
    }
  }
}

TEST(StudentizedRange, TwoMeansWithInfiniteDfAreNormal) {
  for (const double q : {0.001, 0.5, 2.772, 6.0, 12.0}) {
    const double upper =
        2 * boost::math::cdf(boost::math::complement(boost::math::normal(), q / std::sqrt(2.0)));
    EXPECT_NEAR(studentized_range_cdf(q, 2, kInf), 1 - upper, 1e-14) << q;
    EXPECT_NEAR(studentized_range_upper_tail(q, 2, kInf), upper, 1e-10 * upper + kTailFloor) << q;
  }
}

// Large df converges on df = infinity, smoothly: no jump to the limit at some threshold.
TEST(StudentizedRange, LargeDfApproachesTheNormalRange) {
  const double limit = studentized_range_cdf(3.5, 5, kInf);
  double previous_gap = 1;
  for (const double df : {100.0, 1e3, 1e4, 1e5, 1e6, 1e8}) {
    const double gap = limit - studentized_range_cdf(3.5, 5, df);
    EXPECT_GT(gap, 0) << df;
    EXPECT_LT(gap, previous_gap / 5) << df;
    previous_gap = gap;
  }
  EXPECT_LT(previous_gap, 1e-8);
}

TEST(StudentizedRange, TailsAddUpToOne) {
  for (const int k : {2, 3, 7, 20, 60}) {
    for (const double df : {1.0, 4.0, 25.0, 400.0, kInf}) {
      for (const double q : {0.2, 1.0, 3.0, 5.0, 9.0}) {
        EXPECT_NEAR(studentized_range_cdf(q, k, df) + studentized_range_upper_tail(q, k, df), 1,
                    1e-13);
      }
    }
  }
}

// The upper tail, where doubles resolve it (above 1e-15), falls in q and rises in k.
TEST(StudentizedRange, UpperTailFallsInQAndRisesInK) {
  for (const double df : {1.0, 10.0, kInf}) {
    double previous = 1;
    for (double q = 0.1; q < 200; q *= 1.3) {
      const double tail = studentized_range_upper_tail(q, 4, df);
      if (tail < 1e-15) break;
      EXPECT_LT(tail, previous) << q;
      previous = tail;
      EXPECT_GT(studentized_range_upper_tail(q, 5, df), tail) << q;
    }
  }
}

TEST(StudentizedRange, QuantileInvertsTheCdf) {
  for (const int k : {2, 4, 15}) {
    for (const double df : {1.0, 3.0, 40.0, kInf}) {
      for (const double p : {0.001, 0.1, 0.5, 0.9, 0.999, 0.999999}) {
        const double q = studentized_range_quantile(p, k, df);
        if (p > 0.5) {
          EXPECT_NEAR(studentized_range_upper_tail(q, k, df), 1 - p, 1e-9 * (1 - p));
        } else {
          EXPECT_NEAR(studentized_range_cdf(q, k, df), p, 1e-9 * p);
        }
      }
    }
  }
}

TEST(StudentizedRange, NonPositiveRangesHaveNoProbability) {
  EXPECT_EQ(studentized_range_cdf(0, 3, 10), 0);
  EXPECT_EQ(studentized_range_cdf(-2, 3, kInf), 0);
  EXPECT_EQ(studentized_range_upper_tail(-1, 3, 10), 1);
}

TEST(StudentizedRange, RejectsInvalidArguments) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(studentized_range_cdf(1, 1, 10), Error);
  EXPECT_THROW(studentized_range_cdf(1, 3, 0.5), Error);
  EXPECT_THROW(studentized_range_cdf(nan, 3, 10), Error);
  EXPECT_THROW(studentized_range_cdf(1, 3, nan), Error);
  EXPECT_THROW(studentized_range_upper_tail(1, 3, -kInf), Error);
  EXPECT_THROW(studentized_range_quantile(0, 3, 10), Error);
  EXPECT_THROW(studentized_range_quantile(1, 3, 10), Error);
  EXPECT_THROW(studentized_range_quantile(nan, 3, 10), Error);
  EXPECT_THROW(studentized_range_quantile(0.5, 1, 10), Error);
}

}  // namespace
}  // namespace lasyn
