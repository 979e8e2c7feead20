#pragma once

#include <vector>

namespace lasyn {

// One pair (a < b) of k groups compared with a simultaneous (family-wise) confidence level:
// difference = mean_b - mean_a (statsmodels' meandiff), its simultaneous interval, the
// adjusted p-value and whether the pair differs at that level (p < 1 - confidence).
struct PairComparison {
  int a = 0, b = 0;
  double difference = 0, se = 0, low = 0, high = 0, p_adjusted = 0;
  bool significant = false;
};

// The Tukey adjustment of all k (k - 1) / 2 pairwise differences of k estimates with standard
// errors se_ab and df degrees of freedom (infinite for asymptotic tests): each difference's
// studentized value sqrt(2) |d| / se_ab is referred to the studentized range of k means, its
// interval is d -+ q_(conf, k, df) se_ab / sqrt(2). Pairs come in the order (0,1), (0,2), ...,
// (k-2, k-1). `se` holds se_ab in that order.
std::vector<PairComparison> tukey_adjusted_pairs(const std::vector<double>& estimates,
                                                 const std::vector<double>& se, double df,
                                                 double confidence);

// Tukey's honestly significant difference test (Tukey-Kramer for unequal group sizes):
// se_ab = sqrt(MSE (1/n_a + 1/n_b)) with the one-way ANOVA's pooled MSE and N - k degrees of
// freedom. Throws Error as one_way_anova does.
std::vector<PairComparison> tukey_hsd(const std::vector<std::vector<double>>& groups,
                                      double confidence);

}  // namespace lasyn
