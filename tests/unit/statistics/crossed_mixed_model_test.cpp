#include "statistics/crossed_mixed_model.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace lasyn {
namespace {

struct Truth {
  Eigen::VectorXd beta;
  double sd1 = 0, sd2 = 0, sd = 0;
};

// Rating-like data without rounding: each participant rates `per_participant` distinct videos
// drawn at random, and a video's condition is its index modulo the number of conditions.
CrossedMixedModelData simulate(int participants, int videos, int per_participant,
                               const Truth& truth, Rng& rng) {
  std::vector<double> u1(participants), u2(videos);
  for (double& u : u1) u = truth.sd1 * rng.normal();
  for (double& u : u2) u = truth.sd2 * rng.normal();
  CrossedMixedModelData data;
  data.levels1 = participants;
  data.levels2 = videos;
  std::vector<double> y;
  for (int p = 0; p < participants; ++p) {
    std::vector<int> pool(videos);
    for (int v = 0; v < videos; ++v) pool[v] = v;
    for (int k = 0; k < per_participant; ++k) {
      std::swap(pool[k], pool[rng.integer(k, videos - 1)]);
      data.level1.push_back(p);
      data.level2.push_back(pool[k]);
    }
  }
  const auto n = Eigen::Index(data.level1.size()), conditions = truth.beta.size();
  data.x = Eigen::MatrixXd::Zero(n, conditions);
  data.y.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto condition = data.level2[i] % conditions;
    data.x(i, condition) = 1;
    data.y[i] =
        truth.beta[condition] + u1[data.level1[i]] + u2[data.level2[i]] + truth.sd * rng.normal();
  }
  return data;
}

Truth ratings_truth() {
  Truth t;
  t.beta = Eigen::Vector4d(2.0, 2.5, 1.5, 3.0);
  t.sd1 = 0.5;
  t.sd2 = 0.6;
  t.sd = 0.8;
  return t;
}

TEST(CrossedMixedModel, RecoversSimulatedComponentsAndEffects) {
  Rng rng(2014);
  const Truth truth = ratings_truth();
  // 300 participants and 600 videos: each variance is estimated to about 10 % (one SD).
  const CrossedMixedModelData data = simulate(300, 600, 60, truth, rng);
  const CrossedMixedModelFit fit = fit_crossed_mixed_model(data);
  ASSERT_TRUE(fit.converged);
  EXPECT_NEAR(fit.variance1, 0.25, 0.25 * 0.3);
  EXPECT_NEAR(fit.variance2, 0.36, 0.36 * 0.3);
  EXPECT_NEAR(fit.residual_variance, 0.64, 0.64 * 0.05);
  for (int k = 0; k < 4; ++k) {
    const double se = std::sqrt(fit.beta_covariance(k, k));
    EXPECT_NEAR(fit.beta[k], truth.beta[k], 4 * se) << k;
    // Each condition mean varies with sd1^2 / 300 + sd2^2 / 150 + ...: about 0.058.
    EXPECT_NEAR(se, 0.058, 0.01) << k;
  }
}

// One rating per cell of a participants x videos table, an intercept for the fixed effects.
CrossedMixedModelData fully_crossed(int a, int b, double sd1, double sd2, double sd, Rng& rng) {
  CrossedMixedModelData data;
  data.levels1 = a;
  data.levels2 = b;
  data.x = Eigen::MatrixXd::Ones(a * b, 1);
  data.y.resize(a * b);
  std::vector<double> u2(b);
  for (double& u : u2) u = sd2 * rng.normal();
  for (int i = 0; i < a; ++i) {
    const double u1 = sd1 * rng.normal();
    for (int j = 0; j < b; ++j) {
      data.level1.push_back(i);
      data.level2.push_back(j);
      data.y[i * b + j] = 3 + u1 + u2[j] + sd * rng.normal();
    }
  }
  return data;
}

// The two-way ANOVA of a fully crossed table: mean squares of the participants, the videos and
// the residual, their degrees of freedom, and the grand mean.
struct TwoWayAnova {
  double ms1 = 0, ms2 = 0, mse = 0, grand = 0;
  int df1 = 0, df2 = 0, dfe = 0;
};

TwoWayAnova two_way_anova(const CrossedMixedModelData& d) {
  const int a = d.levels1, b = d.levels2;
  const Eigen::Map<const Eigen::MatrixXd> table(d.y.data(), b, a);  // column i: participant i
  const Eigen::RowVectorXd mean1 = table.colwise().mean();
  const Eigen::VectorXd mean2 = table.rowwise().mean();
  TwoWayAnova t;
  t.grand = table.mean();
  t.df1 = a - 1;
  t.df2 = b - 1;
  t.dfe = (a - 1) * (b - 1);
  t.ms1 = b * (mean1.array() - t.grand).square().sum() / t.df1;
  t.ms2 = a * (mean2.array() - t.grand).square().sum() / t.df2;
  const Eigen::MatrixXd residual =
      (table.colwise() - mean2).rowwise() - (mean1.array() - t.grand).matrix();
  t.mse = residual.squaredNorm() / t.dfe;
  return t;
}

