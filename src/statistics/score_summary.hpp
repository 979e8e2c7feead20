#pragma once

#include <vector>

namespace lasyn {

// The mean opinion score of a sample of ratings on a bounded scale, with two confidence
// intervals: Student's t, which can cross the scale's bounds for small or skewed samples,
// and one that cannot (Clopper-Pearson on the scores mapped to [0, 1], as Hossfeld et al.
// recommend for MOS values).
struct ScoreSummary {
  int n = 0;
  double mean = 0, sd = 0, se = 0;  // sd with n - 1; sd and se are 0 when n < 2
  double t_low = 0, t_high = 0;     // Student t interval; NaN when n < 2
  double bounded_low = 0, bounded_high = 0;
};

// Throws Error for an empty sample, a score outside [scale_min, scale_max] or a confidence
// outside (0, 1).
ScoreSummary summarize_scores(const std::vector<double>& scores, double confidence,
                              double scale_min, double scale_max);

}  // namespace lasyn
