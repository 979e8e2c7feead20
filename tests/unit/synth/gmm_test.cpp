// fit_gmm against a plainly written reference EM run from many random starts, against the
// parameters of a known mixture, and against the properties EM must have: a likelihood that
// never falls, a covariance floor that is met and is the constrained optimum, and results that
// do not depend on the thread count.
#include "synth/gmm.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace lasyn {
namespace {

GaussianMixture mixture(std::vector<double> weights, std::vector<std::vector<double>> means,
                        std::vector<Eigen::MatrixXd> covariances) {
  GaussianMixture m;
  m.weights =
      Eigen::Map<Eigen::VectorXd>(weights.data(), static_cast<Eigen::Index>(weights.size()));
  m.means.resize(static_cast<Eigen::Index>(means.size()),
                 static_cast<Eigen::Index>(means[0].size()));
  for (std::size_t c = 0; c < means.size(); ++c) {
    for (std::size_t j = 0; j < means[c].size(); ++j) m.means(c, j) = means[c][j];
  }
  m.covariances = std::move(covariances);
  return m;
}

Eigen::MatrixXd matrix2(double a, double b, double c) {
  return (Eigen::MatrixXd(2, 2) << a, b, b, c).finished();
}

// Rows drawn from `truth`: a component by its weight, then mean + L z.
Eigen::MatrixXd sample(const GaussianMixture& truth, int rows, Rng& rng) {
  Eigen::MatrixXd data(rows, truth.dimensions());
  for (int i = 0; i < rows; ++i) {
    int c = 0;
    for (double u = rng.uniform(); c + 1 < truth.components() && u >= truth.weights[c]; ++c) {
      u -= truth.weights[c];
    }
    const Eigen::MatrixXd l = truth.covariances[c].llt().matrixL();
    Eigen::VectorXd z(truth.dimensions());
    for (Eigen::Index j = 0; j < z.size(); ++j) z[j] = rng.normal();
    data.row(i) = truth.means.row(c) + (l * z).transpose();
  }
  return data;
}

// Three 2-D components that overlap, so that EM has local optima to fall into.
GaussianMixture overlapping_truth() {
  return mixture({0.45, 0.35, 0.2}, {{0, 0}, {1.8, 0.6}, {0.4, 1.9}},
                 {matrix2(1.0, 0.3, 0.6), matrix2(0.5, -0.2, 1.2), matrix2(0.3, 0.0, 0.3)});
}

// ---- A reference EM, written with plain loops and none of gmm.cpp's machinery. ----

// Vectors and matrices of up to 4 dimensions, kept on the stack so that the loops over rows
// do not allocate.
using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 4, 1>;
using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 4, 4>;

struct Reference {
  std::vector<double> w;
  std::vector<Vector> mu;
  std::vector<Matrix> sigma;
};

// log(w_c N(x | mu_c, Sigma_c)), with the inverse and determinant taken by LU.
struct ReferenceComponent {
  double log_scale;
  Vector mu;
  Matrix precision;

  ReferenceComponent(const Reference& m, std::size_t c)
      : log_scale(std::log(m.w[c]) -
                  0.5 * (static_cast<double>(m.mu[c].size()) * std::log(2 * std::numbers::pi) +
                         std::log(m.sigma[c].determinant()))),
        mu(m.mu[c]),
        precision(m.sigma[c].inverse()) {}

