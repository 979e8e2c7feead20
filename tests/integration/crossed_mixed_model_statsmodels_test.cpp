// fit_crossed_mixed_model against statsmodels' MixedLM (REML, crossed random intercepts as
// variance components of a single group) on rating-like data: integer scores 0..4, each
// participant rating 27 of the videos, 4 conditions in cell-means coding.
//
// statsmodels also scores our estimates with its own loglike(): the two REML log-likelihood
// formulas must agree to 1e-9 relative, and our maximum must be at least statsmodels' - 1e-6.
// Where statsmodels converges (BFGS, gtol 1e-10), the two reach the same optimum: the fixed
// effects agree to about 1e-9, the three variances to 3e-7 relative and the log-likelihoods
// to 1e-12, asserted to 1e-5 relative (1e-9 for the log-likelihood). statsmodels' standard
// errors come from the inverse of its full Hessian, in which the fixed and the variance
// parameters are coupled off the balanced case, whereas ours are s^2 (X'H^-1 X)^-1 (as lme4's
// are): they differ by up to 1e-3 relative, asserted to 2e-3. Near the boundary (a participant
// SD of 0.05) statsmodels stops unconverged, 16 log-likelihood units below our maximum; there
// only the likelihoods are compared. The four fits take statsmodels about 20 s of CPU.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "core/files.hpp"
#include "core/rng.hpp"
#include "statistics/crossed_mixed_model.hpp"
#include "tests/support/command.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {
using testing_support::missing_python_modules;
using testing_support::oracle_missing;
using testing_support::run_command;
using testing_support::ScratchDir;

// Reads the ratings and our two variance ratios; prints statsmodels' fixed effects, their
// standard errors, the participant, video and residual variances, its REML log-likelihood,
// whether it converged, and its log-likelihood at our ratios.
constexpr const char* kScript = R"py(
import sys, warnings
import numpy as np, pandas as pd
import statsmodels.api as sm
from statsmodels.regression.mixed_linear_model import MixedLMParams

df = pd.read_csv(sys.argv[1])
ratios = np.loadtxt(sys.argv[2])
model = sm.MixedLM.from_formula(
    "score ~ 0 + C(condition)", groups=np.ones(len(df)), re_formula="0", data=df,
    vc_formula={"participant": "0 + C(participant)", "video": "0 + C(video)"})
assert model.exog_vc.names == ["participant", "video"], model.exog_vc.names
with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    r = model.fit(reml=True, method=["bfgs"], gtol=1e-10)
ours = MixedLMParams.from_components(fe_params=np.zeros(model.k_fe), cov_re=np.zeros((0, 0)),
                                     vcomp=ratios)
values = list(r.fe_params) + list(r.bse_fe) + list(r.vcomp) + [r.scale, r.llf, int(r.converged),
         model.loglike(ours, profile_fe=True)]
print(" ".join("%.17g" % v for v in values))
)py";

struct Design {
  int participants, videos;
  double sd1, sd2;
  std::uint64_t seed;
  bool statsmodels_converges = true;  // false: it may stop short, and does (0.13.5)
};

// Scores round(condition mean + u1 + u2 + e) clipped to 0..4; each participant rates 27
// distinct videos, a video's condition its index modulo 4.
CrossedMixedModelData ratings(const Design& d) {
  Rng rng(d.seed);
  const double means[4] = {2.6, 2.0, 2.3, 1.7};
  std::vector<double> u2(d.videos);
  for (double& u : u2) u = d.sd2 * rng.normal();
  CrossedMixedModelData data;
  data.levels1 = d.participants;
  data.levels2 = d.videos;
  const int per = 27, n = d.participants * per;
  data.x = Eigen::MatrixXd::Zero(n, 4);
  data.y.resize(n);
  std::vector<int> pool(d.videos);
  for (int p = 0, i = 0; p < d.participants; ++p) {
    const double u1 = d.sd1 * rng.normal();
    for (int v = 0; v < d.videos; ++v) pool[v] = v;
    for (int k = 0; k < per; ++k, ++i) {
      std::swap(pool[k], pool[rng.integer(k, d.videos - 1)]);
      const int video = pool[k];
      data.level1.push_back(p);
      data.level2.push_back(video);
      data.x(i, video % 4) = 1;
      data.y[i] =
          std::clamp(std::round(means[video % 4] + u1 + u2[video] + 0.8 * rng.normal()), 0.0, 4.0);
    }
  }
  return data;
}

