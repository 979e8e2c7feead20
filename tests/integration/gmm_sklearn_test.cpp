// fit_gmm against scikit-learn's GaussianMixture on 4-D data with local optima (four clusters
// for three components): our restarts must reach at least the best
// likelihood of several scikit-learn fits, and scikit-learn and scipy, scoring our parameters,
// must find the same log-likelihood as we do.
#include <gtest/gtest.h>

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "core/files.hpp"
#include "core/rng.hpp"
#include "synth/gmm.hpp"
#include "tests/support/command.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {
using testing_support::missing_python_modules;
using testing_support::oracle_missing;
using testing_support::run_command;

using testing_support::ScratchDir;

// Reads the data and our parameters, fits scikit-learn's mixtures (its two initialisations,
// several seeds each), and prints: the best scikit-learn score, every score, scikit-learn's
// score of our parameters, and scipy's.
constexpr const char* kScript = R"(
import sys
import numpy as np
from scipy.special import logsumexp
from scipy.stats import multivariate_normal
from sklearn.mixture import GaussianMixture

X = np.loadtxt(sys.argv[1])
rows = np.loadtxt(sys.argv[2], ndmin=2)
k, d = rows.shape[0], X.shape[1]
weights = rows[:, 0]
means = rows[:, 1:1 + d]
covariances = rows[:, 1 + d:].reshape(k, d, d)

scores = []
for init in ["kmeans", "k-means++"]:
    for seed in range(4):
        g = GaussianMixture(n_components=k, covariance_type="full", n_init=1, random_state=seed,
                            tol=1e-10, max_iter=2000, reg_covar=1e-9, init_params=init)
        scores.append(g.fit(X).score(X))

ours = GaussianMixture(n_components=k, covariance_type="full")
ours.weights_ = weights
ours.means_ = means
ours.covariances_ = covariances
ours.precisions_cholesky_ = np.array(
    [np.linalg.inv(np.linalg.cholesky(c)).T for c in covariances])
ours.precisions_ = np.array([np.linalg.inv(c) for c in covariances])
log_joint = np.column_stack([np.log(weights[c]) + multivariate_normal(means[c], covariances[c])
                             .logpdf(X) for c in range(k)])
print("%.17g" % max(scores))
print(" ".join("%.17g" % s for s in scores))
print("%.17g" % ours.score(X))
print("%.17g" % logsumexp(log_joint, axis=1).mean())
)";

// Four clusters, two of which a 3-component mixture has to share: which two depends on the
// initialisation, and each choice is a local optimum.
Eigen::MatrixXd hard_data(int rows, Rng& rng) {
  const double means[4][4] = {{0, 0, 0, 0}, {4, 0, 0, 0}, {0, 3.5, 0, 0}, {4, 3.5, 1, 0}};
  const double sds[4] = {1, 1, 0.8, 0.6};
  const double cumulative[3] = {0.3, 0.55, 0.8};
  Eigen::MatrixXd data(rows, 4);
  for (int i = 0; i < rows; ++i) {
    const double u = rng.uniform();
    int c = 0;
    while (c < 3 && u >= cumulative[c]) ++c;
    for (int j = 0; j < 4; ++j) data(i, j) = rng.normal(means[c][j], sds[j]);
  }
  // A rotation mixes the coordinates, so that no covariance is diagonal.
  Eigen::MatrixXd random(4, 4);
  for (Eigen::Index i = 0; i < random.size(); ++i) random(i) = rng.normal();
  const Eigen::MatrixXd rotation = random.householderQr().householderQ();
  return data * rotation;
}

std::string rows_text(const Eigen::MatrixXd& m) {
  std::string text;
  char number[32];
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) {
      std::snprintf(number, sizeof number, "%.17g", m(i, j));
      text += (j ? " " : "") + std::string(number);
    }
    text += "\n";
  }
  return text;
}

// One row per component: weight, mean, covariance (row-major).
Eigen::MatrixXd parameter_rows(const GaussianMixture& model) {
  const int d = model.dimensions();
  Eigen::MatrixXd rows(model.components(), 1 + d + d * d);
  for (int c = 0; c < model.components(); ++c) {
    rows(c, 0) = model.weights[c];
    rows.row(c).segment(1, d) = model.means.row(c);
    for (int i = 0; i < d; ++i) rows.row(c).segment(1 + d + i * d, d) = model.covariances[c].row(i);
  }
  return rows;
}

TEST(GmmSklearn, ReachesScikitLearnsBestAndScoresLikeIt) {
  if (oracle_missing(missing_python_modules({"numpy", "scipy", "sklearn"}))) return;
  const ScratchDir dir("gmm_sklearn");
  Rng rng(12);
  const Eigen::MatrixXd data = hard_data(3000, rng);
  GmmOptions options;
  options.variance_floor = 1e-12;  // scikit-learn has no floor, only reg_covar
  options.tolerance = 1e-12;
  options.max_iterations = 5000;
  const GmmFit fit = fit_gmm(data, options);
  ASSERT_TRUE(fit.converged);
  const double ours = fit.log_likelihood.back();

  write_file(dir / "data.txt", rows_text(data));
  write_file(dir / "model.txt", rows_text(parameter_rows(fit.model)));
  const testing_support::CommandResult r = testing_support::run_python_script(
      dir / "check.py", kScript, {dir / "data.txt", dir / "model.txt"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream out(r.out);
  double best = 0, sklearn_of_ours = 0, scipy_of_ours = 0;
  std::string all;
  out >> best;
  out.ignore();
  std::getline(out, all);
  out >> sklearn_of_ours >> scipy_of_ours;
  ASSERT_TRUE(out) << r.out;

  std::printf("ours %.12f, scikit-learn best %.12f, all: %s\n", ours, best, all.c_str());
  std::printf("our parameters scored by scikit-learn %.17g, by scipy %.17g\n", sklearn_of_ours,
              scipy_of_ours);
  std::printf("restarts: ");
  for (const double ll : fit.restart_log_likelihoods) std::printf("%.9f ", ll);
  std::printf("\n");
  EXPECT_GE(ours, best - 1e-6);
  EXPECT_NEAR(sklearn_of_ours, ours, 1e-9 * std::abs(ours));
  EXPECT_NEAR(scipy_of_ours, ours, 1e-9 * std::abs(ours));
  // scikit-learn's runs do disagree, so the data has local optima for the restarts to escape.
  std::istringstream scores(all);
  double score, worst = best;
  while (scores >> score) worst = std::min(worst, score);
  EXPECT_LT(worst, best - 1e-3);
}

}  // namespace
}  // namespace lasyn
