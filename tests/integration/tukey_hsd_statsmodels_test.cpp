// tukey_hsd against statsmodels' pairwise_tukeyhsd on 125 random unbalanced data sets (2 to 6
// groups of 3 to 60, some with no differences, some with large ones), at the 95% and 99%
// levels: every pair's meandiff, interval, adjusted p-value and rejection. statsmodels 0.13
// takes its critical values and p-values from scipy.stats.studentized_range (ppf and sf;
// multicomp.py imports it when scipy has it), so this checks our pairs, our standard errors
// and our distribution against theirs together.
//
// Reached (statsmodels 0.13.5, scipy 1.10): meandiffs identical, interval ends within 3e-12,
// p-values within 1e-13 absolute; the test asserts 1e-12, 1e-10 (both scaled by 1 + |meandiff|)
// and 1e-11. A rejection is compared unless p lies within 1e-9 of the level, where the two
// sides' rounding could decide it differently (no pair did). About 14 s of CPU, mostly scipy's.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "core/files.hpp"
#include "core/rng.hpp"
#include "statistics/pairwise_comparison.hpp"
#include "tests/support/command.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {
using testing_support::missing_python_modules;
using testing_support::oracle_missing;
using testing_support::run_command;
using testing_support::ScratchDir;

using Groups = std::vector<std::vector<double>>;

// One data set a line: group labels, a tab, the values. For each and each level it prints one
// line per pair: meandiff, lower, upper, p-adj, reject. Data sets share (k, df) in fives, and
// scipy's quantile takes a second or so, so its answers are remembered (as are the p-values,
// which both levels ask for): the same scipy numbers, fetched once.
constexpr const char* kScript = R"(
import sys
import numpy as np
from statsmodels.sandbox.stats import multicomp
from statsmodels.stats.multicomp import pairwise_tukeyhsd

class Remembered:
    def __init__(self, distribution):
        self.distribution, self.answers = distribution, {}
    def ask(self, name, x, k, df):
        key = (name, np.asarray(x).tobytes(), k, float(df))
        if key not in self.answers:
            self.answers[key] = getattr(self.distribution, name)(x, k, df)
        return self.answers[key]
    def ppf(self, p, k, df): return self.ask("ppf", p, k, df)
    def sf(self, q, k, df): return self.ask("sf", q, k, df)

multicomp.studentized_range = Remembered(multicomp.studentized_range)
for line in open(sys.argv[1]):
    labels, values = line.split("\t")
    groups = np.array(labels.split(), dtype=int)
    values = np.array(values.split(), dtype=float)
    for alpha in (0.05, 0.01):
        r = pairwise_tukeyhsd(values, groups, alpha=alpha)
        for d, (low, high), p, reject in zip(r.meandiffs, r.confint, r.pvalues, r.reject):
            print("%.17g %.17g %.17g %.17g %d" % (d, low, high, p, reject))
)";

std::string number(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", x);
  return text;
}

// 25 shapes (k = 2..6, sizes 3..60) of five data sets each, the sizes shuffled among the
// groups from one set to the next; group means spread by 0, 0.3, 1 or 2 within-group SDs.
std::vector<Groups> data_sets() {
  Rng rng(2024);
  std::vector<Groups> sets;
  for (int shape = 0; shape < 25; ++shape) {
    const int k = 2 + shape % 5;
    std::vector<int> sizes;
    for (int g = 0; g < k; ++g) sizes.push_back(rng.integer(3, 60));
    for (int copy = 0; copy < 5; ++copy) {
      std::rotate(sizes.begin(), sizes.begin() + copy % k, sizes.end());
      const double spread = std::vector<double>{0, 0.3, 1, 2}[rng.integer(0, 3)];
      const double sd = rng.uniform(0.5, 3), offset = rng.uniform(-10, 10);
      Groups groups(k);
      for (int g = 0; g < k; ++g) {
        const double mean = offset + spread * sd * rng.normal();
        for (int i = 0; i < sizes[g]; ++i) groups[g].push_back(rng.normal(mean, sd));
      }
      sets.push_back(groups);
    }
  }
  return sets;
}

std::string data_line(const Groups& groups) {
  std::string labels, values;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    for (const double value : groups[g]) {
      labels += std::to_string(g) + " ";
      values += number(value) + " ";
    }
  }
  return labels + "\t" + values + "\n";
}

TEST(TukeyHsdStatsmodels, EveryPairAgrees) {
  if (oracle_missing(missing_python_modules({"numpy", "scipy", "statsmodels"}))) return;
  const ScratchDir dir("tukey_hsd_statsmodels");
  const std::vector<Groups> sets = data_sets();
  std::string text;
  for (const Groups& groups : sets) text += data_line(groups);
  write_file(dir / "data.txt", text);
  const testing_support::CommandResult r =
      testing_support::run_python_script(dir / "check.py", kScript, {dir / "data.txt"});
  ASSERT_EQ(r.exit_code, 0) << r.err;

  std::istringstream out(r.out);
  double worst_difference = 0, worst_end = 0, worst_p = 0;
  int rejected = 0, kept = 0, undecided = 0;
  for (std::size_t set = 0; set < sets.size(); ++set) {
    for (const double confidence : {0.95, 0.99}) {
      for (const PairComparison& pair : tukey_hsd(sets[set], confidence)) {
        double difference = 0, low = 0, high = 0, p = 0;
        int reject = 0;
        out >> difference >> low >> high >> p >> reject;
        ASSERT_TRUE(out) << r.out;
        const std::string where = "set " + std::to_string(set) + ", pair " +
                                  std::to_string(pair.a) + "-" + std::to_string(pair.b) +
                                  ", confidence " + number(confidence);
        const double scale = 1 + std::abs(difference);
        EXPECT_NEAR(pair.difference, difference, 1e-12 * scale) << where;
        EXPECT_NEAR(pair.low, low, 1e-10 * scale) << where;
        EXPECT_NEAR(pair.high, high, 1e-10 * scale) << where;
        EXPECT_NEAR(pair.p_adjusted, p, 1e-11) << where;
        if (std::abs(p - (1 - confidence)) > 1e-9) {
          EXPECT_EQ(pair.significant, reject == 1) << where << ", p " << p;
        } else {
          ++undecided;
        }
        (reject ? rejected : kept) += 1;
        worst_difference = std::max(worst_difference, std::abs(pair.difference - difference));
        worst_end = std::max({worst_end, std::abs(pair.low - low), std::abs(pair.high - high)});
        worst_p = std::max(worst_p, std::abs(pair.p_adjusted - p));
      }
    }
  }
  std::printf(
      "%zu data sets: %d pairs rejected, %d not (%d too close to call); |meandiff| <= %.3g, "
      "|interval ends| <= %.3g, |p-adj| <= %.3g\n",
      sets.size(), rejected, kept, undecided, worst_difference, worst_end, worst_p);
  EXPECT_GT(rejected, 50);
  EXPECT_GT(kept, 50);
}

}  // namespace
}  // namespace lasyn
