#include "statistics/score_summary.hpp"

#include <algorithm>
#include <boost/math/distributions/students_t.hpp>
#include <boost/math/special_functions/beta.hpp>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/error.hpp"

namespace lasyn {

namespace {

// Clopper-Pearson's interval for x "successes" in n trials, x = n times the mean mapped to
// [0, 1] (Hossfeld et al.: a rating on a bounded scale as a fraction of a success), where x
// need not be a whole number: the beta quantiles take it as it is.
std::pair<double, double> clopper_pearson(double x, double n, double alpha) {
  const double low = x <= 0 ? 0 : boost::math::ibeta_inv(x, n - x + 1, alpha / 2);
  const double high = x >= n ? 1 : boost::math::ibeta_inv(x + 1, n - x, 1 - alpha / 2);
  return {low, high};
}

}  // namespace

ScoreSummary summarize_scores(const std::vector<double>& scores, double confidence,
                              double scale_min, double scale_max) {
  if (scores.empty()) throw Error("score summary: no scores");
  if (!(confidence > 0 && confidence < 1))
    throw Error("score summary: the confidence must lie in (0, 1)");
  if (!(scale_min < scale_max)) throw Error("score summary: the scale is empty");
  for (const double score : scores) {
    if (!(score >= scale_min && score <= scale_max))
      throw Error("score summary: a score lies outside the scale");
  }
  ScoreSummary s;
  s.n = int(scores.size());
  s.mean = std::accumulate(scores.begin(), scores.end(), 0.0) / s.n;
  if (s.n >= 2) {
    double squares = 0;
    for (const double score : scores) squares += (score - s.mean) * (score - s.mean);
    s.sd = std::sqrt(squares / (s.n - 1));
    s.se = s.sd / std::sqrt(double(s.n));
    const double t = boost::math::quantile(boost::math::students_t(s.n - 1), (1 + confidence) / 2);
    s.t_low = s.mean - t * s.se;
    s.t_high = s.mean + t * s.se;
  } else {
    s.t_low = s.t_high = std::numeric_limits<double>::quiet_NaN();
  }
  const double range = scale_max - scale_min;
  const double successes = std::clamp(s.n * (s.mean - scale_min) / range, 0.0, double(s.n));
  const auto [low, high] = clopper_pearson(successes, s.n, 1 - confidence);
  s.bounded_low = scale_min + low * range;
  s.bounded_high = scale_min + high * range;
  return s;
}

}  // namespace lasyn
