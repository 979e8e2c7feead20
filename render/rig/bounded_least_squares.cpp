#include "render/rig/bounded_least_squares.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "core/error.hpp"

namespace lasyn {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kEps = std::numeric_limits<double>::epsilon();
// Q's condition number beyond which the problem counts as singular: the free-set solves would
// lose all but four digits.
constexpr double kConditionLimit = 1e12;

[[noreturn]] void fail(const std::string& message) {
  throw Error("bounded least squares: " + message);
}

std::string count(Index n) { return std::to_string(n); }

std::string number(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", x);
  return text;
}

void require_finite(const MatrixXd& m, const std::string& name) {
  if (!m.allFinite()) fail(name + " has a value that is not finite");
}

void require_size(const VectorXd& v, Index n, const std::string& name) {
  if (v.size() != n) fail(name + " has " + count(v.size()) + " values, expected " + count(n));
}

void check_problem(const BoundedLeastSquaresProblem& p) {
  const Index n = p.a.cols();
  if (p.a.rows() == 0 || n == 0) {
    fail("A is " + count(p.a.rows()) + " x " + count(n) + ", expected at least one row and column");
  }
  require_finite(p.a, "A");
  if (p.r.size() != 0) {
    if (p.r.rows() != n || p.r.cols() != n) {
      fail("R is " + count(p.r.rows()) + " x " + count(p.r.cols()) + ", expected " + count(n) +
           " x " + count(n) + " (A has " + count(n) + " columns)");
    }
    require_finite(p.r, "R");
    if ((p.r - p.r.transpose()).cwiseAbs().maxCoeff() > 1e-10 * p.r.cwiseAbs().maxCoeff()) {
      fail("R is not symmetric");
    }
  }
  if (!(std::isfinite(p.mu) && p.mu >= 0)) fail("mu is " + number(p.mu) + ", expected >= 0");
  if (!(std::isfinite(p.tau) && p.tau >= 0)) {
    fail("tau is " + number(p.tau) + ", expected >= 0");
  }
  require_size(p.lo, n, "lo");
  require_size(p.hi, n, "hi");
  for (Index i = 0; i < n; ++i) {
    const double lo = p.lo[i], hi = p.hi[i];
    if (std::isnan(lo) || std::isnan(hi) || lo > hi || lo == INFINITY || hi == -INFINITY) {
      fail("variable " + count(i) + " has bounds [" + number(lo) + ", " + number(hi) +
           "], expected lo <= hi with lo < inf and hi > -inf");
    }
  }
  if (p.max_iterations < 0) fail("max_iterations is negative");
}

MatrixXd principal_block(const MatrixXd& q, const std::vector<Index>& indices) {
  const Index k = static_cast<Index>(indices.size());
  MatrixXd block(k, k);
  for (Index c = 0; c < k; ++c) {
    for (Index r = 0; r < k; ++r) block(r, c) = q(indices[r], indices[c]);
  }
  return block;
}

void check_positive_definite(const MatrixXd& q_unfixed) {
  if (q_unfixed.size() == 0) return;
  const VectorXd eigenvalues =
      Eigen::SelfAdjointEigenSolver<MatrixXd>(q_unfixed, Eigen::EigenvaluesOnly).eigenvalues();
  const double smallest = eigenvalues[0], largest = eigenvalues[eigenvalues.size() - 1];
  if (!(smallest * kConditionLimit > largest)) {
    fail(
        "Q = A'A + R + tau I is singular or nearly so on the variables that lo = hi leaves free "
        "(eigenvalues from " +
        number(smallest) + " to " + number(largest) + "): add a ridge to R or make tau > 0");
  }
}

// Where the iterate stands: each variable pinned at a point (lo, hi, or 0 when 0 is a kink of
// the objective inside the box) or free on the segment between two neighbouring points, where
// the L1 term is linear with slope mu * sign.
class ActiveSet {
 public:
  ActiveSet(const BoundedLeastSquaresProblem& p, VectorXd start)
      : p_(p),
        x_(std::move(start)),
        pinned_(x_.size()),
        sign_(x_.size()),
        seg_lo_(x_.size()),
        seg_hi_(x_.size()) {
    for (Index i = 0; i < x_.size(); ++i) place(i);
  }

  const VectorXd& x() const { return x_; }
  bool pinned(Index i) const { return pinned_[i]; }
  double sign(Index i) const { return sign_[i]; }
  bool fixed(Index i) const { return p_.lo[i] == p_.hi[i]; }

  std::vector<Index> free_indices() const {
    std::vector<Index> indices;
    for (Index i = 0; i < x_.size(); ++i) {
      if (!pinned_[i]) indices.push_back(i);
    }
    return indices;
  }

