#include "render/rig/bounded_least_squares.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/rng.hpp"
#include "tests/support/blendshape_problems.hpp"
#include "tests/support/error_text.hpp"

namespace lasyn {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using testing_support::correlated_shapes;
using testing_support::error_of;
using testing_support::observe;
using testing_support::random_weights;
using testing_support::ridge_and_pairs;

BoundedLeastSquaresProblem problem(MatrixXd a, MatrixXd r, double mu, double tau, double lo,
                                   double hi) {
  const Eigen::Index n = a.cols();
  return {
      std::move(a), std::move(r), mu, tau, VectorXd::Constant(n, lo), VectorXd::Constant(n, hi)};
}

// The KKT conditions, from the problem's own terms (not the solver's Q): with g the gradient of
// the smooth part, a variable strictly inside its box and off 0 has g + mu sign(x) = 0, one at 0
// inside the box has |g| <= mu, one at lo has g + mu s >= 0 and one at hi has g + mu s <= 0 (s
// the sign of x beside the bound, inside the box). Returns the worst violation, relative to the
// largest sum of the gradient's terms' magnitudes; +inf when x leaves the box.
double kkt_violation(const BoundedLeastSquaresProblem& p, const VectorXd& b, const VectorXd& x_prev,
                     const VectorXd& x) {
  const MatrixXd r = p.r.size() == 0 ? MatrixXd::Zero(x.size(), x.size()) : p.r;
  const VectorXd g = p.a.transpose() * (p.a * x - b) + r * x + p.tau * (x - x_prev);
  const VectorXd terms =
      p.a.cwiseAbs().transpose() * (p.a.cwiseAbs() * x.cwiseAbs() + b.cwiseAbs()) +
      r.cwiseAbs() * x.cwiseAbs() + p.tau * (x.cwiseAbs() + x_prev.cwiseAbs());
  const double scale = terms.maxCoeff() + p.mu;
  double worst = 0;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double lo = p.lo[i], hi = p.hi[i];
    if (x[i] < lo || x[i] > hi) return std::numeric_limits<double>::infinity();
    if (lo == hi) continue;
    double violation = 0;
    if (x[i] == lo) {
      violation = std::max(0.0, -(g[i] + p.mu * (lo >= 0 ? 1 : -1)));
    } else if (x[i] == hi) {
      violation = std::max(0.0, g[i] + p.mu * (hi > 0 ? 1 : -1));
    } else if (x[i] == 0 && p.mu > 0) {
      violation = std::max(0.0, std::abs(g[i]) - p.mu);
    } else {
      violation = std::abs(g[i] + p.mu * (x[i] > 0 ? 1 : -1));
    }
    worst = std::max(worst, violation / scale);
  }
  return worst;
}

// Every assignment of the n variables to lo, hi, 0 (when the kink lies inside the box), or free
// on the positive or negative side: on each, the free variables' minimiser is one linear solve;
// the lowest objective among those that stay on their sides is the optimum. 5^n solves: an
// oracle for small n that shares nothing with the active-set walk.
VectorXd enumerate_optimum(const BoundedLeastSquaresProblem& p, const VectorXd& b,
                           const VectorXd& x_prev) {
  const int n = static_cast<int>(p.a.cols());
  const MatrixXd q = p.a.transpose() * p.a + p.r + p.tau * MatrixXd::Identity(n, n);
  const VectorXd c = p.a.transpose() * b + p.tau * x_prev;
  const BoundedLeastSquares solver(p);
  int total = 1;
  for (int i = 0; i < n; ++i) total *= 5;
  double best = std::numeric_limits<double>::infinity();
  VectorXd best_x;
  for (int code = 0; code < total; ++code) {
    VectorXd x = VectorXd::Zero(n), sign = VectorXd::Zero(n);
    std::vector<int> free;
    bool possible = true;
    for (int i = 0, rest = code; i < n; ++i, rest /= 5) {
      const int state = rest % 5;
      if (state == 0) x[i] = p.lo[i];
      if (state == 1) x[i] = p.hi[i];
      if (state == 2) possible &= p.lo[i] <= 0 && 0 <= p.hi[i];  // x = 0
      if (state >= 3) free.push_back(i), sign[i] = state == 3 ? 1 : -1;
    }
    if (!possible) continue;
    const int k = static_cast<int>(free.size());
    MatrixXd qff(k, k);
    VectorXd rhs(k);
    const VectorXd coupling = q * x;
    for (int r = 0; r < k; ++r) {
      rhs[r] = c[free[r]] - p.mu * sign[free[r]] - coupling[free[r]];
      for (int s = 0; s < k; ++s) qff(r, s) = q(free[r], free[s]);
    }
    const VectorXd y = k > 0 ? VectorXd(qff.ldlt().solve(rhs)) : VectorXd();
    for (int r = 0; r < k; ++r) {
      const int i = free[r];
      x[i] = y[r];
      possible &= p.lo[i] <= y[r] && y[r] <= p.hi[i] && sign[i] * y[r] >= 0;
    }
    if (!possible) continue;
    const double f = solver.objective(b, x_prev, x);
    if (f < best) best = f, best_x = x;
  }
  return best_x;
}

