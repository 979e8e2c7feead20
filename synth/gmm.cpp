#include "synth/gmm.hpp"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <utility>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "synth/kmeans.hpp"
#include "synth/row_blocks.hpp"

namespace lasyn {
namespace {

// Sums are taken over blocks of this many rows and then added in block order, so that the
// rounding, and hence every bit of the result, is the same whatever the thread count. A block's
// temporaries (a few columns of kBlockRows doubles) stay below malloc's mmap threshold: larger
// ones were mapped and unmapped on every E-step, and the page faults cost more than the EM.
constexpr Eigen::Index kBlockRows = 1024;

std::size_t block_count(Eigen::Index rows) {
  return static_cast<std::size_t>((rows + kBlockRows - 1) / kBlockRows);
}

auto block_rows(const Eigen::MatrixXd& data, std::size_t b) {
  const Eigen::Index first = static_cast<Eigen::Index>(b) * kBlockRows;
  return data.middleRows(first, std::min(kBlockRows, data.rows() - first));
}

// A mixture factorised for evaluation: per component the inverse of the Cholesky factor L of
// the covariance, and log(w) - (d log(2 pi) + log det Sigma) / 2.
//
// The E-step works a column (one coordinate of every row of a block) at a time: with a handful
// of dimensions that keeps every operation a long vectorised loop, where Eigen's matrix products
// would spend their time packing 4 x 4 panels.
class Density {
 public:
  // Empty when a covariance is not positive definite.
  static std::optional<Density> factorise(const GaussianMixture& model) {
    Density density(model);
    const double log_2pi = std::log(2 * std::numbers::pi);
    for (int c = 0; c < model.components(); ++c) {
      const Eigen::LLT<Eigen::MatrixXd> llt(model.covariances[static_cast<std::size_t>(c)]);
      if (llt.info() != Eigen::Success) return std::nullopt;
      const double log_det = 2 * llt.matrixLLT().diagonal().array().log().sum();
      if (!std::isfinite(log_det)) return std::nullopt;
      density.log_scale_[c] =
          std::log(model.weights[c]) - 0.5 * (model.dimensions() * log_2pi + log_det);
      const Eigen::Index d = model.dimensions();
      density.whiteners_.push_back(llt.matrixL().solve(Eigen::MatrixXd::Identity(d, d)));
    }
    return density;
  }

  // log(w_c N(x | mu_c, Sigma_c)) of `rows`: rows x components.
  template <typename Rows>
  Eigen::MatrixXd log_joint(const Rows& rows) const {
    const Eigen::Index d = rows.cols();
    Eigen::MatrixXd result(rows.rows(), means_.rows());
    for (Eigen::Index c = 0; c < means_.rows(); ++c) {
      const Eigen::MatrixXd centred = rows.rowwise() - means_.row(c);
      const Eigen::MatrixXd& whitener = whiteners_[static_cast<std::size_t>(c)];
      // Coordinate j of L^-1 (x - mu) for every row; their squares add up to the Mahalanobis
      // distance.
      Eigen::ArrayXd mahalanobis = Eigen::ArrayXd::Zero(rows.rows());
      for (Eigen::Index j = 0; j < d; ++j) {
        Eigen::ArrayXd coordinate = whitener(j, 0) * centred.col(0).array();
        for (Eigen::Index k = 1; k <= j; ++k) coordinate += whitener(j, k) * centred.col(k).array();
        mahalanobis += coordinate.square();
      }
      result.col(c) = (log_scale_[c] - 0.5 * mahalanobis).matrix();
    }
    return result;
  }

 private:
  explicit Density(const GaussianMixture& model)
      : means_(model.means), log_scale_(model.components()) {}

