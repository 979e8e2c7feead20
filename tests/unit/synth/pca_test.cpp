// PCA: the eigen-decomposition of the covariance against an SVD of the centred data, and the
// reconstruction error against the eigenvalues it must equal.
#include "synth/pca.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace lasyn {
namespace {

// Rows of correlated data away from the origin: independent normals of decreasing spread
// mixed by a random matrix, so that no eigenvalue repeats.
Eigen::MatrixXd correlated_rows(int rows, int dims, std::uint64_t seed) {
  Rng rng(seed);
  Eigen::MatrixXd mixing(dims, dims);
  for (Eigen::Index i = 0; i < mixing.size(); ++i) mixing(i) = rng.normal();
  Eigen::MatrixXd latent(rows, dims);
  for (int j = 0; j < dims; ++j) {
    for (int i = 0; i < rows; ++i) latent(i, j) = rng.normal(0, 3.0 / (1 + j));
  }
  Eigen::RowVectorXd offset(dims);
  for (int j = 0; j < dims; ++j) offset[j] = rng.uniform(-20, 20);
  return (latent * mixing).rowwise() + offset;
}

TEST(Pca, EigenvaluesAreTheSquaredSingularValuesOfTheCentredData) {
  const Eigen::MatrixXd data = correlated_rows(600, 9, 1);
  const Pca pca = Pca::fit(data, 1);
  const Eigen::MatrixXd centred = data.rowwise() - data.colwise().mean();
  const Eigen::BDCSVD<Eigen::MatrixXd> svd(centred, Eigen::ComputeThinV);
  const Eigen::VectorXd expected = svd.singularValues().array().square() / data.rows();
  ASSERT_EQ(pca.eigenvalues().size(), 9);
  for (int i = 0; i < 9; ++i) {
    EXPECT_NEAR(pca.eigenvalues()[i], expected[i], 1e-10 * expected[i]) << i;
    // The same directions, up to sign, and the sign set by the largest coordinate.
    EXPECT_NEAR(std::abs(pca.basis().col(i).dot(svd.matrixV().col(i))), 1.0, 1e-9) << i;
    Eigen::Index largest;
    pca.basis().col(i).cwiseAbs().maxCoeff(&largest);
    EXPECT_GT(pca.basis()(largest, i), 0) << i;
  }
  EXPECT_LT((pca.mean() - data.colwise().mean().transpose()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((pca.basis().transpose() * pca.basis() - Eigen::MatrixXd::Identity(9, 9))
                .cwiseAbs()
                .maxCoeff(),
            1e-12);
}

TEST(Pca, ReconstructionErrorMatchesTheDiscardedEigenvalues) {
  const int m = 12;
  const Eigen::MatrixXd data = correlated_rows(5000, m, 2);
  const Pca pca = Pca::fit(data);
  const Eigen::VectorXd rmse = reconstruction_rmse(pca, data, m);
  const Eigen::VectorXd& eigenvalues = pca.eigenvalues();
  const double total = eigenvalues.sum();
  ASSERT_EQ(rmse.size(), m);
  for (int k = 1; k <= m; ++k) {
    const double discarded = eigenvalues.tail(m - k).sum();
    EXPECT_NEAR(rmse[k - 1] * rmse[k - 1], discarded / m, 1e-10 * total / m) << k;
    if (k > 1) {
      EXPECT_LE(rmse[k - 1], rmse[k - 2]) << k;
    }
  }
  // And against the reconstruction done by project() and reconstruct() directly.
  const Eigen::MatrixXd rebuilt = pca.reconstruct(pca.project(data, 3));
  const double direct = std::sqrt((data - rebuilt).squaredNorm() / (data.rows() * m));
  EXPECT_NEAR(rmse[2], direct, 1e-12 * direct);
}

TEST(Pca, AllComponentsReconstructTheDataExactly) {
  const Eigen::MatrixXd data = correlated_rows(300, 7, 3);
  const Pca pca = Pca::fit(data);
  const Eigen::MatrixXd scores = pca.project(data, 7);
  EXPECT_LT((pca.reconstruct(scores) - data).cwiseAbs().maxCoeff(), 1e-11);
  // The scores are uncorrelated, each with its eigenvalue as variance.
  const Eigen::MatrixXd covariance = scores.transpose() * scores / data.rows();
  EXPECT_LT((covariance - Eigen::MatrixXd(pca.eigenvalues().asDiagonal())).cwiseAbs().maxCoeff(),
            1e-10 * pca.eigenvalues()[0]);
  // A truncated PCA projects onto the leading components only.
  const Pca two = pca.truncated(2);
  EXPECT_EQ(two.kept(), 2);
  EXPECT_EQ(two.eigenvalues(), pca.eigenvalues());
  EXPECT_EQ(two.project(data, 2), scores.leftCols(2));
  EXPECT_THROW(two.project(data, 3), Error);
}

TEST(Pca, ComponentsForVarianceCountsTheCumulativeContribution) {
  const Eigen::VectorXd eigenvalues = (Eigen::VectorXd(4) << 4, 3, 2, 1).finished();
  const Pca pca(Eigen::VectorXd::Zero(4), eigenvalues, Eigen::MatrixXd::Identity(4, 4));
  const Eigen::VectorXd cumulative = pca.cumulative_contribution();
  EXPECT_THAT(std::vector<double>(cumulative.begin(), cumulative.end()),
              testing::Pointwise(testing::DoubleNear(1e-15), {0.4, 0.7, 0.9, 1.0}));
  EXPECT_EQ(pca.components_for_variance(0.1), 1);
  EXPECT_EQ(pca.components_for_variance(0.4), 1);
  EXPECT_EQ(pca.components_for_variance(0.41), 2);
  EXPECT_EQ(pca.components_for_variance(0.9), 3);
  EXPECT_EQ(pca.components_for_variance(0.95), 4);
  EXPECT_EQ(pca.components_for_variance(1.0), 4);
  EXPECT_THROW(pca.components_for_variance(0.0), Error);
  EXPECT_THROW(pca.components_for_variance(1.5), Error);
}

TEST(Pca, ResultDoesNotDependOnTheThreadCount) {
  // Several blocks of rows, the last one partial.
  const Eigen::MatrixXd data = correlated_rows(10000, 15, 4);
  const Pca one = Pca::fit(data, 1);
  const Pca two = Pca::fit(data, 2);
  EXPECT_EQ(one.mean(), two.mean());
  EXPECT_EQ(one.eigenvalues(), two.eigenvalues());
  EXPECT_EQ(one.basis(), two.basis());
  EXPECT_EQ(reconstruction_rmse(one, data, 15, 1), reconstruction_rmse(one, data, 15, 2));
}

TEST(Pca, RejectsTooLittleDataAndInconsistentModels) {
  EXPECT_THROW(Pca::fit(Eigen::MatrixXd::Ones(1, 3)), Error);
  EXPECT_THROW(Pca::fit(Eigen::MatrixXd(0, 3)), Error);
  Eigen::MatrixXd bad = Eigen::MatrixXd::Ones(4, 2);
  bad(1, 1) = std::nan("");
  EXPECT_THROW(Pca::fit(bad), Error);
  EXPECT_THROW(Pca(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Ones(2), Eigen::MatrixXd(3, 2)),
               Error);
  const Pca pca = Pca::fit(correlated_rows(50, 3, 5));
  EXPECT_THROW(pca.project(Eigen::MatrixXd::Zero(2, 4), 1), Error);
  EXPECT_THROW(reconstruction_rmse(pca, Eigen::MatrixXd::Zero(2, 3), 4), Error);
  EXPECT_THROW(pca.truncated(0), Error);
  // Constant data: nothing to explain, so one component explains it all.
  const Pca constant = Pca::fit(Eigen::MatrixXd::Constant(10, 3, 2.5));
  EXPECT_EQ(constant.eigenvalues(), Eigen::VectorXd::Zero(3));
  EXPECT_EQ(constant.components_for_variance(1.0), 1);
}

}  // namespace
}  // namespace lasyn
