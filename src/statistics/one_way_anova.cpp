#include "statistics/one_way_anova.hpp"

#include <boost/math/distributions/fisher_f.hpp>
#include <limits>
#include <numeric>

#include "core/error.hpp"

namespace lasyn {

namespace {

double mean_of(const std::vector<double>& values) {
  return std::accumulate(values.begin(), values.end(), 0.0) / double(values.size());
}

}  // namespace

Anova one_way_anova(const std::vector<std::vector<double>>& groups) {
  if (groups.size() < 2) throw Error("one-way ANOVA: needs at least two groups");
  std::size_t total = 0;
  double sum = 0;
  for (const auto& group : groups) {
    if (group.empty()) throw Error("one-way ANOVA: a group is empty");
    total += group.size();
    sum += std::accumulate(group.begin(), group.end(), 0.0);
  }
  Anova anova;
  anova.df_between = int(groups.size()) - 1;
  anova.df_within = int(total - groups.size());
  if (anova.df_within < 1) throw Error("one-way ANOVA: no degrees of freedom within the groups");
  const double grand_mean = sum / double(total);
  for (const auto& group : groups) {
    const double mean = mean_of(group);
    anova.ss_between += double(group.size()) * (mean - grand_mean) * (mean - grand_mean);
    for (double value : group) anova.ss_within += (value - mean) * (value - mean);
  }
  anova.ms_within = anova.ss_within / anova.df_within;
  const double ms_between = anova.ss_between / anova.df_between;
  if (anova.ms_within > 0) {
    anova.f = ms_between / anova.ms_within;
    const boost::math::fisher_f_distribution<double> f(anova.df_between, anova.df_within);
    anova.p = boost::math::cdf(boost::math::complement(f, anova.f));
  } else {
    // No variance within: any difference between the means is certain, none is no evidence.
    anova.f = ms_between > 0 ? std::numeric_limits<double>::infinity() : 0;
    anova.p = ms_between > 0 ? 0 : 1;
  }
  return anova;
}

}  // namespace lasyn
