#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace lasyn {

// A Gaussian mixture with full covariances.
struct GaussianMixture {
  Eigen::VectorXd weights;                   // components, sum 1
  Eigen::MatrixXd means;                     // components x dimensions
  std::vector<Eigen::MatrixXd> covariances;  // dimensions x dimensions each

  int components() const { return static_cast<int>(weights.size()); }
  int dimensions() const { return static_cast<int>(means.cols()); }

  // log(w_c N(x | mu_c, Sigma_c)) of every row and component: frames x components.
  Eigen::MatrixXd log_joint(const Eigen::MatrixXd& data) const;
  // Posterior probability of each component for every row: frames x components, rows sum 1.
  Eigen::MatrixXd posteriors(const Eigen::MatrixXd& data) const;
  // The most probable component of every row.
  std::vector<int> assign(const Eigen::MatrixXd& data) const;
  // Mean over rows of log p(x).
  double mean_log_likelihood(const Eigen::MatrixXd& data) const;
};

struct GmmOptions {
  int components = 3;
  int restarts = 8;            // independent k-means++ initialisations; the highest likelihood wins
  int kmeans_iterations = 10;  // Lloyd iterations refining each k-means++ seeding
  int max_iterations = 300;    // EM iterations per restart
  double tolerance = 1e-9;     // stop when the mean log-likelihood gains less than this
  // Restarts are compared on an evenly spaced subset of at most screening_rows rows, once
  // their gains fall below screening_tolerance; the best then goes on, on all rows, to
  // `tolerance`.
  double screening_tolerance = 1e-6;
  Eigen::Index screening_rows = 50000;
  // Covariance floor: every covariance must satisfy Sigma >= variance_floor * diag(global
  // variance of each dimension), as HTS floors variances by a fraction of the global ones. It
  // only has to keep a component from collapsing onto a few identical rows: a cluster can be
  // far tighter than the data's spread (the neutral face on the mouth-opening component is
  // 1/2000 of its global variance on the demo corpus), and a floor it reaches lowers the
  // likelihood of the fit and moves its boundaries.
  double variance_floor = 1e-5;
  std::uint64_t seed = 1;
  unsigned threads = 0;  // 0: one per core; the result does not depend on it
};

struct GmmFit {
  GaussianMixture model;               // of the winning restart
  int restart = 0;                     // which restart won
  std::vector<double> log_likelihood;  // mean log-likelihood after initialisation and each EM
                                       // iteration of the winning restart (non-decreasing)
  // The value each restart reached in the screening (on the subset of rows, when there was
  // one); -infinity for one discarded because a component collapsed.
  std::vector<double> restart_log_likelihoods;
  bool converged = false;  // the winner stopped on `tolerance`, not `max_iterations`
};

// Maximum-likelihood fit by EM. The M-step is exact under the covariance floor (the floored
// covariance is the constrained maximiser, obtained by clamping the eigenvalues of the
// floor-whitened sample covariance at 1), so the likelihood never decreases. A restart in which
// a component's total responsibility falls below dimensions + 1 rows is discarded. Throws Error
// when the data has fewer distinct rows than components, a constant column, or every restart
// collapses a component.
GmmFit fit_gmm(const Eigen::MatrixXd& data, const GmmOptions& options);

}  // namespace lasyn