std::string csv(const CrossedMixedModelData& data) {
  std::string text = "participant,video,condition,score\n";
  for (Eigen::Index i = 0; i < data.y.size(); ++i) {
    Eigen::Index condition;
    data.x.row(i).maxCoeff(&condition);
    text += std::to_string(data.level1[i]) + "," + std::to_string(data.level2[i]) + "," +
            std::to_string(condition) + "," + std::to_string(int(data.y[i])) + "\n";
  }
  return text;
}

struct Statsmodels {
  std::vector<double> beta, se;
  double variance1 = 0, variance2 = 0, residual_variance = 0, llf = 0, llf_of_ours = 0;
  bool converged = false;
};

Statsmodels statsmodels_fit(const ScratchDir& dir, const CrossedMixedModelData& data,
                            const CrossedMixedModelFit& fit) {
  write_file(dir / "ratings.csv", csv(data));
  char ratios[80];
  std::snprintf(ratios, sizeof ratios, "%.17g %.17g\n", fit.variance1 / fit.residual_variance,
                fit.variance2 / fit.residual_variance);
  write_file(dir / "ratios.txt", ratios);
  const testing_support::CommandResult r = testing_support::run_python_script(
      dir / "fit.py", kScript, {dir / "ratings.csv", dir / "ratios.txt"});
  if (r.exit_code != 0) throw std::runtime_error("statsmodels failed: " + r.err);
  std::istringstream out(r.out);
  Statsmodels s;
  s.beta.resize(4);
  s.se.resize(4);
  int converged = 0;
  for (double& b : s.beta) out >> b;
  for (double& e : s.se) out >> e;
  out >> s.variance1 >> s.variance2 >> s.residual_variance >> s.llf >> converged >> s.llf_of_ours;
  if (!out) throw std::runtime_error("statsmodels printed: " + r.out);
  s.converged = converged != 0;
  return s;
}

void expect_relative(double ours, double theirs, double tolerance, const char* what) {
  EXPECT_NEAR(ours, theirs, tolerance * std::abs(theirs)) << what;
}

class CrossedMixedModelStatsmodels : public testing::TestWithParam<Design> {};

TEST_P(CrossedMixedModelStatsmodels, AgreesWithMixedLM) {
  if (oracle_missing(missing_python_modules({"numpy", "pandas", "statsmodels"}))) return;
  const ScratchDir dir("crossed_mixed_model_statsmodels");
  const CrossedMixedModelData data = ratings(GetParam());
  const CrossedMixedModelFit fit = fit_crossed_mixed_model(data);
  ASSERT_TRUE(fit.converged);
  const Statsmodels s = statsmodels_fit(dir, data, fit);
  std::printf("ours: variances %.9f %.9f %.9f, llf %.10f (%d evaluations)\n", fit.variance1,
              fit.variance2, fit.residual_variance, fit.reml_log_likelihood, fit.evaluations);
  std::printf("statsmodels: variances %.9f %.9f %.9f, llf %.10f, converged %d; of ours %.10f\n",
              s.variance1, s.variance2, s.residual_variance, s.llf, int(s.converged),
              s.llf_of_ours);
  EXPECT_NEAR(s.llf_of_ours, fit.reml_log_likelihood, 1e-9 * std::abs(s.llf));
  EXPECT_GE(fit.reml_log_likelihood, s.llf - 1e-6);
  if (!s.converged) {
    EXPECT_FALSE(GetParam().statsmodels_converges);
    return;
  }
  expect_relative(fit.reml_log_likelihood, s.llf, 1e-9, "llf");
  expect_relative(fit.variance1, s.variance1, 1e-5, "participant variance");
  expect_relative(fit.variance2, s.variance2, 1e-5, "video variance");
  expect_relative(fit.residual_variance, s.residual_variance, 1e-5, "residual variance");
  for (int k = 0; k < 4; ++k) {
    expect_relative(fit.beta[k], s.beta[k], 1e-5, "beta");
    expect_relative(std::sqrt(fit.beta_covariance(k, k)), s.se[k], 2e-3, "standard error");
  }
}

INSTANTIATE_TEST_SUITE_P(RatingLike, CrossedMixedModelStatsmodels,
                         testing::Values(Design{30, 150, 0.4, 0.5, 1}, Design{24, 120, 0.3, 0.6, 2},
                                         Design{28, 140, 0.25, 0.45, 3},
                                         Design{30, 150, 0.05, 0.5, 4, false}));

}  // namespace
}  // namespace lasyn