  Eigen::MatrixXd means_;
  std::vector<Eigen::MatrixXd> whiteners_;  // L^-1, lower triangular
  Eigen::VectorXd log_scale_;
};

Density factorise_or_throw(const GaussianMixture& model, const Eigen::MatrixXd& data) {
  const int k = model.components();
  if (k < 1 || model.means.rows() != k || model.covariances.size() != static_cast<std::size_t>(k)) {
    throw Error(fmt::format("Gaussian mixture: {} weights, {} means and {} covariances", k,
                            model.means.rows(), model.covariances.size()));
  }
  for (const Eigen::MatrixXd& covariance : model.covariances) {
    if (covariance.rows() != model.dimensions() || covariance.cols() != model.dimensions()) {
      throw Error(fmt::format("Gaussian mixture: a {} x {} covariance in {} dimensions",
                              covariance.rows(), covariance.cols(), model.dimensions()));
    }
  }
  if (data.cols() != model.dimensions()) {
    throw Error(fmt::format("Gaussian mixture: data has {} columns, the mixture {} dimensions",
                            data.cols(), model.dimensions()));
  }
  std::optional<Density> density = Density::factorise(model);
  if (!density) throw Error("Gaussian mixture: a covariance is not positive definite");
  return std::move(*density);
}

// Turns each row of log joint probabilities into posteriors by log-sum-exp, returning log p(x).
Eigen::ArrayXd normalise_rows(Eigen::MatrixXd& log_joint) {
  Eigen::ArrayXd largest = log_joint.col(0).array();
  for (Eigen::Index c = 1; c < log_joint.cols(); ++c) {
    largest = largest.max(log_joint.col(c).array());
  }
  Eigen::ArrayXd sum = Eigen::ArrayXd::Zero(log_joint.rows());
  for (Eigen::Index c = 0; c < log_joint.cols(); ++c) {
    log_joint.col(c) = (log_joint.col(c).array() - largest).exp().matrix();
    sum += log_joint.col(c).array();
  }
  for (Eigen::Index c = 0; c < log_joint.cols(); ++c) log_joint.col(c).array() /= sum;
  return largest + sum.log();
}

// Sufficient statistics of the rows, each component's taken about a shift (its previous mean),
// which keeps the covariance free of the cancellation of E[x x^T] - mu mu^T.
struct Statistics {
  Eigen::VectorXd weight;               // sum of r per component
  Eigen::MatrixXd first;                // components x dimensions: sum r (x - shift)
  std::vector<Eigen::MatrixXd> second;  // sum r (x - shift) (x - shift)^T
  double log_likelihood = 0;            // sum of log p(x)

  Statistics(int components, int dimensions)
      : weight(Eigen::VectorXd::Zero(components)),
        first(Eigen::MatrixXd::Zero(components, dimensions)),
        second(static_cast<std::size_t>(components),
               Eigen::MatrixXd::Zero(dimensions, dimensions)) {}

  // Adds `rows` with responsibilities (rows x components) about the rows of `shifts`.
  template <typename Rows>
  void add(const Rows& rows, const Eigen::MatrixXd& responsibilities,
           const Eigen::MatrixXd& shifts) {
    for (Eigen::Index c = 0; c < weight.size(); ++c) {
      const auto r = responsibilities.col(c).array();
      const Eigen::MatrixXd centred = rows.rowwise() - shifts.row(c);
      const Eigen::MatrixXd weighted = centred.array().colwise() * r;
      Eigen::MatrixXd& moments = second[static_cast<std::size_t>(c)];
      weight[c] += r.sum();
      for (Eigen::Index i = 0; i < centred.cols(); ++i) {
        first(c, i) += weighted.col(i).sum();
        for (Eigen::Index j = 0; j <= i; ++j) {
          moments(i, j) += weighted.col(i).dot(centred.col(j));
          moments(j, i) = moments(i, j);
        }
      }
    }
  }