  double log_density(const Vector& x) const {
    const Vector diff = x - mu;
    return log_scale - 0.5 * diff.dot(precision * diff);
  }
};

// Posteriors of every row (rows x components) and the mean log-likelihood.
double reference_e_step(const Reference& m, const Eigen::MatrixXd& data, Eigen::MatrixXd& r) {
  const std::size_t k = m.w.size();
  std::vector<ReferenceComponent> components;
  for (std::size_t c = 0; c < k; ++c) components.emplace_back(m, c);
  r.resize(data.rows(), static_cast<Eigen::Index>(k));
  double total = 0;
  for (Eigen::Index i = 0; i < data.rows(); ++i) {
    std::vector<double> logs(k);
    double largest = -INFINITY;
    for (std::size_t c = 0; c < k; ++c) {
      logs[c] = components[c].log_density(data.row(i).transpose());
      largest = std::max(largest, logs[c]);
    }
    double sum = 0;
    for (std::size_t c = 0; c < k; ++c) sum += std::exp(logs[c] - largest);
    for (std::size_t c = 0; c < k; ++c) r(i, c) = std::exp(logs[c] - largest) / sum;
    total += largest + std::log(sum);
  }
  return total / data.rows();
}

Reference reference_m_step(const Eigen::MatrixXd& data, const Eigen::MatrixXd& r) {
  Reference m;
  const Eigen::Index d = data.cols();
  for (Eigen::Index c = 0; c < r.cols(); ++c) {
    double n = 0;
    Vector mu = Vector::Zero(d);
    for (Eigen::Index i = 0; i < data.rows(); ++i) {
      n += r(i, c);
      mu += r(i, c) * data.row(i).transpose();
    }
    mu /= n;
    Matrix sigma = Matrix::Zero(d, d);
    for (Eigen::Index i = 0; i < data.rows(); ++i) {
      const Vector diff = data.row(i).transpose() - mu;
      sigma += r(i, c) * diff * diff.transpose();
    }
    m.w.push_back(n / data.rows());
    m.mu.push_back(mu);
    m.sigma.push_back(sigma / n);
  }
  return m;
}

// EM to convergence from `m`; empty if a component collapses or a covariance degenerates.
std::optional<double> reference_em(Reference m, const Eigen::MatrixXd& data) {
  Eigen::MatrixXd r;
  double previous = -INFINITY;
  for (int iteration = 0; iteration < 20000; ++iteration) {
    for (std::size_t c = 0; c < m.w.size(); ++c) {
      if (m.w[c] * data.rows() < data.cols() + 1 || !(m.sigma[c].determinant() > 1e-12)) {
        return std::nullopt;
      }
    }
    const double ll = reference_e_step(m, data, r);
    if (ll - previous < 1e-14) return ll;
    previous = ll;
    m = reference_m_step(data, r);
  }
  return previous;
}

Reference random_start(const Eigen::MatrixXd& data, int k, Rng& rng) {
  const Eigen::RowVectorXd mean = data.colwise().mean();
  const Eigen::MatrixXd centred = data.rowwise() - mean;
  const Eigen::MatrixXd global = centred.transpose() * centred / data.rows();
  Reference m;
  for (int c = 0; c < k; ++c) {
    m.w.push_back(1.0 / k);
    m.mu.push_back(data.row(rng.integer(0, static_cast<int>(data.rows()) - 1)).transpose());
    m.sigma.push_back(global);
  }
  return m;
}

Reference as_reference(const GaussianMixture& g) {
  Reference m;
  for (int c = 0; c < g.components(); ++c) {
    m.w.push_back(g.weights[c]);
    m.mu.push_back(g.means.row(c).transpose());
    m.sigma.push_back(g.covariances[c]);
  }
  return m;
}

GmmOptions unfloored() {
  GmmOptions options;
  options.variance_floor = 1e-12;
  options.tolerance = 1e-14;
  options.max_iterations = 20000;
  options.threads = 1;
  return options;
}

// ---- Tests ----

TEST(Gmm, FindsAtLeastTheBestOfManyReferenceEmRuns) {
  Rng rng(17);
  const Eigen::MatrixXd data = sample(overlapping_truth(), 300, rng);
  double best = -INFINITY;
  int finished = 0;
  std::vector<double> optima;
  for (int start = 0; start < 30; ++start) {
    Rng start_rng = Rng(99).fork(static_cast<std::uint64_t>(start));
    if (const std::optional<double> ll = reference_em(random_start(data, 3, start_rng), data)) {
      best = std::max(best, *ll);
      optima.push_back(*ll);
      ++finished;
    }
  }
  ASSERT_GE(finished, 20);
  const GmmFit fit = fit_gmm(data, unfloored());
  EXPECT_GE(fit.log_likelihood.back(), best - 1e-9);
  // The data does have local optima, so the comparison means something.
  EXPECT_LT(*std::min_element(optima.begin(), optima.end()), best - 1e-4);
}

TEST(Gmm, FinalModelIsAFixedPointOfTheReferenceEm) {
  Rng rng(23);
  const Eigen::MatrixXd data = sample(overlapping_truth(), 400, rng);
  const GmmFit fit = fit_gmm(data, unfloored());
  ASSERT_TRUE(fit.converged);
  Eigen::MatrixXd r;
  const Reference ours = as_reference(fit.model);
  const double ll = reference_e_step(ours, data, r);
  EXPECT_NEAR(ll, fit.log_likelihood.back(), 1e-12 * std::abs(ll));
  const Reference next = reference_m_step(data, r);
  for (std::size_t c = 0; c < 3; ++c) {
    EXPECT_NEAR(next.w[c], ours.w[c], 1e-6);
    EXPECT_LT((next.mu[c] - ours.mu[c]).norm(), 1e-5);
    EXPECT_LT((next.sigma[c] - ours.sigma[c]).norm(), 1e-5);
  }
  // The model's own evaluation agrees with the reference and with the fit's last figure.
  EXPECT_EQ(fit.model.mean_log_likelihood(data), fit.log_likelihood.back());
  const Eigen::MatrixXd joint = fit.model.log_joint(data);
  const Eigen::MatrixXd posteriors = fit.model.posteriors(data);
  const std::vector<int> assignment = fit.model.assign(data);
  for (Eigen::Index i = 0; i < data.rows(); ++i) {
    for (std::size_t c = 0; c < 3; ++c) {
      EXPECT_NEAR(joint(i, c), ReferenceComponent(ours, c).log_density(data.row(i).transpose()),
                  1e-11);
      EXPECT_NEAR(posteriors(i, c), r(i, c), 1e-12);
    }
    Eigen::Index best;
    r.row(i).maxCoeff(&best);
    EXPECT_EQ(assignment[i], best);
  }
}

TEST(Gmm, LogLikelihoodNeverDecreases) {
  Rng rng(31);
  const Eigen::MatrixXd data = sample(overlapping_truth(), 2000, rng);
  for (const double floor : {1e-3, 0.3}) {  // the second floor binds
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      GmmOptions options;
      options.restarts = 1;
      options.seed = seed;
      options.threads = 1;    // on small data, starting threads would cost more than the E-step
      options.tolerance = 0;  // run until rounding alone moves the likelihood
      options.max_iterations = 3000;
      options.variance_floor = floor;
      const GmmFit fit = fit_gmm(data, options);
      const std::vector<double>& ll = fit.log_likelihood;
      ASSERT_GE(ll.size(), 10u);
      for (std::size_t i = 1; i < ll.size(); ++i) {
        EXPECT_GE(ll[i], ll[i - 1] - 1e-12 * std::abs(ll[i - 1]))
            << "floor " << floor << " seed " << seed << " iteration " << i;
      }
    }
  }
}

