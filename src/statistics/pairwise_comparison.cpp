#include "statistics/pairwise_comparison.hpp"

#include <cmath>
#include <map>
#include <mutex>
#include <numeric>
#include <tuple>

#include "core/error.hpp"
#include "statistics/one_way_anova.hpp"
#include "statistics/studentized_range.hpp"

namespace lasyn {

namespace {

// A standard error of 0 (samples without variance) makes any difference certain and none no
// evidence at all.
double p_adjusted(double difference, double se, int k, double df) {
  if (se == 0) return difference == 0 ? 1 : 0;
  return studentized_range_upper_tail(std::sqrt(2.0) * std::abs(difference) / se, k, df);
}

// q_(confidence, k, df) / sqrt(2), remembered: it depends on those three alone, a power
// simulation asks for the same few thousands of times, and one costs as much as all else a
// replicate's tests do.
double critical_value(double confidence, int k, double df) {
  static std::mutex mutex;
  static std::map<std::tuple<double, int, double>, double> known;
  const auto key = std::tuple(confidence, k, df);
  {
    const std::lock_guard lock(mutex);
    if (const auto it = known.find(key); it != known.end()) return it->second;
  }
  const double critical = studentized_range_quantile(confidence, k, df) / std::sqrt(2.0);
  const std::lock_guard lock(mutex);
  return known.emplace(key, critical).first->second;
}

}  // namespace

std::vector<PairComparison> tukey_adjusted_pairs(const std::vector<double>& estimates,
                                                 const std::vector<double>& se, double df,
                                                 double confidence) {
  const int k = int(estimates.size());
  if (k < 2) throw Error("Tukey adjustment: needs at least two estimates");
  if (se.size() != std::size_t(k * (k - 1) / 2))
    throw Error("Tukey adjustment: needs one standard error for each of the k (k - 1) / 2 pairs");
  if (!(confidence > 0 && confidence < 1))
    throw Error("Tukey adjustment: the confidence must lie in (0, 1)");
  const double critical = critical_value(confidence, k, df);
  std::vector<PairComparison> pairs;
  for (int a = 0; a < k; ++a) {
    for (int b = a + 1; b < k; ++b) {
      PairComparison pair;
      pair.a = a;
      pair.b = b;
      pair.difference = estimates[b] - estimates[a];
      pair.se = se[pairs.size()];
      if (!(pair.se >= 0)) throw Error("Tukey adjustment: a standard error is negative or NaN");
      pair.low = pair.difference - critical * pair.se;
      pair.high = pair.difference + critical * pair.se;
      pair.p_adjusted = p_adjusted(pair.difference, pair.se, k, df);
      pair.significant = pair.p_adjusted < 1 - confidence;
      pairs.push_back(pair);
    }
  }
  return pairs;
}

std::vector<PairComparison> tukey_hsd(const std::vector<std::vector<double>>& groups,
                                      double confidence) {
  const Anova anova = one_way_anova(groups);
  std::vector<double> means, se;
  for (const auto& group : groups)
    means.push_back(std::accumulate(group.begin(), group.end(), 0.0) / double(group.size()));
  for (std::size_t a = 0; a < groups.size(); ++a) {
    for (std::size_t b = a + 1; b < groups.size(); ++b)
      se.push_back(std::sqrt(anova.ms_within *
                             (1.0 / double(groups[a].size()) + 1.0 / double(groups[b].size()))));
  }
  return tukey_adjusted_pairs(means, se, anova.df_within, confidence);
}

}  // namespace lasyn
