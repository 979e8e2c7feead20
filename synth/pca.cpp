#include "synth/pca.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "synth/row_blocks.hpp"

namespace lasyn {
namespace {

// Block sizes for sum_over_row_blocks: the
// covariance keeps one m x m partial sum per block, so its blocks are long; the reconstruction
// error's are short enough for a block's residuals to stay in cache while every component is
// subtracted from them.
constexpr Eigen::Index kCovarianceBlockRows = 4096;
constexpr Eigen::Index kReconstructionBlockRows = 256;
constexpr Eigen::Index kProjectionBlockRows = 1024;

Eigen::VectorXd column_mean(const Eigen::MatrixXd& data, unsigned threads) {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(data.cols());
  const Eigen::VectorXd sum =
      sum_over_row_blocks(data.rows(), kCovarianceBlockRows, threads, zero,
                          [&](Eigen::Index first, Eigen::Index count) -> Eigen::VectorXd {
                            return data.middleRows(first, count).colwise().sum().transpose();
                          });
  return sum / static_cast<double>(data.rows());
}

// The maximum-likelihood covariance; only its lower triangle is summed, which is all the
// eigensolver reads.
Eigen::MatrixXd covariance(const Eigen::MatrixXd& data, const Eigen::VectorXd& mean,
                           unsigned threads) {
  const Eigen::Index m = data.cols();
  const Eigen::MatrixXd zero = Eigen::MatrixXd::Zero(m, m);
  const Eigen::MatrixXd scatter = sum_over_row_blocks(
      data.rows(), kCovarianceBlockRows, threads, zero,
      [&](Eigen::Index first, Eigen::Index count) {
        const Eigen::MatrixXd centred = data.middleRows(first, count).rowwise() - mean.transpose();
        Eigen::MatrixXd block = zero;
        block.selfadjointView<Eigen::Lower>().rankUpdate(centred.transpose());
        return block;
      });
  return scatter / static_cast<double>(data.rows());
}

// Makes the largest-magnitude coordinate of every column positive (the first one on ties).
void fix_signs(Eigen::MatrixXd& vectors) {
  for (Eigen::Index c = 0; c < vectors.cols(); ++c) {
    Eigen::Index largest = 0;
    vectors.col(c).cwiseAbs().maxCoeff(&largest);
    if (vectors(largest, c) < 0) vectors.col(c) = -vectors.col(c);
  }
}

void check_data(const Eigen::MatrixXd& data, int dimensions, const char* what) {
  if (data.cols() != dimensions) {
    throw Error(fmt::format("PCA {}: data has {} columns, the PCA {} dimensions", what, data.cols(),
                            dimensions));
  }
}

void check_components(int k, int kept, const char* what) {
  if (k < 0 || k > kept) {
    throw Error(fmt::format("PCA {}: {} components asked for, the basis has {}", what, k, kept));
  }
}

}  // namespace

Pca Pca::fit(const Eigen::MatrixXd& data, unsigned threads) {
  if (data.rows() < 2) {
    throw Error(fmt::format("PCA: needs at least two rows of data, got {}", data.rows()));
  }
  if (data.cols() < 1) throw Error("PCA: the data has no columns");
  if (!data.allFinite()) throw Error("PCA: the data contains a NaN or infinite value");
  Eigen::VectorXd mean = column_mean(data, threads);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(covariance(data, mean, threads));
  if (solver.info() != Eigen::Success) throw Error("PCA: the covariance eigensolver failed");
  // The solver sorts increasingly; rounding can leave a zero eigenvalue slightly negative.
  Eigen::VectorXd eigenvalues = solver.eigenvalues().reverse().cwiseMax(0.0);
  Eigen::MatrixXd basis = solver.eigenvectors().rowwise().reverse();
  fix_signs(basis);
  return Pca(std::move(mean), std::move(eigenvalues), std::move(basis));
}

Pca::Pca(Eigen::VectorXd mean, Eigen::VectorXd eigenvalues, Eigen::MatrixXd basis)
    : mean_(std::move(mean)), eigenvalues_(std::move(eigenvalues)), basis_(std::move(basis)) {
  if (eigenvalues_.size() != mean_.size() || basis_.rows() != mean_.size() ||
      basis_.cols() > mean_.size()) {
    throw Error(
        fmt::format("PCA: inconsistent model: mean of size {}, {} eigenvalues, basis of {} x {}",
                    mean_.size(), eigenvalues_.size(), basis_.rows(), basis_.cols()));
  }
}

Eigen::MatrixXd Pca::project(const Eigen::MatrixXd& data, int k) const {
  check_data(data, dimensions(), "projection");
  check_components(k, kept(), "projection");
  // Centred block by block: centring all rows at once would allocate a copy of the data, and
  // first touching hundreds of megabytes costs more than the product.
  const Eigen::MatrixXd basis = basis_.leftCols(k);
  Eigen::MatrixXd scores(data.rows(), k);
  const auto blocks =
      static_cast<std::size_t>((data.rows() + kProjectionBlockRows - 1) / kProjectionBlockRows);
  parallel_for(blocks, [&](std::size_t b) {
    const Eigen::Index first = static_cast<Eigen::Index>(b) * kProjectionBlockRows;
    const Eigen::Index count = std::min(kProjectionBlockRows, data.rows() - first);
    scores.middleRows(first, count).noalias() =
        (data.middleRows(first, count).rowwise() - mean_.transpose()) * basis;
  });
  return scores;
}

Eigen::MatrixXd Pca::reconstruct(const Eigen::MatrixXd& scores) const {
  const int k = static_cast<int>(scores.cols());
  check_components(k, kept(), "reconstruction");
  return (scores * basis_.leftCols(k).transpose()).rowwise() + mean_.transpose();
}

Eigen::VectorXd Pca::cumulative_contribution() const {
  Eigen::VectorXd cumulative(eigenvalues_.size());
  double sum = 0;
  for (Eigen::Index i = 0; i < eigenvalues_.size(); ++i) cumulative[i] = sum += eigenvalues_[i];
  // Constant data has no variance to explain: the first component already explains all of it.
  if (sum == 0) return Eigen::VectorXd::Ones(eigenvalues_.size());
  return cumulative / sum;
}

int Pca::components_for_variance(double target) const {
  if (!(target > 0 && target <= 1)) {
    throw Error(fmt::format("PCA: explained variance target {} is not in (0, 1]", target));
  }
  const Eigen::VectorXd cumulative = cumulative_contribution();
  int k = 1;
  while (k < cumulative.size() && cumulative[k - 1] < target) ++k;
  return k;
}

Pca Pca::truncated(int k) const {
  if (k < 1 || k > kept()) {
    throw Error(fmt::format("PCA: cannot keep {} components of {}", k, kept()));
  }
  return Pca(mean_, eigenvalues_, basis_.leftCols(k));
}

Eigen::VectorXd reconstruction_rmse(const Pca& pca, const Eigen::MatrixXd& data, int max_k,
                                    unsigned threads) {
  check_data(data, pca.dimensions(), "reconstruction error");
  if (max_k < 1 || max_k > pca.kept()) {
    throw Error(fmt::format("PCA reconstruction error: cannot reconstruct from {} components of {}",
                            max_k, pca.kept()));
  }
  if (data.rows() == 0) throw Error("PCA reconstruction error: no data");
  const Eigen::MatrixXd basis = pca.basis().leftCols(max_k);
  // The reconstruction from k components is the one from k - 1 plus the k-th score times the
  // k-th component, so each block's residual is updated one component at a time.
  const Eigen::VectorXd squared = sum_over_row_blocks(
      data.rows(), kReconstructionBlockRows, threads, Eigen::VectorXd::Zero(max_k).eval(),
      [&](Eigen::Index first, Eigen::Index count) {
        Eigen::MatrixXd residual = data.middleRows(first, count).rowwise() - pca.mean().transpose();
        const Eigen::MatrixXd scores = residual * basis;
        Eigen::VectorXd block(max_k);
        for (int k = 0; k < max_k; ++k) {
          residual.noalias() -= scores.col(k) * basis.col(k).transpose();
          block[k] = residual.squaredNorm();
        }
        return block;
      });
  const double cells = static_cast<double>(data.rows()) * static_cast<double>(data.cols());
  return (squared / cells).cwiseSqrt();
}

}  // namespace lasyn
