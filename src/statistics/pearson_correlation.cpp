#include "statistics/pearson_correlation.hpp"

#include <algorithm>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/error.hpp"

namespace lasyn {

Correlation pearson_correlation(const std::vector<double>& x, const std::vector<double>& y,
                                double confidence) {
  if (x.size() != y.size()) throw Error("Pearson correlation: the samples' lengths differ");
  if (x.size() < 3) throw Error("Pearson correlation: needs at least three pairs");
  if (!(confidence > 0 && confidence < 1))
    throw Error("Pearson correlation: the confidence must lie in (0, 1)");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Correlation c;
  c.n = int(x.size());
  const double mean_x = std::accumulate(x.begin(), x.end(), 0.0) / c.n;
  const double mean_y = std::accumulate(y.begin(), y.end(), 0.0) / c.n;
  double sxx = 0, syy = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxx += (x[i] - mean_x) * (x[i] - mean_x);
    syy += (y[i] - mean_y) * (y[i] - mean_y);
    sxy += (x[i] - mean_x) * (y[i] - mean_y);
  }
  if (sxx == 0 || syy == 0) return {c.n, nan, nan, nan, nan};
  // Rounding can carry |r| a hair past 1 for exactly linear samples.
  c.r = std::clamp(sxy / std::sqrt(sxx * syy), -1.0, 1.0);
  const int df = c.n - 2;
  if (std::abs(c.r) == 1) {
    c.p = 0;
  } else {
    const double t = c.r * std::sqrt(df / (1 - c.r * c.r));
    c.p = 2 * boost::math::cdf(boost::math::complement(boost::math::students_t(df), std::abs(t)));
  }
  if (c.n < 4) {
    c.low = c.high = nan;
  } else {
    const double z = boost::math::quantile(boost::math::normal(), (1 + confidence) / 2);
    const double spread = z / std::sqrt(c.n - 3.0);
    c.low = std::tanh(std::atanh(c.r) - spread);
    c.high = std::tanh(std::atanh(c.r) + spread);
  }
  return c;
}

}  // namespace lasyn