TEST(Gmm, RecoversAWellSeparatedMixture) {
  Eigen::MatrixXd a(3, 3), b(3, 3), c(3, 3);
  a << 1.0, 0.4, 0.1, 0.4, 0.8, -0.2, 0.1, -0.2, 0.5;
  b << 0.3, 0.0, 0.1, 0.0, 2.0, 0.5, 0.1, 0.5, 1.0;
  c << 1.5, -0.6, 0.0, -0.6, 0.7, 0.0, 0.0, 0.0, 0.2;
  const GaussianMixture truth =
      mixture({0.5, 0.3, 0.2}, {{0, 0, 0}, {12, -3, 4}, {-6, 9, -8}}, {a, b, c});
  Rng rng(41);
  const int n = 20000;
  const GmmFit fit = fit_gmm(sample(truth, n, rng), GmmOptions{});
  for (int t = 0; t < 3; ++t) {
    // The fitted component nearest the true mean.
    int f = 0;
    (fit.model.means.rowwise() - truth.means.row(t)).rowwise().squaredNorm().minCoeff(&f);
    const double w = truth.weights[t];
    const double count = n * w;
    EXPECT_NEAR(fit.model.weights[f], w, 4 * std::sqrt(w * (1 - w) / n)) << t;
    const Eigen::MatrixXd& s = truth.covariances[t];
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(fit.model.means(f, i), truth.means(t, i), 4 * std::sqrt(s(i, i) / count));
      for (int j = 0; j < 3; ++j) {
        const double sd = std::sqrt((s(i, i) * s(j, j) + s(i, j) * s(i, j)) / count);
        EXPECT_NEAR(fit.model.covariances[f](i, j), s(i, j), 4 * sd) << t << " " << i << j;
      }
    }
  }
}