TEST(BoundedLeastSquares, MeetsTheKktConditionsOnRandomRigProblems) {
  Rng rng(7);
  int at_bounds = 0, at_zero = 0, inside = 0;
  double worst = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 53;
    const double mu = trial % 3 == 0 ? 0 : 0.02 * (trial % 3);
    const double tau = trial % 4 == 0 ? 0 : 0.1;
    const double lo = trial % 5 == 4 ? -0.5 : 0;  // lo < 0 puts the L1 kink inside the box
    BoundedLeastSquaresProblem p =
        problem(correlated_shapes(99, n, rng), ridge_and_pairs(n, 1e-3, 0.05), mu, tau, lo, 1);
    p.lo[5] = p.hi[5] = 0;  // a shape switched off
    const BoundedLeastSquares solver(p);
    const VectorXd b = observe(p.a, random_weights(n, rng), 0.05, rng);
    const VectorXd x_prev = random_weights(n, rng).cwiseMax(0).cwiseMin(1);
    const BoundedLeastSquaresResult cold = solver.solve(b, x_prev);
    const BoundedLeastSquaresResult warm = solver.solve(b, x_prev, x_prev);
    ASSERT_TRUE(cold.converged && warm.converged) << "trial " << trial;
    worst =
        std::max({worst, kkt_violation(p, b, x_prev, cold.x), kkt_violation(p, b, x_prev, warm.x)});
    EXPECT_LT((cold.x - warm.x).cwiseAbs().maxCoeff(), 1e-9) << "trial " << trial;
    for (int i = 0; i < n; ++i) {
      const double xi = cold.x[i];
      (xi == p.lo[i] || xi == p.hi[i] ? at_bounds : (xi == 0 ? at_zero : inside)) += 1;
    }
  }
  EXPECT_LT(worst, 1e-12);
  // The problems exercise every kind of KKT condition.
  EXPECT_GT(at_bounds, 500);
  EXPECT_GT(at_zero, 20);
  EXPECT_GT(inside, 500);
}

TEST(BoundedLeastSquares, FindsTheOptimumThatEnumeratingEveryActiveSetFinds) {
  Rng rng(11);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 6;
    const double mu = trial % 2 == 0 ? 0 : rng.uniform(0.01, 0.2);
    const double tau = trial % 3 == 0 ? 0 : rng.uniform(0, 0.5);
    BoundedLeastSquaresProblem p =
        problem(correlated_shapes(12, n, rng), ridge_and_pairs(n, 1e-2, 0.1), mu, tau, 0, 1);
    for (int i = 0; i < n; ++i) {
      p.lo[i] = rng.chance(0.5) ? rng.uniform(-1, 0) : 0;
      p.hi[i] = rng.uniform(0.2, 1.5);
    }
    const VectorXd b = observe(p.a, 1.5 * random_weights(n, rng), 0.05, rng);
    const VectorXd x_prev = random_weights(n, rng);
    const VectorXd truth = enumerate_optimum(p, b, x_prev);
    const BoundedLeastSquaresResult result = BoundedLeastSquares(p).solve(b, x_prev);
    ASSERT_TRUE(result.converged);
    EXPECT_LT((result.x - truth).cwiseAbs().maxCoeff(), 1e-10) << "trial " << trial;
  }
}

