#pragma once

#include <vector>

namespace lasyn {

// Pearson's r between paired samples, with its confidence interval through Fisher's z
// (tanh(atanh r -+ z_(1-a/2) / sqrt(n - 3))) and the two-sided p-value of r = 0 (t with n - 2
// degrees of freedom). The interval is NaN when n < 4; r is NaN when either sample is constant.
struct Correlation {
  int n = 0;
  double r = 0, low = 0, high = 0, p = 0;
};

// Throws Error when the samples' lengths differ or n < 3.
Correlation pearson_correlation(const std::vector<double>& x, const std::vector<double>& y,
                                double confidence);

}  // namespace lasyn
