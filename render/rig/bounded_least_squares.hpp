#pragma once

// Box-constrained least squares with ridge, L1 and temporal terms, for fitting expression
// weights to marker displacements frame after frame:
//
//   minimise  1/2 |A x - b|^2 + 1/2 x'R x + mu sum_i |x_i| + 1/2 tau |x - x_prev|^2
//   subject to lo <= x <= hi.
//
// A, R, mu, tau and the bounds belong to the object; b and x_prev to each solve. The smooth part
// is the quadratic 1/2 x'Q x - q'x with Q = A'A + R + tau I and q = A'b + tau x_prev, so the
// object keeps Q.
//
// Method: a primal active-set method (Lawson-Hanson / BVLS generalised to two-sided bounds and
// the L1 kink). Each variable is either pinned at a point (lo, hi, or 0 where mu > 0 and
// lo < 0 < hi) or free on one segment between two such points, where |x_i| is linear; on a set
// of free variables the objective is a quadratic whose minimiser is one Cholesky solve of Q's
// free block. The iterate walks towards that minimiser until a free variable meets its segment's
// end (it is pinned there); at the minimiser, every pinned variable whose one-sided directional
// derivatives say the objective falls off the point is freed on that side. Why this method: the
// answer is exact once the active set is right (the KKT conditions hold to rounding, which
// FISTA or projected gradients reach only asymptotically, slowly when shapes are correlated);
// n is small, so a dense Cholesky per step costs microseconds; and consecutive frames share
// nearly the same active set, so a warm start from the previous frame's answer usually needs
// one or two solves. Each step of positive length lowers the objective, and those of length
// zero only pin variables, so no set repeats and the method ends in finitely many steps; an
// iteration cap guards against rounding all the same, and the result says whether it
// converged. solve() is const and keeps nothing between frames (the caller passes the warm
// start), so one object may serve several threads and the answer never depends on history.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <vector>

namespace lasyn {

struct BoundedLeastSquaresProblem {
  Eigen::MatrixXd a;       // m x n: one column per shape
  Eigen::MatrixXd r;       // n x n, symmetric positive semidefinite; empty means zero
  double mu = 0;           // L1 weight, >= 0
  double tau = 0;          // weight tying x to x_prev, >= 0
  Eigen::VectorXd lo, hi;  // n bounds each; infinite ones allowed; lo = hi fixes a variable
  int max_iterations = 0;  // face solves per solve(); 0 means 10 n + 50
};

struct BoundedLeastSquaresResult {
  Eigen::VectorXd x;
  int iterations = 0;      // face solves (Cholesky factorisations) taken
  bool converged = false;  // false: the cap was hit; x is feasible and the best point reached
};

class BoundedLeastSquares {
 public:
  // Validates the problem (sizes, finite values, lo <= hi, R symmetric) and requires Q to be
  // positive definite on the variables that lo = hi does not fix: throws Error otherwise.
  explicit BoundedLeastSquares(BoundedLeastSquaresProblem problem);

  // Minimises for this frame's b (m values) and x_prev (n values; only read when tau > 0, but
  // always n values). The cold start begins at the unconstrained minimiser clipped to the box;
  // the warm start at `warm_start` (n values, e.g. the previous frame's x) clipped to the box,
  // its variables on a bound or on 0 pinned there. Throws Error on wrong sizes or non-finite
  // values.
  BoundedLeastSquaresResult solve(const Eigen::VectorXd& b, const Eigen::VectorXd& x_prev) const;
  BoundedLeastSquaresResult solve(const Eigen::VectorXd& b, const Eigen::VectorXd& x_prev,
                                  const Eigen::VectorXd& warm_start) const;

  // The same problem with the variables `held` fixed at their lower bounds (hi = lo), made
  // without forming Q again.
  BoundedLeastSquares holding_at_lower(const std::vector<Eigen::Index>& held) const;

  // The objective above at x, bounds not checked.
  double objective(const Eigen::VectorXd& b, const Eigen::VectorXd& x_prev,
                   const Eigen::VectorXd& x) const;

  Eigen::Index rows() const { return p_.a.rows(); }
  Eigen::Index cols() const { return p_.a.cols(); }
  const Eigen::MatrixXd& q_matrix() const { return q_; }

 private:
  BoundedLeastSquaresResult run(const Eigen::VectorXd& b, const Eigen::VectorXd& x_prev,
                                Eigen::VectorXd start) const;
  void check_frame(const Eigen::VectorXd& b, const Eigen::VectorXd& x_prev) const;
  void factor_unfixed();  // unfixed_ and Q's block on them

  BoundedLeastSquaresProblem p_;
  Eigen::MatrixXd q_;                      // A'A + R + tau I
  Eigen::MatrixXd abs_q_;                  // |Q|, for the rounding scale of the gradient
  std::vector<Eigen::Index> unfixed_;      // the variables with lo < hi
  Eigen::LLT<Eigen::MatrixXd> q_unfixed_;  // Q's block on them, for the cold start
};

}  // namespace lasyn
