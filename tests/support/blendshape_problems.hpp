#pragma once

// Random problems shaped like the face rig's expression-weight fits, for the bounded least
// squares tests and benchmark: m marker coordinates explained by n shapes whose columns are
// correlated the way blendshapes are (a few underlying motions shared by many shapes, left and
// right shapes of a pair nearly alike), and weights that move smoothly over frames and sometimes
// beyond [0, 1], so that bounds bind.
#include <Eigen/Core>
#include <cmath>

#include "core/rng.hpp"

namespace lasyn::testing_support {

// m x n: each column mixes 12 latent motions (decaying in spread) plus its own part; columns
// 2k and 2k + 1 are a pair that differ by a fifth of a column's size. The condition number of
// A'A comes out around 1e3 to 1e5.
inline Eigen::MatrixXd correlated_shapes(int m, int n, Rng& rng) {
  constexpr int kLatent = 12;
  Eigen::MatrixXd latent(m, kLatent);
  for (int j = 0; j < kLatent; ++j) {
    for (int i = 0; i < m; ++i) latent(i, j) = rng.normal(0, 1.0 / (1 + 0.5 * j));
  }
  Eigen::MatrixXd a(m, n);
  for (int j = 0; j < n; ++j) {
    if (j % 2 == 1) {
      for (int i = 0; i < m; ++i) a(i, j) = a(i, j - 1) + rng.normal(0, 0.2);
      continue;
    }
    Eigen::VectorXd mix(kLatent);
    for (int k = 0; k < kLatent; ++k) mix[k] = rng.normal();
    a.col(j) = latent * mix;
    for (int i = 0; i < m; ++i) a(i, j) += rng.normal(0, 0.4);
  }
  return a / std::sqrt(static_cast<double>(m));
}

// The rig's regulariser: a ridge lambda I plus gamma (x_2k - x_2k+1)^2 for each pair.
inline Eigen::MatrixXd ridge_and_pairs(int n, double lambda, double gamma) {
  Eigen::MatrixXd r = lambda * Eigen::MatrixXd::Identity(n, n);
  for (int j = 0; j + 1 < n; j += 2) {
    r(j, j) += gamma;
    r(j + 1, j + 1) += gamma;
    r(j, j + 1) -= gamma;
    r(j + 1, j) -= gamma;
  }
  return r;
}

// Weights drawn from [-0.4, 1.4] (about a fifth beyond each bound of [0, 1]).
inline Eigen::VectorXd random_weights(int n, Rng& rng) {
  Eigen::VectorXd x(n);
  for (int j = 0; j < n; ++j) x[j] = rng.uniform(-0.4, 1.4);
  return x;
}

// b = A x + noise of standard deviation `noise` per coordinate.
inline Eigen::VectorXd observe(const Eigen::MatrixXd& a, const Eigen::VectorXd& x, double noise,
                               Rng& rng) {
  Eigen::VectorXd b = a * x;
  for (Eigen::Index i = 0; i < b.size(); ++i) b[i] += rng.normal(0, noise);
  return b;
}

// Frame t of a 100 Hz sequence of weights: each weight a sinusoid of 0.3 to 1.5 Hz about 0.5
// with amplitude 0.8, so that it crosses both bounds now and then; phases and rates from `rng`
// (call with the same seed for every frame).
inline Eigen::VectorXd sequence_weights(int n, int t, Rng rng) {
  Eigen::VectorXd x(n);
  for (int j = 0; j < n; ++j) {
    const double hz = rng.uniform(0.3, 1.5), phase = rng.uniform(0, 2 * M_PI);
    x[j] = 0.5 + 0.8 * std::sin(2 * M_PI * hz * t / 100.0 + phase);
  }
  return x;
}

}  // namespace lasyn::testing_support