// In a balanced fully crossed design the error contrasts split into the participant, video and
// residual strata, whose expected mean squares are s^2 + b s1^2, s^2 + a s2^2 and s^2; when
// the ANOVA estimators they give are positive, they are the REML estimates, and the REML
// log-likelihood (statsmodels' convention) is
//   -1/2 [(n - 1)(1 + log 2 pi) + sum_k df_k log MS_k + log n].
TEST(CrossedMixedModel, BalancedDesignGivesTheAnovaEstimates) {
  Rng rng(7);
  const int a = 12, b = 30, n = a * b;
  const CrossedMixedModelData data = fully_crossed(a, b, 0.7, 0.5, 0.6, rng);
  const TwoWayAnova t = two_way_anova(data);
  ASSERT_GT(t.ms1, t.mse);
  ASSERT_GT(t.ms2, t.mse);
  const CrossedMixedModelFit fit = fit_crossed_mixed_model(data);
  ASSERT_TRUE(fit.converged);
  EXPECT_NEAR(fit.residual_variance, t.mse, 1e-6 * t.mse);
  EXPECT_NEAR(fit.variance1, (t.ms1 - t.mse) / b, 1e-6 * fit.variance1);
  EXPECT_NEAR(fit.variance2, (t.ms2 - t.mse) / a, 1e-6 * fit.variance2);
  EXPECT_NEAR(fit.beta[0], t.grand, 1e-9);
  const double beta_variance = (t.ms1 + t.ms2 - t.mse) / n;
  EXPECT_NEAR(fit.beta_covariance(0, 0), beta_variance, 1e-6 * beta_variance);
  const double llf =
      -0.5 * ((n - 1) * (1 + std::log(2 * std::numbers::pi)) + t.df1 * std::log(t.ms1) +
              t.df2 * std::log(t.ms2) + t.dfe * std::log(t.mse) + std::log(double(n)));
  EXPECT_NEAR(fit.reml_log_likelihood, llf, 1e-9 * std::abs(llf));
}

// With the participants' mean square below the residual one, REML puts s1^2 on the boundary;
// the participant stratum then pools with the residual, s^2 = (SS1 + SSE) / (df1 + dfe).
TEST(CrossedMixedModel, NegativeAnovaEstimateGivesAZeroVariance) {
  Rng rng(8);
  const int a = 12, b = 30;
  CrossedMixedModelData data = fully_crossed(a, b, 0, 0.5, 0.6, rng);
  // Shrinking each participant's deviation from the grand mean scales SS1 alone, by 0.01.
  const TwoWayAnova before = two_way_anova(data);
  for (int i = 0; i < a; ++i) {
    const double mean = data.y.segment(i * b, b).mean();
    data.y.segment(i * b, b).array() -= 0.9 * (mean - before.grand);
  }
  const TwoWayAnova t = two_way_anova(data);
  ASSERT_LT(t.ms1, t.mse);
  const double pooled = (t.df1 * t.ms1 + t.dfe * t.mse) / (t.df1 + t.dfe);
  ASSERT_GT(t.ms2, pooled);
  const CrossedMixedModelFit fit = fit_crossed_mixed_model(data);
  ASSERT_TRUE(fit.converged);
  EXPECT_EQ(fit.variance1, 0);
  EXPECT_NEAR(fit.residual_variance, pooled, 1e-6 * pooled);
  EXPECT_NEAR(fit.variance2, (t.ms2 - pooled) / a, 1e-6 * fit.variance2);
}

TEST(CrossedMixedModel, NoParticipantEffectGivesAVarianceNearZero) {
  Rng rng(9);
  Truth truth = ratings_truth();
  truth.sd1 = 0;
  const CrossedMixedModelFit fit = fit_crossed_mixed_model(simulate(46, 760, 27, truth, rng));
  ASSERT_TRUE(fit.converged);
  // Its standard error is about 0.007 here.
  EXPECT_LT(fit.variance1, 0.03);
  EXPECT_NEAR(fit.variance2 + fit.residual_variance, 1.0, 0.15);
}