// -N/2 (log det Sigma + tr(Sigma^-1 S)): what the M-step maximises over Sigma.
double expected_log_likelihood(const Eigen::MatrixXd& sigma, const Eigen::MatrixXd& sample) {
  return -0.5 * (std::log(sigma.determinant()) + (sigma.inverse() * sample).trace());
}

TEST(Gmm, CovarianceFloorIsMetAndIsTheConstrainedOptimum) {
  // One component nearly flat across the diagonal, which a floor of 2 % of the global variance
  // lifts; being oblique, it is not met by raising diagonal entries alone.
  const GaussianMixture truth =
      mixture({0.5, 0.5}, {{0, 0}, {6, 3}}, {matrix2(0.5, 0.4999, 0.5), matrix2(1.0, 0.5, 2.0)});
  Rng rng(5);
  const Eigen::MatrixXd data = sample(truth, 1000, rng);
  GmmOptions options;
  options.components = 2;
  options.variance_floor = 0.02;
  options.tolerance = 1e-13;
  options.max_iterations = 5000;
  const GmmFit fit = fit_gmm(data, options);
  const Eigen::RowVectorXd mean = data.colwise().mean();
  const Eigen::VectorXd global =
      (data.rowwise() - mean).colwise().squaredNorm().transpose() / data.rows();
  const Eigen::VectorXd floor_sd = (options.variance_floor * global).cwiseSqrt();
  const Eigen::MatrixXd floor = Eigen::MatrixXd(floor_sd.cwiseAbs2().asDiagonal());
  double smallest = INFINITY;
  Eigen::MatrixXd r;
  reference_e_step(as_reference(fit.model), data, r);
  const Reference sample_moments = reference_m_step(data, r);
  for (int c = 0; c < 2; ++c) {
    const Eigen::MatrixXd& sigma = fit.model.covariances[c];
    const Eigen::MatrixXd whitened =
        floor_sd.cwiseInverse().asDiagonal() * sigma * floor_sd.cwiseInverse().asDiagonal();
    const double lowest =
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(whitened).eigenvalues().minCoeff();
    EXPECT_GE(lowest, 1 - 1e-9) << c;
    smallest = std::min(smallest, lowest);
    // No feasible covariance nearby does better on this component's sample moments.
    const Eigen::MatrixXd s = sample_moments.sigma[c];
    const double optimum = expected_log_likelihood(sigma, s);
    Rng perturb(c + 100);
    int feasible = 0;
    for (int trial = 0; trial < 400; ++trial) {
      const Eigen::MatrixXd p = matrix2(perturb.normal(), perturb.normal(), perturb.normal());
      const Eigen::MatrixXd candidate = sigma + 1e-3 * floor(1, 1) * p;
      if (Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(candidate - floor)
              .eigenvalues()
              .minCoeff() < 0) {
        continue;
      }
      ++feasible;
      EXPECT_LE(expected_log_likelihood(candidate, s), optimum + 1e-12) << c << " " << trial;
    }
    EXPECT_GT(feasible, 50);
  }
  EXPECT_NEAR(smallest, 1.0, 1e-9);  // the floor binds somewhere
}