// With A diagonal and R = 0 the problem separates; each variable's answer is its soft-
// thresholded least-squares value, clipped to the box.
TEST(BoundedLeastSquares, SolvesASeparableProblemInClosedForm) {
  Rng rng(3);
  const int n = 40;
  VectorXd d(n), b(n), x_prev(n), lo(n), hi(n);
  for (int i = 0; i < n; ++i) {
    d[i] = rng.uniform(0.1, 3);
    b[i] = rng.uniform(-2, 3);
    x_prev[i] = rng.uniform(-1, 1);
    lo[i] = rng.chance(0.5) ? 0 : rng.uniform(-1, 0);
    hi[i] = rng.uniform(0.1, 1);
  }
  const double mu = 0.3, tau = 0.2;
  const BoundedLeastSquares solver({d.asDiagonal().toDenseMatrix(), {}, mu, tau, lo, hi});
  const BoundedLeastSquaresResult result = solver.solve(b, x_prev);
  ASSERT_TRUE(result.converged);
  for (int i = 0; i < n; ++i) {
    const double linear = d[i] * b[i] + tau * x_prev[i];
    const double shrunk = std::copysign(std::max(std::abs(linear) - mu, 0.0), linear);
    const double expected = std::clamp(shrunk / (d[i] * d[i] + tau), lo[i], hi[i]);
    EXPECT_NEAR(result.x[i], expected, 1e-14) << "variable " << i;
  }
}

TEST(BoundedLeastSquares, TheL1TermSetsWeightsExactlyToZero) {
  Rng rng(5);
  const int n = 53;
  const MatrixXd a = correlated_shapes(99, n, rng);
  VectorXd truth = random_weights(n, rng).cwiseMax(0).cwiseMin(1);
  for (int i = 0; i < n; i += 3) truth[i] = 0.03;  // small weights that L1 should remove
  const VectorXd b = observe(a, truth, 0.02, rng), x_prev = VectorXd::Zero(n);
  int previous_zeros = -1;
  for (const double mu : {0.0, 0.005, 0.02, 0.08}) {
    for (const double lo : {0.0, -1.0}) {  // 0 a bound, then a kink inside the box
      const BoundedLeastSquaresProblem p = problem(a, ridge_and_pairs(n, 1e-3, 0), mu, 0, lo, 1);
      const BoundedLeastSquaresResult result = BoundedLeastSquares(p).solve(b, x_prev);
      ASSERT_TRUE(result.converged);
      EXPECT_LT(kkt_violation(p, b, x_prev, result.x), 1e-12);
      const int zeros = static_cast<int>((result.x.array() == 0).count());
      if (lo == 0) {
        EXPECT_GT(zeros, previous_zeros) << "mu " << mu;
        previous_zeros = zeros;
      }
      if (mu >= 0.02) {
        EXPECT_GE(zeros, lo == 0 ? 18 : 10) << "mu " << mu << ", lo " << lo;
      }
      if (mu == 0 && lo < 0) {
        EXPECT_EQ(zeros, 0);
      }
    }
  }
}

TEST(BoundedLeastSquares, TheTemporalTermPullsTowardsThePreviousFrame) {
  Rng rng(9);
  const int n = 53;
  const MatrixXd a = correlated_shapes(99, n, rng);
  const VectorXd b = observe(a, random_weights(n, rng), 0.05, rng);
  const VectorXd x_prev = random_weights(n, rng).cwiseMax(0).cwiseMin(1);
  double previous = std::numeric_limits<double>::infinity();
  for (const double tau : {0.0, 0.01, 0.1, 1.0, 10.0, 1e6}) {
    const BoundedLeastSquaresProblem p = problem(a, ridge_and_pairs(n, 1e-3, 0.05), 0, tau, 0, 1);
    const BoundedLeastSquaresResult result = BoundedLeastSquares(p).solve(b, x_prev);
    ASSERT_TRUE(result.converged);
    EXPECT_LT(kkt_violation(p, b, x_prev, result.x), 1e-12);
    const double distance = (result.x - x_prev).norm();
    EXPECT_LT(distance, previous) << "tau " << tau;
    previous = distance;
  }
  EXPECT_LT(previous, 1e-4);
}