// Videos rated r times each by a participant factor with one level: the one-way random-effects
// ANOVA, s^2 = MSW and s2^2 = (MSB - MSW) / r.
TEST(CrossedMixedModel, SingleLevelFactorHasNoVariance) {
  Rng rng(10);
  const int videos = 40, r = 5;
  CrossedMixedModelData data;
  data.levels1 = 1;
  data.levels2 = videos;
  data.x = Eigen::MatrixXd::Ones(videos * r, 1);
  data.y.resize(videos * r);
  for (int v = 0; v < videos; ++v) {
    const double u = 0.8 * rng.normal();
    for (int k = 0; k < r; ++k) {
      data.level1.push_back(0);
      data.level2.push_back(v);
      data.y[v * r + k] = 1 + u + 0.5 * rng.normal();
    }
  }
  const Eigen::Map<const Eigen::MatrixXd> table(data.y.data(), r, videos);
  const Eigen::RowVectorXd means = table.colwise().mean();
  const double msw = (table.rowwise() - means).squaredNorm() / (videos * (r - 1));
  const double msb = r * (means.array() - table.mean()).square().sum() / (videos - 1);
  const CrossedMixedModelFit fit = fit_crossed_mixed_model(data);
  ASSERT_TRUE(fit.converged);
  EXPECT_EQ(fit.variance1, 0);
  EXPECT_NEAR(fit.residual_variance, msw, 1e-6 * msw);
  EXPECT_NEAR(fit.variance2, (msb - msw) / r, 1e-6 * fit.variance2);
}

// The profiled REML log-likelihood of variance ratios, computed densely from V:
// -1/2 [log|H| + log|X'H^-1 X| + (n - p)(1 + log(2 pi s^2))], H = V / s^2.
struct DenseReml {
  double log_likelihood = 0, residual_variance = 0;
  Eigen::VectorXd beta;
  Eigen::MatrixXd beta_covariance;
};

DenseReml dense_reml(const CrossedMixedModelData& d, double ratio1, double ratio2) {
  const auto n = d.y.size(), p = d.x.cols();
  Eigen::MatrixXd h = Eigen::MatrixXd::Identity(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      h(i, j) += ratio1 * (d.level1[i] == d.level1[j]) + ratio2 * (d.level2[i] == d.level2[j]);
  const Eigen::LLT<Eigen::MatrixXd> llt(h);
  const Eigen::MatrixXd hx = llt.solve(d.x);
  const Eigen::MatrixXd xhx = d.x.transpose() * hx;
  DenseReml r;
  r.beta = xhx.ldlt().solve(hx.transpose() * d.y);
  const Eigen::VectorXd e = d.y - d.x * r.beta;
  r.residual_variance = e.dot(llt.solve(e)) / double(n - p);
  r.beta_covariance = r.residual_variance * xhx.inverse();
  const double log_det_h = 2 * Eigen::MatrixXd(llt.matrixL()).diagonal().array().log().sum();
  r.log_likelihood =
      -0.5 * (log_det_h + std::log(xhx.determinant()) +
              double(n - p) * (1 + std::log(2 * std::numbers::pi * r.residual_variance)));
  return r;
}

TEST(CrossedMixedModel, MaximisesTheDenseRemlLikelihood) {
  Rng rng(11);
  const CrossedMixedModelData data = simulate(20, 60, 12, ratings_truth(), rng);
  const CrossedMixedModelFit fit = fit_crossed_mixed_model(data);
  ASSERT_TRUE(fit.converged);
  const double ratio1 = fit.variance1 / fit.residual_variance;
  const double ratio2 = fit.variance2 / fit.residual_variance;
  const DenseReml dense = dense_reml(data, ratio1, ratio2);
  EXPECT_NEAR(fit.reml_log_likelihood, dense.log_likelihood,
              1e-10 * std::abs(dense.log_likelihood));
  EXPECT_NEAR(fit.residual_variance, dense.residual_variance, 1e-10);
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(fit.beta[k], dense.beta[k], 1e-10);
    for (int l = 0; l < 4; ++l)
      EXPECT_NEAR(fit.beta_covariance(k, l), dense.beta_covariance(k, l), 1e-12);
  }
  // Moving either ratio by 1 % in either direction loses likelihood.
  for (const double f : {0.99, 1.01}) {
    EXPECT_LT(dense_reml(data, f * ratio1, ratio2).log_likelihood, fit.reml_log_likelihood);
    EXPECT_LT(dense_reml(data, ratio1, f * ratio2).log_likelihood, fit.reml_log_likelihood);
  }
}

TEST(CrossedMixedModel, UnusedLevelsChangeNothing) {
  Rng rng(12);
  const CrossedMixedModelData data = simulate(30, 100, 10, ratings_truth(), rng);
  CrossedMixedModelData gaps = data;
  gaps.levels1 = 2 * data.levels1 + 2;
  gaps.levels2 = data.levels2 + 5;
  for (int& l : gaps.level1) l = 2 * l + 1;
  for (int& l : gaps.level2) l += 3;
  const CrossedMixedModelFit a = fit_crossed_mixed_model(data), b = fit_crossed_mixed_model(gaps);
  // Rounding differs, and so the simplex's path: the two agree to its tolerance.
  EXPECT_NEAR(a.variance1, b.variance1, 1e-6 * a.variance1);
  EXPECT_NEAR(a.variance2, b.variance2, 1e-6 * a.variance2);
  EXPECT_NEAR(a.residual_variance, b.residual_variance, 1e-6 * a.residual_variance);
  EXPECT_NEAR(a.reml_log_likelihood, b.reml_log_likelihood, 1e-9);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(a.beta[k], b.beta[k], 1e-7);
}

