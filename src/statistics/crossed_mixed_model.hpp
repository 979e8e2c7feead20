#pragma once

#include <Eigen/Dense>
#include <vector>

namespace lasyn {

// A linear mixed model with two crossed random intercepts,
//   y = X beta + Z1 u1 + Z2 u2 + e,  u1 ~ N(0, s1^2 I), u2 ~ N(0, s2^2 I), e ~ N(0, s^2 I),
// such as score ~ condition + (1 | participant) + (1 | video). level1[i] / level2[i] is row
// i's level (0-based) of the first / second grouping factor.
struct CrossedMixedModelData {
  Eigen::VectorXd y;
  Eigen::MatrixXd x;  // fixed effects; full column rank
  std::vector<int> level1, level2;
  int levels1 = 0, levels2 = 0;
};

struct CrossedMixedModelFit {
  Eigen::VectorXd beta;
  Eigen::MatrixXd beta_covariance;  // (X' V^-1 X)^-1 at the estimated variances
  double variance1 = 0, variance2 = 0, residual_variance = 0;
  double reml_log_likelihood = 0;
  int evaluations = 0;  // of the REML criterion, by the optimiser
  bool converged = false;
};

// Fits by restricted maximum likelihood (REML), profiling out beta and s^2 and optimising the
// two variance ratios s1^2 / s^2 and s2^2 / s^2 (either may reach 0, exactly). The work per
// evaluation grows with the pairs of levels that share a row and the smaller factor's levels
// cubed, never with levels1 x levels2, so that a study's ~800 random effects fit in
// milliseconds. reml_log_likelihood is statsmodels' MixedLM llf for a REML fit (-1/2 lme4's
// REML criterion). Levels no row uses change nothing; a factor with a single level in use
// gets variance 0 (it cannot be told from the intercept). Where the design cannot separate two
// components (every video rated once), the split between them is arbitrary, though
// deterministic: the same input gives the same result, bit for bit. Throws Error for
// inconsistent sizes, a level out of range, values that are not finite, no residual degrees
// of freedom, a rank-deficient X, and data without residual variance (fitted exactly by X, or
// by X and the random effects).
CrossedMixedModelFit fit_crossed_mixed_model(const CrossedMixedModelData& data);

}  // namespace lasyn