  // Moves the free variables towards `target` until the first meets its segment's end and pins
  // those that do; returns the step length in [0, 1].
  double step_towards(const std::vector<Index>& free, const VectorXd& target) {
    double alpha = 1;
    for (std::size_t k = 0; k < free.size(); ++k) alpha = std::min(alpha, room(free[k], target[k]));
    for (std::size_t k = 0; k < free.size(); ++k) {
      const Index i = free[k];
      if (room(i, target[k]) <= alpha && alpha < 1) {
        pin(i, target[k] < x_[i] ? seg_lo_[i] : seg_hi_[i]);
      } else {
        x_[i] = std::clamp(x_[i] + alpha * (target[k] - x_[i]), seg_lo_[i], seg_hi_[i]);
      }
    }
    return alpha;
  }

  // The slopes of the objective leaving pinned variable i's point to the right and to the left
  // (+inf where the box ends), given the smooth part's gradient g there.
  double slope_right(Index i, double g) const {
    if (x_[i] >= p_.hi[i]) return INFINITY;
    return g + p_.mu * (x_[i] >= 0 ? 1 : -1);
  }
  double slope_left(Index i, double g) const {
    if (x_[i] <= p_.lo[i]) return INFINITY;
    return -g - p_.mu * (x_[i] > 0 ? 1 : -1);
  }

  void release(Index i, bool rightwards) {
    free_on(i, rightwards ? (x_[i] >= 0 ? 1 : -1) : (x_[i] > 0 ? 1 : -1));
  }

 private:
  bool kink_inside(Index i) const { return p_.mu > 0 && p_.lo[i] < 0 && 0 < p_.hi[i]; }

  void place(Index i) {
    x_[i] = std::clamp(x_[i], p_.lo[i], p_.hi[i]);
    if (fixed(i) || x_[i] == p_.lo[i] || x_[i] == p_.hi[i] || (x_[i] == 0 && kink_inside(i))) {
      pin(i, x_[i]);
    } else {
      free_on(i, x_[i] >= 0 ? 1 : -1);
    }
  }

  void pin(Index i, double point) {
    pinned_[i] = true;
    x_[i] = point;
  }

  void free_on(Index i, double sign) {
    pinned_[i] = false;
    sign_[i] = sign;
    seg_lo_[i] = kink_inside(i) && sign > 0 ? 0.0 : p_.lo[i];
    seg_hi_[i] = kink_inside(i) && sign < 0 ? 0.0 : p_.hi[i];
  }

  // How far along the way to `target` free variable i may go before leaving its segment.
  double room(Index i, double target) const {
    const double d = target - x_[i];
    if (d < 0) return (seg_lo_[i] - x_[i]) / d;
    if (d > 0) return (seg_hi_[i] - x_[i]) / d;
    return INFINITY;
  }

  const BoundedLeastSquaresProblem& p_;
  VectorXd x_;
  std::vector<char> pinned_;
  VectorXd sign_, seg_lo_, seg_hi_;
};

// The minimiser of the objective over the free variables, the pinned ones where they are:
// Q_FF x_F = q_F - mu sign_F - Q_FP x_P.
VectorXd face_minimiser(const MatrixXd& q_matrix, const VectorXd& q, double mu,
                        const ActiveSet& set, const std::vector<Index>& free) {
  VectorXd pinned_part = set.x();
  for (const Index i : free) pinned_part[i] = 0;
  const VectorXd coupling = q_matrix * pinned_part;
  VectorXd rhs(static_cast<Index>(free.size()));
  for (std::size_t k = 0; k < free.size(); ++k) {
    const Index i = free[k];
    rhs[k] = q[i] - mu * set.sign(i) - coupling[i];
  }
  const Eigen::LLT<MatrixXd> factor(principal_block(q_matrix, free));
  if (factor.info() != Eigen::Success) fail("the Cholesky factorisation of Q's free block failed");
  return factor.solve(rhs);
}

struct Release {
  Index i;
  bool rightwards;
  double slope;  // < 0
};

// The pinned variables (not fixed, not held) off whose point the objective falls, steepest
// first. A slope counts when it is below rounding: 32 n eps times the magnitudes summed in the
// gradient.
std::vector<Release> releases(const MatrixXd& q_matrix, const MatrixXd& abs_q, const VectorXd& q,
                              double mu, const ActiveSet& set, const std::vector<char>& held) {
  const Index n = set.x().size();
  const VectorXd g = q_matrix * set.x() - q;
  const VectorXd scale = abs_q * set.x().cwiseAbs() + q.cwiseAbs();
  std::vector<Release> found;
  for (Index i = 0; i < n; ++i) {
    if (!set.pinned(i) || set.fixed(i) || held[i]) continue;
    const double right = set.slope_right(i, g[i]), left = set.slope_left(i, g[i]);
    const double slope = std::min(right, left);
    if (slope < -32 * n * kEps * (scale[i] + mu)) found.push_back({i, right < left, slope});
  }
  std::stable_sort(found.begin(), found.end(),
                   [](const Release& a, const Release& b) { return a.slope < b.slope; });
  return found;
}

}  // namespace

