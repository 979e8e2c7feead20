// The studentized range against scipy.stats.studentized_range (an independent implementation:
// adaptive QUADPACK integration of the same double integral) on a grid of k = 2..20, df =
// 1..10,000 and infinity, and p = 0.001..0.999: at each grid point our quantile q_p goes to
// scipy, whose CDF there must be p (the quantile's check) and equal ours (the CDF's), and
// whose upper tail must match ours relatively; on a few points scipy's own quantile (slow:
// root-finding over its CDF) must match ours relatively. One python process does it all.
//
// Reached (scipy 1.10, this grid of 693 points): CDF within 5e-12 absolute of scipy's (and
// scipy's CDF at our quantile within 5e-12 of p), upper tail within 5e-9 relative, quantile
// within 2e-13 relative of scipy's ppf. The test asserts 1e-10, 1e-7 and 1e-10. About 20 s of
// CPU, nearly all of it scipy's.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "core/files.hpp"
#include "statistics/studentized_range.hpp"
#include "tests/support/command.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {
using testing_support::missing_python_modules;
using testing_support::oracle_missing;
using testing_support::run_command;
using testing_support::ScratchDir;

constexpr double kInf = std::numeric_limits<double>::infinity();

// Reads "k df q" lines and prints "cdf sf" for each; then reads "k df p" lines from the
// second file and prints scipy's ppf for each.
constexpr const char* kScript = R"(
import sys
import numpy as np
from scipy.stats import studentized_range
for line in open(sys.argv[1]):
    k, df, q = line.split()
    k, df, q = int(k), float(df), float(q)
    print("%.17g %.17g" % (studentized_range.cdf(q, k, df), studentized_range.sf(q, k, df)))
for line in open(sys.argv[2]):
    k, df, p = line.split()
    print("%.17g" % studentized_range.ppf(float(p), int(k), float(df)))
)";

struct Point {
  int k;
  double df, p, q;
};

std::string number(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", x);
  return text;
}

std::string df_text(double df) { return std::isinf(df) ? "inf" : number(df); }

TEST(StudentizedRangeScipy, CdfUpperTailAndQuantileAgree) {
  if (oracle_missing(missing_python_modules({"numpy", "scipy"}))) return;
  const ScratchDir dir("studentized_range_scipy");
  std::vector<Point> grid;
  std::string grid_text;
  for (const int k : {2, 3, 4, 6, 10, 15, 20}) {
    for (const double df : {1.0, 2.0, 3.0, 5.0, 10.0, 20.0, 50.0, 100.0, 1000.0, 10000.0, kInf}) {
      for (const double p : {0.001, 0.01, 0.05, 0.1, 0.5, 0.9, 0.95, 0.99, 0.999}) {
        const double q = studentized_range_quantile(p, k, df);
        grid.push_back({k, df, p, q});
        grid_text += std::to_string(k) + " " + df_text(df) + " " + number(q) + "\n";
      }
    }
  }
  const std::vector<Point> ppf_points = {{3, 10, 0.95, 0},     {20, 2, 0.99, 0},
                                         {2, 1, 0.9, 0},       {6, 1000, 0.5, 0},
                                         {10, kInf, 0.999, 0}, {4, 20, 0.001, 0}};
  std::string ppf_text;
  for (const Point& point : ppf_points)
    ppf_text += std::to_string(point.k) + " " + df_text(point.df) + " " + number(point.p) + "\n";
  write_file(dir / "grid.txt", grid_text);
  write_file(dir / "ppf.txt", ppf_text);
  const testing_support::CommandResult r = testing_support::run_python_script(
      dir / "check.py", kScript, {dir / "grid.txt", dir / "ppf.txt"});
  ASSERT_EQ(r.exit_code, 0) << r.err;

  std::istringstream out(r.out);
  double worst_cdf = 0, worst_quantile = 0, worst_tail = 0, worst_ppf = 0;
  for (const Point& point : grid) {
    double cdf = 0, sf = 0;
    out >> cdf >> sf;
    ASSERT_TRUE(out) << r.out;
    const std::string where =
        "k " + std::to_string(point.k) + ", df " + df_text(point.df) + ", q " + number(point.q);
    const double ours = studentized_range_cdf(point.q, point.k, point.df);
    const double tail = studentized_range_upper_tail(point.q, point.k, point.df);
    EXPECT_NEAR(ours, cdf, 1e-10) << where;
    EXPECT_NEAR(cdf, point.p, 1e-10) << where;
    EXPECT_NEAR(tail, sf, 1e-7 * sf) << where;
    worst_cdf = std::max(worst_cdf, std::abs(ours - cdf));
    worst_quantile = std::max(worst_quantile, std::abs(cdf - point.p));
    worst_tail = std::max(worst_tail, std::abs(tail - sf) / sf);
  }
  for (const Point& point : ppf_points) {
    double ppf = 0;
    out >> ppf;
    ASSERT_TRUE(out) << r.out;
    const double ours = studentized_range_quantile(point.p, point.k, point.df);
    EXPECT_NEAR(ours, ppf, 1e-10 * ppf) << point.k << " " << point.df << " " << point.p;
    worst_ppf = std::max(worst_ppf, std::abs(ours - ppf) / ppf);
  }
  std::printf(
      "%zu points: |CDF - scipy| <= %.3g, |scipy CDF(our quantile) - p| <= %.3g, upper tail "
      "relative <= %.3g; quantile relative to scipy's ppf <= %.3g\n",
      grid.size(), worst_cdf, worst_quantile, worst_tail, worst_ppf);
}

}  // namespace
}  // namespace lasyn
