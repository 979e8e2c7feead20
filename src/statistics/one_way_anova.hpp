#pragma once

#include <vector>

namespace lasyn {

// One-way analysis of variance of k groups of observations (their sizes may differ).
struct Anova {
  int df_between = 0, df_within = 0;
  double ss_between = 0, ss_within = 0;
  double ms_within = 0;  // the pooled error variance Tukey's HSD uses
  double f = 0, p = 0;
};

// Throws Error for fewer than two groups, an empty group, or no degrees of freedom within.
Anova one_way_anova(const std::vector<std::vector<double>>& groups);

}  // namespace lasyn
