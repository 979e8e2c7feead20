// k-means++ seeding against the D^2 distribution it must sample, and Lloyd's iterations against
// brute-force nearest centres and cluster means.
#include "synth/kmeans.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <utility>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace lasyn {
namespace {

// Normal blobs of `per_blob` rows around each of `centres`' rows.
Eigen::MatrixXd blobs(const Eigen::MatrixXd& centres, int per_blob, double sd, Rng& rng) {
  Eigen::MatrixXd data(centres.rows() * per_blob, centres.cols());
  for (Eigen::Index i = 0; i < data.rows(); ++i) {
    for (Eigen::Index j = 0; j < data.cols(); ++j) {
      data(i, j) = rng.normal(centres(i / per_blob, j), sd);
    }
  }
  return data;
}

double brute_force_inertia(const Eigen::MatrixXd& data, const KMeansResult& result) {
  double sum = 0;
  for (Eigen::Index i = 0; i < data.rows(); ++i) {
    sum += (data.row(i) - result.centres.row(result.assignment[i])).squaredNorm();
  }
  return sum;
}

TEST(KMeansPlusPlus, SamplesInProportionToTheSquaredDistance) {
  // Rows at 0, 1 and 3 on a line. After a first centre at 0 the squared distances are 0, 1, 9,
  // after 1 they are 1, 0, 4, after 3 they are 9, 4, 0.
  const Eigen::MatrixXd data = (Eigen::MatrixXd(3, 1) << 0, 1, 3).finished();
  std::map<std::pair<int, int>, int> counts;
  const int draws = 30000;
  for (int s = 0; s < draws; ++s) {
    Rng rng = Rng(7).fork(static_cast<std::uint64_t>(s));
    const Eigen::MatrixXd centres = kmeans_plus_plus(data, 2, rng);
    ++counts[{static_cast<int>(centres(0, 0)), static_cast<int>(centres(1, 0))}];
  }
  const std::map<std::pair<int, int>, double> expected = {
      {{0, 1}, 1.0 / 3 * 1 / 10}, {{0, 3}, 1.0 / 3 * 9 / 10}, {{1, 0}, 1.0 / 3 * 1 / 5},
      {{1, 3}, 1.0 / 3 * 4 / 5},  {{3, 0}, 1.0 / 3 * 9 / 13}, {{3, 1}, 1.0 / 3 * 4 / 13}};
  int total = 0;
  for (const auto& [pair, p] : expected) {
    const double sd = std::sqrt(p * (1 - p) / draws);
    EXPECT_NEAR(counts[pair] / double(draws), p, 4 * sd) << pair.first << "," << pair.second;
    total += counts[pair];
  }
  EXPECT_EQ(total, draws);  // never the same row twice
}

TEST(KMeansPlusPlus, PicksDistinctRowsAndRejectsTooFewOfThem) {
  // Five distinct rows, each repeated: five centres are possible, six are not.
  Eigen::MatrixXd data(50, 2);
  for (int i = 0; i < 50; ++i) data.row(i) << i % 5, (i % 5) * (i % 5);
  for (int s = 0; s < 20; ++s) {
    Rng rng(static_cast<std::uint64_t>(s));
    const Eigen::MatrixXd centres = kmeans_plus_plus(data, 5, rng);
    std::set<std::pair<double, double>> distinct;
    for (int c = 0; c < 5; ++c) distinct.insert({centres(c, 0), centres(c, 1)});
    EXPECT_EQ(distinct.size(), 5u);
  }
  Rng rng(1);
  EXPECT_THROW(kmeans_plus_plus(data, 6, rng), Error);
  EXPECT_THROW(kmeans_plus_plus(Eigen::MatrixXd::Ones(10, 3), 2, rng), Error);
  EXPECT_THROW(kmeans_plus_plus(data, 0, rng), Error);
  // The same seed, the same centres.
  Rng a(3), b(3);
  EXPECT_EQ(kmeans_plus_plus(data, 4, a), kmeans_plus_plus(data, 4, b));
}

TEST(KMeans, ConvergesToNearestCentresAndClusterMeans) {
  Rng rng(11);
  const Eigen::MatrixXd truth = (Eigen::MatrixXd(3, 2) << 0, 0, 3, 0, 0, 3).finished();
  const Eigen::MatrixXd data = blobs(truth, 200, 1.0, rng);
  const KMeansResult result = kmeans(data, kmeans_plus_plus(data, 3, rng), 100);
  ASSERT_LT(result.iterations, 100);
  Eigen::MatrixXd sums = Eigen::MatrixXd::Zero(3, 2);
  Eigen::VectorXd counts = Eigen::VectorXd::Zero(3);
  for (Eigen::Index i = 0; i < data.rows(); ++i) {
    // Brute force: no centre is strictly nearer than the assigned one.
    const int a = result.assignment[i];
    for (int c = 0; c < 3; ++c) {
      EXPECT_LE((data.row(i) - result.centres.row(a)).squaredNorm(),
                (data.row(i) - result.centres.row(c)).squaredNorm());
    }
    sums.row(a) += data.row(i);
    counts[a] += 1;
  }
  for (int c = 0; c < 3; ++c) {
    EXPECT_LT((result.centres.row(c) - sums.row(c) / counts[c]).norm(), 1e-12);
  }
  EXPECT_NEAR(result.inertia, brute_force_inertia(data, result), 1e-9 * result.inertia);
}

TEST(KMeans, InertiaNeverRisesFromOneIterationToTheNext) {
  Rng rng(5);
  const Eigen::MatrixXd truth =
      (Eigen::MatrixXd(4, 3) << 0, 0, 0, 1, 1, 0, 0, 1, 1, 1, 0, 1).finished();
  const Eigen::MatrixXd data = blobs(truth, 150, 0.6, rng);
  const Eigen::MatrixXd start = kmeans_plus_plus(data, 4, rng);
  double previous = kmeans(data, start, 0).inertia;
  EXPECT_NEAR(previous, brute_force_inertia(data, kmeans(data, start, 0)), 1e-9 * previous);
  for (int iterations = 1; iterations < 30; ++iterations) {
    const KMeansResult result = kmeans(data, start, iterations);
    EXPECT_LE(result.inertia, previous * (1 + 1e-12)) << iterations;
    EXPECT_NEAR(result.inertia, brute_force_inertia(data, result), 1e-9 * result.inertia);
    previous = result.inertia;
  }
}

TEST(KMeans, ACentreWithoutRowsStaysPut) {
  const Eigen::MatrixXd data = (Eigen::MatrixXd(4, 1) << 0, 1, 10, 11).finished();
  const Eigen::MatrixXd start = (Eigen::MatrixXd(3, 1) << 0, 10, 1000).finished();
  const KMeansResult result = kmeans(data, start, 10);
  EXPECT_EQ(result.centres, (Eigen::MatrixXd(3, 1) << 0.5, 10.5, 1000).finished());
  EXPECT_EQ(result.assignment, (std::vector<int>{0, 0, 1, 1}));
  EXPECT_DOUBLE_EQ(result.inertia, 1.0);
  EXPECT_EQ(result.iterations, 1);  // the first move already changes no assignment
  EXPECT_THROW(kmeans(data, Eigen::MatrixXd::Zero(2, 2), 10), Error);
}

TEST(KMeans, ResultDoesNotDependOnTheThreadCount) {
  Rng rng(8);
  const Eigen::MatrixXd truth = (Eigen::MatrixXd(3, 2) << 0, 0, 2, 0, 1, 2).finished();
  const Eigen::MatrixXd data = blobs(truth, 4000, 1.0, rng);  // three blocks of rows
  const Eigen::MatrixXd start = kmeans_plus_plus(data, 3, rng);
  const KMeansResult one = kmeans(data, start, 50, 1);
  const KMeansResult two = kmeans(data, start, 50, 2);
  EXPECT_EQ(one.centres, two.centres);
  EXPECT_EQ(one.assignment, two.assignment);
  EXPECT_EQ(one.inertia, two.inertia);
  EXPECT_EQ(one.iterations, two.iterations);
}

}  // namespace
}  // namespace lasyn