// The factor with more levels is eliminated analytically whichever it is.
TEST(CrossedMixedModel, SwappingTheFactorsSwapsTheVariances) {
  Rng rng(13);
  const CrossedMixedModelData data = simulate(40, 150, 20, ratings_truth(), rng);
  CrossedMixedModelData swapped = data;
  std::swap(swapped.level1, swapped.level2);
  std::swap(swapped.levels1, swapped.levels2);
  const CrossedMixedModelFit a = fit_crossed_mixed_model(data);
  const CrossedMixedModelFit b = fit_crossed_mixed_model(swapped);
  EXPECT_NEAR(a.variance1, b.variance2, 1e-6 * a.variance1);
  EXPECT_NEAR(a.variance2, b.variance1, 1e-6 * a.variance2);
  EXPECT_NEAR(a.residual_variance, b.residual_variance, 1e-6 * a.residual_variance);
  EXPECT_NEAR(a.reml_log_likelihood, b.reml_log_likelihood, 1e-9 * std::abs(a.reml_log_likelihood));
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(a.beta[k], b.beta[k], 1e-7);
}

TEST(CrossedMixedModel, SameInputSameBytes) {
  Rng rng(14);
  const CrossedMixedModelData data = simulate(30, 100, 10, ratings_truth(), rng);
  const CrossedMixedModelFit a = fit_crossed_mixed_model(data), b = fit_crossed_mixed_model(data);
  EXPECT_EQ(std::memcmp(a.beta.data(), b.beta.data(), 4 * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(a.beta_covariance.data(), b.beta_covariance.data(), 16 * sizeof(double)),
            0);
  EXPECT_EQ(std::memcmp(&a.variance1, &b.variance1, sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(&a.variance2, &b.variance2, sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(&a.reml_log_likelihood, &b.reml_log_likelihood, sizeof(double)), 0);
  EXPECT_EQ(a.evaluations, b.evaluations);
}

CrossedMixedModelData small_data() {
  Rng rng(15);
  return simulate(10, 40, 8, ratings_truth(), rng);
}

TEST(CrossedMixedModel, RejectsInconsistentSizes) {
  CrossedMixedModelData d = small_data();
  d.y.conservativeResize(d.y.size() - 1);
  EXPECT_THROW(fit_crossed_mixed_model(d), Error);
  d = small_data();
  d.level2.pop_back();
  EXPECT_THROW(fit_crossed_mixed_model(d), Error);
  d = small_data();
  d.level1[3] = d.levels1;
  EXPECT_THROW(fit_crossed_mixed_model(d), Error);
  d = small_data();
  d.level2[0] = -1;
  EXPECT_THROW(fit_crossed_mixed_model(d), Error);
  d = small_data();
  d.levels1 = 0;
  EXPECT_THROW(fit_crossed_mixed_model(d), Error);
  d = small_data();
  d.y[5] = std::nan("");
  EXPECT_THROW(fit_crossed_mixed_model(d), Error);
  d = small_data();
  d.x = d.x.topRows(4).eval();
  d.y = d.y.head(4).eval();
  d.level1.resize(4);
  d.level2.resize(4);
  EXPECT_THROW(fit_crossed_mixed_model(d), Error);  // no residual degrees of freedom
}

TEST(CrossedMixedModel, RejectsARankDeficientX) {
  CrossedMixedModelData d = small_data();
  d.x.col(2).setZero();  // a condition nobody rated
  EXPECT_THROW(fit_crossed_mixed_model(d), Error);
  d = small_data();
  d.x.conservativeResize(Eigen::NoChange, 5);
  d.x.col(4) = d.x.col(0) + d.x.col(1);
  EXPECT_THROW(fit_crossed_mixed_model(d), Error);
}

TEST(CrossedMixedModel, RejectsDataWithoutResidualVariance) {
  CrossedMixedModelData d = small_data();
  d.y = d.x * Eigen::Vector4d(1, 2, 3, 4);
  EXPECT_THROW(fit_crossed_mixed_model(d), Error);
  Truth exact = ratings_truth();
  exact.sd = 0;
  Rng rng(16);
  EXPECT_THROW(fit_crossed_mixed_model(simulate(20, 60, 12, exact, rng)), Error);
}

}  // namespace
}  // namespace lasyn