TEST(BoundedLeastSquares, KeepsSwitchedOffShapesAtZero) {
  Rng rng(13);
  const int n = 20;
  MatrixXd a = correlated_shapes(99, n, rng);
  a.col(3).setZero();  // a shape with no effect: Q is singular there, but it is fixed
  BoundedLeastSquaresProblem p = problem(a, {}, 0.01, 0, 0, 1);
  for (const int off : {3, 4, 11}) p.lo[off] = p.hi[off] = 0;
  p.lo[7] = p.hi[7] = 0.25;
  const BoundedLeastSquares solver(p);
  VectorXd wanted = VectorXd::Constant(n, 0.6);  // b asks for the switched-off shapes too
  const VectorXd b = a * wanted, x_prev = VectorXd::Zero(n);
  for (const BoundedLeastSquaresResult& result :
       {solver.solve(b, x_prev), solver.solve(b, x_prev, VectorXd::Constant(n, 0.6))}) {
    ASSERT_TRUE(result.converged);
    EXPECT_EQ(result.x[3], 0);
    EXPECT_EQ(result.x[4], 0);
    EXPECT_EQ(result.x[11], 0);
    EXPECT_EQ(result.x[7], 0.25);
    EXPECT_LT(kkt_violation(p, b, x_prev, result.x), 1e-12);
  }
}

// Consecutive frames of a smooth sequence share most of their active set, so the previous
// answer is a start that needs fewer face solves than the cold start, to the same answer (on
// these 100 frames, 2.3 per frame against 4.5).
TEST(BoundedLeastSquares, AWarmStartFromThePreviousFrameSavesSolves) {
  Rng rng(17);
  const int n = 53;
  const BoundedLeastSquaresProblem p =
      problem(correlated_shapes(99, n, rng), ridge_and_pairs(n, 1e-3, 0.05), 0.005, 0.05, 0, 1);
  const BoundedLeastSquares solver(p);
  const Rng sequence(23);
  VectorXd x = VectorXd::Zero(n);
  int cold_solves = 0, warm_solves = 0;
  for (int t = 0; t < 100; ++t) {
    const VectorXd b = observe(p.a, testing_support::sequence_weights(n, t, sequence), 0.01, rng);
    const BoundedLeastSquaresResult cold = solver.solve(b, x);
    const BoundedLeastSquaresResult warm = solver.solve(b, x, x);
    ASSERT_TRUE(cold.converged && warm.converged);
    EXPECT_LT((cold.x - warm.x).cwiseAbs().maxCoeff(), 1e-9) << "frame " << t;
    cold_solves += cold.iterations;
    warm_solves += warm.iterations;
    x = warm.x;
  }
  EXPECT_LT(warm_solves, 0.6 * cold_solves) << cold_solves << " cold, " << warm_solves << " warm";
}

// Pairs of shapes 1e-4 apart and a ridge of 1e-9 put Q's condition number above 1e10,
// where multipliers carry rounding noise of their own; the walk must still end, converged.
TEST(BoundedLeastSquares, ConvergesWhenShapesAreNearlyDependent) {
  Rng rng(29);
  const int n = 53;
  MatrixXd a = correlated_shapes(99, n, rng);
  for (int j = 1; j < n; j += 2) {
    for (int i = 0; i < 99; ++i) a(i, j) = a(i, j - 1) + rng.normal(0, 1e-4 / std::sqrt(99.0));
  }
  for (const double mu : {0.0, 1e-3}) {
    const BoundedLeastSquaresProblem p = problem(a, ridge_and_pairs(n, 1e-9, 0), mu, 0, 0, 1);
    const BoundedLeastSquares solver(p);
    const Eigen::SelfAdjointEigenSolver<MatrixXd> eigen(solver.q_matrix());
    const double condition = eigen.eigenvalues()[n - 1] / eigen.eigenvalues()[0];
    EXPECT_GT(condition, 1e10);
    for (int trial = 0; trial < 20; ++trial) {
      const VectorXd b = observe(a, random_weights(n, rng), 0.05, rng), x_prev = VectorXd::Zero(n);
      const BoundedLeastSquaresResult cold = solver.solve(b, x_prev);
      const BoundedLeastSquaresResult warm = solver.solve(b, x_prev, VectorXd::Constant(n, 0.5));
      ASSERT_TRUE(cold.converged && warm.converged) << "trial " << trial;
      EXPECT_LT(kkt_violation(p, b, x_prev, cold.x), 1e-10) << "trial " << trial;
      EXPECT_LT(std::abs(solver.objective(b, x_prev, cold.x) - solver.objective(b, x_prev, warm.x)),
                1e-12 * solver.objective(b, x_prev, cold.x));
    }
  }
}

