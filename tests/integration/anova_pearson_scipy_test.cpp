// one_way_anova against scipy.stats.f_oneway and pearson_correlation against
// scipy.stats.pearsonr (r, p and, in scipy 1.10, the Fisher-z confidence interval) on random
// data sets: 60 one-way layouts of 2 to 6 groups of 2 to 40, 60 samples of 4 to 80 pairs. F
// and r must agree within 1e-11 relative, p within 1e-12 absolute plus 1e-11 relative, the
// interval's ends within 1e-12 (all met with scipy 1.10).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "core/files.hpp"
#include "core/rng.hpp"
#include "statistics/one_way_anova.hpp"
#include "statistics/pearson_correlation.hpp"
#include "tests/support/command.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {
using testing_support::missing_python_modules;
using testing_support::oracle_missing;
using testing_support::run_command;
using testing_support::ScratchDir;

// Each line is "anova" then groups separated by "|", or "pearson" then x "|" y. Prints
// "F p" or "r p low high" (95%).
constexpr const char* kScript = R"(
import sys
import numpy as np
from scipy import stats
for line in open(sys.argv[1]):
    kind, rest = line.split(" ", 1)
    parts = [np.array(p.split(), dtype=float) for p in rest.split("|")]
    if kind == "anova":
        r = stats.f_oneway(*parts)
        print("%.17g %.17g" % (r.statistic, r.pvalue))
    else:
        r = stats.pearsonr(*parts)
        ci = r.confidence_interval(0.95)
        print("%.17g %.17g %.17g %.17g" % (r.statistic, r.pvalue, ci.low, ci.high))
)";

std::string numbers(const std::vector<double>& values) {
  std::string text;
  char number[32];
  for (const double value : values) {
    std::snprintf(number, sizeof number, "%.17g ", value);
    text += number;
  }
  return text;
}

TEST(AnovaPearsonScipy, AgreeOnRandomData) {
  if (oracle_missing(missing_python_modules({"numpy", "scipy"}))) return;
  const ScratchDir dir("anova_pearson_scipy");
  Rng rng(77);
  std::vector<std::vector<std::vector<double>>> anovas;
  std::vector<std::pair<std::vector<double>, std::vector<double>>> pairs;
  std::string text;
  for (int set = 0; set < 60; ++set) {
    std::vector<std::vector<double>> groups(rng.integer(2, 6));
    for (auto& group : groups) {
      const double mean = rng.normal(0, set % 3);
      for (int i = rng.integer(2, 40); i > 0; --i) group.push_back(rng.normal(mean, 1.5));
    }
    text += "anova";
    for (std::size_t g = 0; g < groups.size(); ++g) text += (g ? "|" : " ") + numbers(groups[g]);
    text += "\n";
    anovas.push_back(groups);

    std::vector<double> x, y;
    const double slope = rng.uniform(-2, 2);
    for (int i = rng.integer(4, 80); i > 0; --i) {
      x.push_back(rng.normal());
      y.push_back(slope * x.back() + rng.normal());
    }
    text += "pearson " + numbers(x) + "|" + numbers(y) + "\n";
    pairs.emplace_back(x, y);
  }
  write_file(dir / "data.txt", text);
  const testing_support::CommandResult r =
      testing_support::run_python_script(dir / "check.py", kScript, {dir / "data.txt"});
  ASSERT_EQ(r.exit_code, 0) << r.err;

  std::istringstream out(r.out);
  for (std::size_t set = 0; set < anovas.size(); ++set) {
    double f = 0, p = 0, rho = 0, rho_p = 0, low = 0, high = 0;
    out >> f >> p >> rho >> rho_p >> low >> high;
    ASSERT_TRUE(out) << r.out;
    const Anova anova = one_way_anova(anovas[set]);
    EXPECT_NEAR(anova.f, f, 1e-11 * f) << set;
    EXPECT_NEAR(anova.p, p, 1e-12 + 1e-11 * p) << set;
    const Correlation c = pearson_correlation(pairs[set].first, pairs[set].second, 0.95);
    EXPECT_NEAR(c.r, rho, 1e-11 * std::abs(rho)) << set;
    EXPECT_NEAR(c.p, rho_p, 1e-12 + 1e-11 * rho_p) << set;
    EXPECT_NEAR(c.low, low, 1e-12) << set;
    EXPECT_NEAR(c.high, high, 1e-12) << set;
  }
}

}  // namespace
}  // namespace lasyn
