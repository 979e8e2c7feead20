#pragma once

#include <Eigen/Core>

namespace lasyn {

// Principal component analysis of row vectors (frames x dimensions).
//
// The covariance is the maximum-likelihood one (normalised by the frame count n), so that the
// eigenvalues are the mean squared projections and RMSE(k)^2 = sum of the discarded eigenvalues
// / dimensions. Components are sorted by decreasing eigenvalue and each eigenvector's sign is
// fixed (its largest-magnitude coordinate positive), so the basis is the same on every run.
class Pca {
 public:
  // Fits on every row of `data`. The covariance is summed over fixed blocks of rows in block
  // order, so the result does not depend on `threads` (0: one per core). Throws Error for fewer
  // than two rows.
  static Pca fit(const Eigen::MatrixXd& data, unsigned threads = 0);

  // A PCA read back from a model file: `basis` holds the first basis.cols() components
  // (dimensions x kept), `eigenvalues` all of them in decreasing order.
  Pca(Eigen::VectorXd mean, Eigen::VectorXd eigenvalues, Eigen::MatrixXd basis);

  const Eigen::VectorXd& mean() const { return mean_; }
  const Eigen::VectorXd& eigenvalues() const { return eigenvalues_; }
  const Eigen::MatrixXd& basis() const { return basis_; }
  int dimensions() const { return static_cast<int>(mean_.size()); }
  int kept() const { return static_cast<int>(basis_.cols()); }

  // Scores of each row on the first k components: (row - mean) * basis(:, 0..k-1).
  Eigen::MatrixXd project(const Eigen::MatrixXd& data, int k) const;
  // Rows back in the data space from k = scores.cols() scores: mean + scores * basis(:, 0..k-1)^T.
  Eigen::MatrixXd reconstruct(const Eigen::MatrixXd& scores) const;

  // Fraction of the total variance in the first 1, 2, ..., dimensions() components.
  Eigen::VectorXd cumulative_contribution() const;
  // The smallest k whose cumulative contribution reaches `target` (in (0, 1]).
  int components_for_variance(double target) const;

  // Keeps only the first k components of the basis (all eigenvalues stay).
  Pca truncated(int k) const;

 private:
  Eigen::VectorXd mean_, eigenvalues_;
  Eigen::MatrixXd basis_;
};

// The paper's reconstruction error, RMSE(k) = sqrt(1/(m n) sum_ij (M_ij - M_rec,k_ij)^2), for
// k = 1 .. max_k, computed by projecting and reconstructing `data` (n x m) explicitly.
Eigen::VectorXd reconstruction_rmse(const Pca& pca, const Eigen::MatrixXd& data, int max_k,
                                    unsigned threads = 0);

}  // namespace lasyn