TEST(BoundedLeastSquares, ReportsTheIterationCap) {
  Rng rng(19);
  BoundedLeastSquaresProblem p =
      problem(correlated_shapes(99, 53, rng), ridge_and_pairs(53, 1e-3, 0), 0, 0, 0, 1);
  p.max_iterations = 2;
  const BoundedLeastSquares solver(p);
  const VectorXd b = observe(p.a, random_weights(53, rng), 0.05, rng);
  const BoundedLeastSquaresResult result = solver.solve(b, VectorXd::Zero(53));
  EXPECT_FALSE(result.converged);
  EXPECT_EQ(result.iterations, 2);
  EXPECT_TRUE((result.x.array() >= 0).all() && (result.x.array() <= 1).all());
}

TEST(BoundedLeastSquares, RejectsBadProblemsAndFrames) {
  const MatrixXd a = MatrixXd::Identity(3, 2);
  const VectorXd lo = VectorXd::Zero(2), hi = VectorXd::Ones(2);
  const auto make = [&](BoundedLeastSquaresProblem p) {
    return error_of([&] { BoundedLeastSquares solver(std::move(p)); });
  };
  EXPECT_EQ(make({MatrixXd(0, 2), {}, 0, 0, lo, hi}),
            "bounded least squares: A is 0 x 2, expected at least one row and column");
  MatrixXd nan_a = a;
  nan_a(1, 1) = NAN;
  EXPECT_EQ(make({nan_a, {}, 0, 0, lo, hi}),
            "bounded least squares: A has a value that is not finite");
  EXPECT_EQ(make({a, MatrixXd::Identity(3, 3), 0, 0, lo, hi}),
            "bounded least squares: R is 3 x 3, expected 2 x 2 (A has 2 columns)");
  MatrixXd skew = MatrixXd::Zero(2, 2);
  skew(0, 1) = 1;
  EXPECT_EQ(make({a, skew, 0, 0, lo, hi}), "bounded least squares: R is not symmetric");
  EXPECT_EQ(make({a, {}, -1, 0, lo, hi}), "bounded least squares: mu is -1, expected >= 0");
  EXPECT_EQ(make({a, {}, 0, NAN, lo, hi}), "bounded least squares: tau is nan, expected >= 0");
  EXPECT_EQ(make({a, {}, 0, 0, VectorXd::Zero(3), hi}),
            "bounded least squares: lo has 3 values, expected 2");
  EXPECT_EQ(make({a, {}, 0, 0, lo, VectorXd::Constant(2, -1)}),
            "bounded least squares: variable 0 has bounds [0, -1], expected lo <= "
            "hi with lo < inf and hi > -inf");
  // Two equal columns: Q is singular unless a ridge, tau or a fixed variable removes it.
  const MatrixXd twins = MatrixXd::Ones(3, 2);
  const std::string singular =
      "bounded least squares: Q = A'A + R + tau I is singular or nearly so on the variables that "
      "lo = hi leaves free (eigenvalues from ";
  EXPECT_EQ(make({twins, {}, 0, 0, lo, hi}).substr(0, singular.size()), singular);
  EXPECT_EQ(make({twins, {}, 0, 1e-3, lo, hi}), "no error");
  EXPECT_EQ(make({twins, {}, 0, 0, lo, VectorXd::Zero(2)}), "no error");

  const BoundedLeastSquares solver({a, {}, 0, 0, lo, hi});
  EXPECT_EQ(error_of([&] { solver.solve(VectorXd::Zero(2), lo); }),
            "bounded least squares: b has 2 values, expected 3");
  EXPECT_EQ(error_of([&] { solver.solve(VectorXd::Constant(3, INFINITY), lo); }),
            "bounded least squares: b has a value that is not finite");
  EXPECT_EQ(error_of([&] { solver.solve(VectorXd::Zero(3), VectorXd::Zero(1)); }),
            "bounded least squares: x_prev has 1 values, expected 2");
  EXPECT_EQ(error_of([&] { solver.solve(VectorXd::Zero(3), lo, VectorXd::Constant(2, NAN)); }),
            "bounded least squares: warm_start has a value that is not finite");
}

}  // namespace
}  // namespace lasyn
