#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/rng.hpp"

namespace lasyn {

// k-means++ seeding (Arthur and Vassilvitskii, 2007): the first centre is a uniformly chosen
// row, each next one a row drawn with probability proportional to its squared distance to the
// nearest centre so far. Returns k x dimensions centres. Throws Error when the data has fewer
// than k distinct rows.
Eigen::MatrixXd kmeans_plus_plus(const Eigen::MatrixXd& data, int k, Rng& rng);

struct KMeansResult {
  Eigen::MatrixXd centres;      // k x dimensions
  std::vector<int> assignment;  // nearest centre of each row
  double inertia = 0;           // sum of squared distances to the assigned centres
  int iterations = 0;
};

// Lloyd iterations from `centres` until no assignment changes or `max_iterations`. A centre
// that loses all its rows keeps its position. Deterministic whatever `threads` is.
KMeansResult kmeans(const Eigen::MatrixXd& data, Eigen::MatrixXd centres, int max_iterations,
                    unsigned threads = 0);

}  // namespace lasyn