TEST(Gmm, ResultDoesNotDependOnThreadsAndFollowsTheSeed) {
  Rng rng(77);
  const Eigen::MatrixXd data = sample(overlapping_truth(), 10000, rng);  // three blocks of rows
  GmmOptions options;
  options.restarts = 3;
  options.max_iterations = 60;
  options.threads = 1;
  const GmmFit one = fit_gmm(data, options);
  options.threads = 2;
  const GmmFit two = fit_gmm(data, options);
  const GmmFit again = fit_gmm(data, options);
  for (const GmmFit* other : {&two, &again}) {
    EXPECT_EQ(one.model.weights, other->model.weights);
    EXPECT_EQ(one.model.means, other->model.means);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(one.model.covariances[c], other->model.covariances[c]);
    EXPECT_EQ(one.log_likelihood, other->log_likelihood);
    EXPECT_EQ(one.restart_log_likelihoods, other->restart_log_likelihoods);
    EXPECT_EQ(one.restart, other->restart);
  }
  options.seed = 2;
  EXPECT_NE(fit_gmm(data, options).restart_log_likelihoods, one.restart_log_likelihoods);
  // The winner is the restart most likely in the screening; converging only raised it.
  EXPECT_EQ(
      *std::max_element(one.restart_log_likelihoods.begin(), one.restart_log_likelihoods.end()),
      one.restart_log_likelihoods[one.restart]);
  EXPECT_GE(one.log_likelihood.back(), one.restart_log_likelihoods[one.restart]);
}

// Screening the restarts on a subset of the rows finds the same optimum as screening them on
// all rows, and the winner's whole-data climb never goes down.
TEST(Gmm, ScreeningOnASubsetReachesTheSameOptimum) {
  Rng rng(21);
  const Eigen::MatrixXd data = sample(overlapping_truth(), 20000, rng);
  GmmOptions options;
  options.restarts = 4;
  options.threads = 1;
  const GmmFit all_rows = fit_gmm(data, options);
  options.screening_rows = 3000;
  const GmmFit subset = fit_gmm(data, options);
  EXPECT_NEAR(subset.log_likelihood.back(), all_rows.log_likelihood.back(), 1e-8);
  for (std::size_t i = 1; i < subset.log_likelihood.size(); ++i) {
    EXPECT_GE(subset.log_likelihood[i], subset.log_likelihood[i - 1]);
  }
  EXPECT_TRUE(subset.converged);
}

TEST(Gmm, RejectsDegenerateDataWithAClearError) {
  using testing::HasSubstr;
  Eigen::MatrixXd two_rows(40, 2);
  for (int i = 0; i < 40; ++i) two_rows.row(i) << i % 2, 1.0;
  two_rows.col(1) = two_rows.col(0) * 3;
  EXPECT_THAT(
      [&] { fit_gmm(two_rows, GmmOptions{}); },
      testing::ThrowsMessage<Error>(HasSubstr("fewer distinct rows (2) than components (3)")));
  const Eigen::MatrixXd same = Eigen::MatrixXd::Constant(50, 4, 1.5);
  EXPECT_THAT([&] { fit_gmm(same, GmmOptions{}); },
              testing::ThrowsMessage<Error>(HasSubstr("fewer distinct rows (1)")));
  GmmOptions one;
  one.components = 1;
  EXPECT_THAT([&] { fit_gmm(same, one); },
              testing::ThrowsMessage<Error>(HasSubstr("dimension 1 of the data is constant")));
  // Two far outliers that k-means++ always picks as centres, leaving single-row components.
  Rng rng(3);
  Eigen::MatrixXd outliers(202, 2);
  for (int i = 0; i < 200; ++i) outliers.row(i) << rng.normal(), rng.normal();
  outliers.row(200) << 1e4, 0;
  outliers.row(201) << 0, 1e4;
  EXPECT_THAT([&] { fit_gmm(outliers, GmmOptions{}); },
              testing::ThrowsMessage<Error>(HasSubstr("collapsed")));
  Eigen::MatrixXd not_finite = outliers;
  not_finite(5, 1) = NAN;
  EXPECT_THROW(fit_gmm(not_finite, GmmOptions{}), Error);
  GmmOptions bad;
  bad.variance_floor = -1;
  EXPECT_THROW(fit_gmm(outliers, bad), Error);
  // A model evaluated on data of the wrong width, or with a singular covariance.
  const GaussianMixture model = overlapping_truth();
  EXPECT_THROW(model.log_joint(Eigen::MatrixXd::Zero(3, 3)), Error);
  GaussianMixture singular = model;
  singular.covariances[1] = matrix2(1, 1, 1);
  EXPECT_THROW(singular.posteriors(Eigen::MatrixXd::Zero(3, 2)), Error);
}

}  // namespace
}  // namespace lasyn