BoundedLeastSquares::BoundedLeastSquares(BoundedLeastSquaresProblem problem)
    : p_(std::move(problem)) {
  check_problem(p_);
  const Index n = p_.a.cols();
  if (p_.r.size() == 0) p_.r = MatrixXd::Zero(n, n);
  p_.r = 0.5 * (p_.r + p_.r.transpose());
  if (p_.max_iterations == 0) p_.max_iterations = static_cast<int>(10 * n + 50);
  q_ = p_.a.transpose() * p_.a + p_.r;
  q_.diagonal().array() += p_.tau;
  abs_q_ = q_.cwiseAbs();
  factor_unfixed();
}

void BoundedLeastSquares::factor_unfixed() {
  unfixed_.clear();
  for (Index i = 0; i < cols(); ++i) {
    if (p_.lo[i] < p_.hi[i]) unfixed_.push_back(i);
  }
  const MatrixXd block = principal_block(q_, unfixed_);
  check_positive_definite(block);
  q_unfixed_.compute(block);
}

BoundedLeastSquares BoundedLeastSquares::holding_at_lower(const std::vector<Index>& held) const {
  BoundedLeastSquares copy = *this;
  for (const Index i : held) copy.p_.hi[i] = copy.p_.lo[i];
  copy.factor_unfixed();
  return copy;
}

void BoundedLeastSquares::check_frame(const VectorXd& b, const VectorXd& x_prev) const {
  require_size(b, rows(), "b");
  require_finite(b, "b");
  require_size(x_prev, cols(), "x_prev");
  require_finite(x_prev, "x_prev");
}

BoundedLeastSquaresResult BoundedLeastSquares::solve(const VectorXd& b,
                                                     const VectorXd& x_prev) const {
  check_frame(b, x_prev);
  // The unconstrained minimiser, with the L1 slope the box forces (all of it when lo >= 0, the
  // rig's case) and the fixed variables at their values.
  const Index n = cols();
  VectorXd x = VectorXd::Zero(n);
  for (Index i = 0; i < n; ++i) {
    if (p_.lo[i] == p_.hi[i]) x[i] = p_.lo[i];
  }
  const VectorXd rhs = p_.a.transpose() * b + p_.tau * x_prev - q_ * x;
  VectorXd rhs_unfixed(static_cast<Index>(unfixed_.size()));
  for (std::size_t k = 0; k < unfixed_.size(); ++k) {
    const Index i = unfixed_[k];
    const double forced_sign = p_.lo[i] >= 0 ? 1 : (p_.hi[i] <= 0 ? -1 : 0);
    rhs_unfixed[k] = rhs[i] - p_.mu * forced_sign;
  }
  const VectorXd unconstrained = q_unfixed_.solve(rhs_unfixed);
  for (std::size_t k = 0; k < unfixed_.size(); ++k) x[unfixed_[k]] = unconstrained[k];
  return run(b, x_prev, x);
}

BoundedLeastSquaresResult BoundedLeastSquares::solve(const VectorXd& b, const VectorXd& x_prev,
                                                     const VectorXd& warm_start) const {
  check_frame(b, x_prev);
  require_size(warm_start, cols(), "warm_start");
  require_finite(warm_start, "warm_start");
  return run(b, x_prev, warm_start);
}

// The primal active-set loop of the header. A release that bounces straight back (the freed
// variable's own step is blocked at length zero) can only be rounding when one variable alone
// was freed, since in exact arithmetic that variable then moves inwards: it is held pinned
// until the iterate next moves, so that noise in a multiplier cannot loop. After a step of
// length zero variables are freed one at a time, so that such a bounce is recognisable.
BoundedLeastSquaresResult BoundedLeastSquares::run(const VectorXd& b, const VectorXd& x_prev,
                                                   VectorXd start) const {
  const VectorXd q = p_.a.transpose() * b + p_.tau * x_prev;
  ActiveSet set(p_, std::move(start));
  std::vector<char> held(cols(), 0);
  std::vector<Release> released;
  bool moved = true;
  BoundedLeastSquaresResult result;
  while (result.iterations < p_.max_iterations) {
    const std::vector<Index> free = set.free_indices();
    if (!free.empty()) {
      ++result.iterations;
      const VectorXd before = set.x();
      const double alpha = set.step_towards(free, face_minimiser(q_, q, p_.mu, set, free));
      moved = set.x() != before;
      if (moved) std::fill(held.begin(), held.end(), 0);
      if (!moved && released.size() == 1 && set.pinned(released[0].i)) held[released[0].i] = 1;
      if (alpha < 1) continue;
    }
    released = releases(q_, abs_q_, q, p_.mu, set, held);
    if (released.empty()) {
      result.converged = true;
      break;
    }
    if (!moved) released.erase(released.begin() + 1, released.end());
    for (const Release& r : released) set.release(r.i, r.rightwards);
  }
  result.x = set.x();
  return result;
}

double BoundedLeastSquares::objective(const VectorXd& b, const VectorXd& x_prev,
                                      const VectorXd& x) const {
  return 0.5 * (p_.a * x - b).squaredNorm() + 0.5 * x.dot(p_.r * x) + p_.mu * x.lpNorm<1>() +
         0.5 * p_.tau * (x - x_prev).squaredNorm();
}

}  // namespace lasyn