  Statistics& operator+=(const Statistics& other) {
    weight += other.weight;
    first += other.first;
    for (std::size_t c = 0; c < second.size(); ++c) second[c] += other.second[c];
    log_likelihood += other.log_likelihood;
    return *this;
  }
};

// The E-step: statistics about the model's means, weighted by its posteriors.
Statistics expectation(const GaussianMixture& model, const Density& density,
                       const Eigen::MatrixXd& data, unsigned threads) {
  const Statistics zero(model.components(), model.dimensions());
  return sum_over_row_blocks(data.rows(), kBlockRows, threads, zero,
                             [&](Eigen::Index first, Eigen::Index count) {
                               Statistics block = zero;
                               const auto rows = data.middleRows(first, count);
                               Eigen::MatrixXd posteriors = density.log_joint(rows);
                               block.log_likelihood = normalise_rows(posteriors).sum();
                               block.add(rows, posteriors, model.means);
                               return block;
                             });
}

// Statistics of a hard assignment, about the given centres.
Statistics assignment_statistics(const Eigen::MatrixXd& data, const std::vector<int>& assignment,
                                 const Eigen::MatrixXd& centres, unsigned threads) {
  const auto k = static_cast<int>(centres.rows());
  const Statistics zero(k, static_cast<int>(data.cols()));
  return sum_over_row_blocks(data.rows(), kBlockRows, threads, zero,
                             [&](Eigen::Index first, Eigen::Index count) {
                               Statistics block = zero;
                               const auto rows = data.middleRows(first, count);
                               Eigen::MatrixXd indicator = Eigen::MatrixXd::Zero(rows.rows(), k);
                               for (Eigen::Index i = 0; i < rows.rows(); ++i) {
                                 indicator(i, assignment[static_cast<std::size_t>(first + i)]) = 1;
                               }
                               block.add(rows, indicator, centres);
                               return block;
                             });
}

// The covariance closest in likelihood to `sample` among those >= diag(floor_sd)^2: in the
// floor-whitened space the constraint is Sigma >= I, met by raising eigenvalues below 1 to 1.
Eigen::MatrixXd floored(const Eigen::MatrixXd& sample, const Eigen::VectorXd& floor_sd) {
  if ((floor_sd.array() == 0).any()) return sample;
  const Eigen::MatrixXd whitened =
      floor_sd.cwiseInverse().asDiagonal() * sample * floor_sd.cwiseInverse().asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(whitened);
  if (solver.eigenvalues().minCoeff() >= 1) return sample;
  const Eigen::MatrixXd& v = solver.eigenvectors();
  const Eigen::MatrixXd clamped =
      v * solver.eigenvalues().cwiseMax(1.0).asDiagonal() * v.transpose();
  const Eigen::MatrixXd result = floor_sd.asDiagonal() * clamped * floor_sd.asDiagonal();
  return 0.5 * (result + result.transpose());
}

// The M-step: the parameters maximising the expected log-likelihood under the floor.
GaussianMixture maximisation(const Statistics& statistics, const Eigen::MatrixXd& shifts,
                             const Eigen::VectorXd& floor_sd) {
  GaussianMixture model;
  model.weights = statistics.weight / statistics.weight.sum();
  model.means = shifts;
  for (Eigen::Index c = 0; c < shifts.rows(); ++c) {
    const auto k = static_cast<std::size_t>(c);
    const double weight = statistics.weight[c];
    const Eigen::RowVectorXd offset = statistics.first.row(c) / weight;
    model.means.row(c) += offset;
    Eigen::MatrixXd sample = statistics.second[k] / weight - offset.transpose() * offset;
    sample = 0.5 * (sample + sample.transpose());
    model.covariances.push_back(floored(sample, floor_sd));
  }
  return model;
}

// A component responsible for less than d + 1 rows' worth would have a singular sample
// covariance: it has collapsed onto a few points.
bool collapsed(const Statistics& statistics, int dimensions) {
  return (statistics.weight.array() < dimensions + 1).any();
}

struct Restart {
  GaussianMixture model;
  std::vector<double> log_likelihood;
  bool converged = false;
};

// One k-means++ initialisation: the Gaussians of its hard clusters. Empty if one collapses.
std::optional<Restart> initialise(const Eigen::MatrixXd& data, const GmmOptions& options,
                                  const Eigen::VectorXd& floor_sd, int index) {
  Rng rng = Rng(options.seed).fork(static_cast<std::uint64_t>(index));
  const KMeansResult clusters = kmeans(data, kmeans_plus_plus(data, options.components, rng),
                                       options.kmeans_iterations, options.threads);
  const Statistics hard =
      assignment_statistics(data, clusters.assignment, clusters.centres, options.threads);
  if (collapsed(hard, static_cast<int>(data.cols()))) return std::nullopt;
  Restart restart;
  restart.model = maximisation(hard, clusters.centres, floor_sd);
  return restart;
}

// EM from the restart's model until an iteration gains less than `tolerance` (or the iteration
// limit); false if a component collapses on the way. A restart that has stopped before resumes
// with an M-step: its model's likelihood is already the last one recorded.
bool refine(Restart& restart, const Eigen::MatrixXd& data, const GmmOptions& options,
            const Eigen::VectorXd& floor_sd, double tolerance) {
  const int d = static_cast<int>(data.cols());
  const double n = static_cast<double>(data.rows());
  for (bool resumed = !restart.log_likelihood.empty();; resumed = false) {
    const std::optional<Density> density = Density::factorise(restart.model);
    if (!density) return false;
    const Statistics soft = expectation(restart.model, *density, data, options.threads);
    if (collapsed(soft, d)) return false;
    if (!resumed) {
      const double mean = soft.log_likelihood / n;
      const bool small_gain =
          !restart.log_likelihood.empty() && mean - restart.log_likelihood.back() < tolerance;
      restart.log_likelihood.push_back(mean);
      if (small_gain || static_cast<int>(restart.log_likelihood.size()) > options.max_iterations) {
        restart.converged = small_gain;
        return true;
      }
    }
    restart.model = maximisation(soft, restart.model.means, floor_sd);
  }
}

void check_options(const GmmOptions& options) {
  if (options.components < 1 || options.restarts < 1 || options.kmeans_iterations < 0 ||
      options.max_iterations < 0 || options.screening_rows < 1) {
    throw Error(fmt::format(
        "GMM: invalid options: {} components, {} restarts, {} k-means and {} EM iterations",
        options.components, options.restarts, options.kmeans_iterations, options.max_iterations));
  }
  if (!(options.variance_floor >= 0) || !std::isfinite(options.variance_floor) ||
      std::isnan(options.tolerance)) {
    throw Error(fmt::format("GMM: invalid options: variance floor {}, tolerance {}",
                            options.variance_floor, options.tolerance));
  }
}

// How many distinct rows the data has, counting no further than `enough`.
int distinct_rows(const Eigen::MatrixXd& data, int enough) {
  std::vector<Eigen::Index> distinct;
  for (Eigen::Index i = 0; i < data.rows() && static_cast<int>(distinct.size()) < enough; ++i) {
    const bool seen = std::any_of(distinct.begin(), distinct.end(),
                                  [&](Eigen::Index j) { return data.row(i) == data.row(j); });
    if (!seen) distinct.push_back(i);
  }
  return static_cast<int>(distinct.size());
}

// The maximum-likelihood variance of each column, by two passes over the blocks.
Eigen::VectorXd global_variance(const Eigen::MatrixXd& data, unsigned threads) {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(data.cols());
  const double n = static_cast<double>(data.rows());
  const auto block_sum = [&](Eigen::Index first, Eigen::Index count) -> Eigen::VectorXd {
    return data.middleRows(first, count).colwise().sum().transpose();
  };
  const Eigen::VectorXd mean =
      sum_over_row_blocks(data.rows(), kBlockRows, threads, zero, block_sum) / n;
  const auto block_scatter = [&](Eigen::Index first, Eigen::Index count) -> Eigen::VectorXd {
    return (data.middleRows(first, count).rowwise() - mean.transpose())
        .colwise()
        .squaredNorm()
        .transpose();
  };
  return sum_over_row_blocks(data.rows(), kBlockRows, threads, zero, block_scatter) / n;
}

// The floor's standard deviation per dimension; throws for a constant dimension, in which no
// covariance can be positive definite.
Eigen::VectorXd floor_sd(const Eigen::MatrixXd& data, const GmmOptions& options) {
  const Eigen::VectorXd variance = global_variance(data, options.threads);
  for (Eigen::Index j = 0; j < variance.size(); ++j) {
    if (!(variance[j] > 0)) {
      throw Error(
          fmt::format("GMM: dimension {} of the data is constant, so no Gaussian fits it", j + 1));
    }
  }
  return (options.variance_floor * variance).cwiseSqrt();
}

}  // namespace

Eigen::MatrixXd GaussianMixture::log_joint(const Eigen::MatrixXd& data) const {
  const Density density = factorise_or_throw(*this, data);
  Eigen::MatrixXd result(data.rows(), components());
  for (std::size_t b = 0; b < block_count(data.rows()); ++b) {
    const auto rows = block_rows(data, b);
    result.middleRows(rows.startRow(), rows.rows()) = density.log_joint(rows);
  }
  return result;
}

Eigen::MatrixXd GaussianMixture::posteriors(const Eigen::MatrixXd& data) const {
  Eigen::MatrixXd result = log_joint(data);
  normalise_rows(result);
  return result;
}

std::vector<int> GaussianMixture::assign(const Eigen::MatrixXd& data) const {
  const Eigen::MatrixXd joint = log_joint(data);
  std::vector<int> best(static_cast<std::size_t>(data.rows()));
  for (Eigen::Index i = 0; i < joint.rows(); ++i) {
    joint.row(i).maxCoeff(&best[static_cast<std::size_t>(i)]);
  }
  return best;
}

// Sums block by block exactly as the E-step does, so that it reproduces fit_gmm's figures.
double GaussianMixture::mean_log_likelihood(const Eigen::MatrixXd& data) const {
  const Density density = factorise_or_throw(*this, data);
  if (data.rows() == 0) throw Error("Gaussian mixture: no data to score");
  double sum = 0;
  for (std::size_t b = 0; b < block_count(data.rows()); ++b) {
    Eigen::MatrixXd joint = density.log_joint(block_rows(data, b));
    sum += normalise_rows(joint).sum();
  }
  return sum / static_cast<double>(data.rows());
}

namespace {

// Every `stride`-th row: the evenly spread subset on which restarts are compared.
Eigen::MatrixXd every_nth_row(const Eigen::MatrixXd& data, Eigen::Index stride) {
  Eigen::MatrixXd subset((data.rows() + stride - 1) / stride, data.cols());
  for (Eigen::Index i = 0; i < subset.rows(); ++i) subset.row(i) = data.row(i * stride);
  return subset;
}

// Runs every restart on `data` until its gains fall below the screening tolerance and returns
// the most likely, recording each one's likelihood in `fit`.
Restart best_restart(const Eigen::MatrixXd& data, const GmmOptions& options,
                     const Eigen::VectorXd& floor_deviation, GmmFit& fit) {
  std::optional<Restart> best;
  for (int r = 0; r < options.restarts; ++r) {
    std::optional<Restart> restart = initialise(data, options, floor_deviation, r);
    if (restart && !refine(*restart, data, options, floor_deviation,
                           std::max(options.tolerance, options.screening_tolerance))) {
      restart.reset();
    }
    fit.restart_log_likelihoods.push_back(restart ? restart->log_likelihood.back()
                                                  : -std::numeric_limits<double>::infinity());
    if (restart && (!best || restart->log_likelihood.back() > best->log_likelihood.back())) {
      best = std::move(restart);
      fit.restart = r;
    }
  }
  if (!best) {
    throw Error(fmt::format(
        "GMM: every one of the {} restarts collapsed a component onto fewer than {} rows; fit "
        "fewer components or raise the variance floor",
        options.restarts, data.cols() + 1));
  }
  return std::move(*best);
}

void check_data(const Eigen::MatrixXd& data, int components) {
  if (data.cols() < 1) throw Error("GMM: the data has no columns");
  if (!data.allFinite()) throw Error("GMM: the data contains a NaN or infinite value");
  const int distinct = distinct_rows(data, components);
  if (distinct < components) {
    throw Error(fmt::format("GMM: the data has fewer distinct rows ({}) than components ({})",
                            distinct, components));
  }
}

}  // namespace

// Restarts are compared on a subset of at most screening_rows rows, and only until their
// gains fall below the screening tolerance; the best one alone then climbs on the whole data
// to `tolerance`. Local optima are a matter of where the clusters lie, which a few tens of
// thousands of rows show as well as all of them, while EM's long, flat tails are where the
// time goes.
GmmFit fit_gmm(const Eigen::MatrixXd& data, const GmmOptions& options) {
  check_options(options);
  check_data(data, options.components);
  const Eigen::VectorXd floor_deviation = floor_sd(data, options);
  const Eigen::Index stride = (data.rows() + options.screening_rows - 1) / options.screening_rows;
  GmmFit fit;
  Restart best = stride > 1
                     ? best_restart(every_nth_row(data, stride), options, floor_deviation, fit)
                     : best_restart(data, options, floor_deviation, fit);
  if (stride > 1) best.log_likelihood.clear();  // the whole data's likelihood starts afresh
  if (!refine(best, data, options, floor_deviation, options.tolerance)) {
    throw Error("GMM: a component collapsed while the best restart converged");
  }
  fit.model = std::move(best.model);
  fit.log_likelihood = std::move(best.log_likelihood);
  fit.converged = best.converged;
  return fit;
}

}  // namespace lasyn
