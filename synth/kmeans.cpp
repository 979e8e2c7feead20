#include "synth/kmeans.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <utility>

#include "core/error.hpp"
#include "synth/row_blocks.hpp"

namespace lasyn {
namespace {

// Sums are taken over blocks of this many rows and then added in block order, so that the
// rounding, and hence every bit of the result, is the same whatever the thread count. A block's
// temporaries stay below malloc's mmap threshold, so that they are not mapped afresh each pass.
constexpr Eigen::Index kBlockRows = 1024;

// What one assignment pass over a block contributes to the next centres.
struct BlockSums {
  Eigen::MatrixXd sums;    // k x dimensions
  Eigen::VectorXd counts;  // k
  double inertia = 0;

  BlockSums(Eigen::Index k, Eigen::Index dimensions)
      : sums(Eigen::MatrixXd::Zero(k, dimensions)), counts(Eigen::VectorXd::Zero(k)) {}

  BlockSums& operator+=(const BlockSums& other) {
    sums += other.sums;
    counts += other.counts;
    inertia += other.inertia;
    return *this;
  }
};

// Assigns each of `rows` to its nearest centre (the lowest index on ties), writing the choices
// to `nearest`. Everything is computed a coordinate or a centre at a time over the whole block,
// which keeps the loops long and vectorised: a row of column-major data is scattered over as
// many cache lines as it has coordinates, and adding rows one by one into k sums chains every
// addition to the previous one.
template <typename Rows>
BlockSums assign_block(const Rows& rows, const Eigen::MatrixXd& centres, int* nearest) {
  const Eigen::Index k = centres.rows();
  const auto squared_distance = [&](Eigen::Index c) {
    Eigen::ArrayXd distance = Eigen::ArrayXd::Zero(rows.rows());
    for (Eigen::Index j = 0; j < rows.cols(); ++j) {
      distance += (rows.col(j).array() - centres(c, j)).square();
    }
    return distance;
  };
  Eigen::ArrayXd best_distance = squared_distance(0);
  Eigen::ArrayXi best = Eigen::ArrayXi::Zero(rows.rows());
  for (Eigen::Index c = 1; c < k; ++c) {
    const Eigen::ArrayXd distance = squared_distance(c);
    const auto closer = distance < best_distance;
    best = closer.select(static_cast<int>(c), best);
    best_distance = closer.select(distance, best_distance);
  }
  Eigen::Map<Eigen::ArrayXi>(nearest, rows.rows()) = best;
  BlockSums block(k, rows.cols());
  block.inertia = best_distance.sum();
  for (Eigen::Index c = 0; c < k; ++c) {
    const Eigen::VectorXd member = (best == static_cast<int>(c)).cast<double>().matrix();
    block.counts[c] = member.sum();
    for (Eigen::Index j = 0; j < rows.cols(); ++j) block.sums(c, j) = member.dot(rows.col(j));
  }
  return block;
}

struct Assignment {
  std::vector<int> nearest;
  BlockSums totals;
};

Assignment assign(const Eigen::MatrixXd& data, const Eigen::MatrixXd& centres, unsigned threads) {
  const Eigen::Index n = data.rows();
  const BlockSums zero(centres.rows(), centres.cols());
  Assignment result{std::vector<int>(static_cast<std::size_t>(n)), zero};
  result.totals = sum_over_row_blocks(
      n, kBlockRows, threads, zero, [&](Eigen::Index first, Eigen::Index count) {
        return assign_block(data.middleRows(first, count), centres, result.nearest.data() + first);
      });
  return result;
}

// The mean of every centre's rows; a centre without rows stays where it is.
void move_centres(const BlockSums& totals, Eigen::MatrixXd& centres) {
  for (Eigen::Index c = 0; c < centres.rows(); ++c) {
    if (totals.counts[c] > 0) centres.row(c) = totals.sums.row(c) / totals.counts[c];
  }
}

// Draws an index with probability proportional to `weights[i]`, all >= 0 with a positive sum.
Eigen::Index draw_proportional(const Eigen::VectorXd& weights, double total, Rng& rng) {
  const double target = rng.uniform() * total;
  double cumulative = 0;
  Eigen::Index last_positive = 0;
  for (Eigen::Index i = 0; i < weights.size(); ++i) {
    if (weights[i] <= 0) continue;
    cumulative += weights[i];
    if (target < cumulative) return i;
    last_positive = i;
  }
  // Only rounding of the running sum can land here.
  return last_positive;
}

}  // namespace

Eigen::MatrixXd kmeans_plus_plus(const Eigen::MatrixXd& data, int k, Rng& rng) {
  const Eigen::Index n = data.rows();
  if (k < 1) throw Error(fmt::format("k-means++: cannot seed {} centres", k));
  if (n == 0) throw Error("k-means++: no data");
  Eigen::MatrixXd centres(k, data.cols());
  centres.row(0) = data.row(rng.integer(0, static_cast<int>(n - 1)));
  Eigen::VectorXd distance = (data.rowwise() - centres.row(0)).rowwise().squaredNorm();
  for (int c = 1; c < k; ++c) {
    // Every row lies on a centre exactly when only c distinct rows exist.
    const double total = distance.sum();
    if (!(total > 0)) {
      throw Error(fmt::format(
          "k-means++: the data has fewer distinct rows ({}) than centres asked for ({})", c, k));
    }
    centres.row(c) = data.row(draw_proportional(distance, total, rng));
    distance = distance.cwiseMin((data.rowwise() - centres.row(c)).rowwise().squaredNorm());
  }
  return centres;
}

KMeansResult kmeans(const Eigen::MatrixXd& data, Eigen::MatrixXd centres, int max_iterations,
                    unsigned threads) {
  if (centres.rows() < 1 || centres.cols() != data.cols()) {
    throw Error(fmt::format("k-means: {} x {} centres do not fit data of {} columns",
                            centres.rows(), centres.cols(), data.cols()));
  }
  KMeansResult result;
  Assignment current = assign(data, centres, threads);
  while (result.iterations < max_iterations) {
    move_centres(current.totals, centres);
    Assignment next = assign(data, centres, threads);
    ++result.iterations;
    const bool changed = next.nearest != current.nearest;
    current = std::move(next);
    if (!changed) break;
  }
  result.centres = std::move(centres);
  result.assignment = std::move(current.nearest);
  result.inertia = current.totals.inertia;
  return result;
}

}  // namespace lasyn
