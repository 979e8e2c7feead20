// BoundedLeastSquares against scipy.optimize.lsq_linear (method "bvls", tol 1e-12) on 120
// random rig-shaped problems: m = 99 marker coordinates, n = 53 shapes with correlated columns,
// bounds [0, 1]. lsq_linear has no R or tau, so those terms become stacked rows: A over chol(R)'
// over sqrt(tau) I, b over 0 over sqrt(tau) x_prev. It has no L1 term either: mu = 0 here (the
// unit test checks mu > 0 by the KKT conditions and by enumeration). A quarter of the problems
// are plain BVLS, a quarter add the rig's ridge and pair terms, a quarter the temporal term, a
// quarter all three.
//
// Reached (scipy 1.10.1): x within 8.2e-13 and the objective within 2.7e-15 relative of scipy's;
// the test asserts 1e-6 in x and 1e-9 relative in the objective.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "core/files.hpp"
#include "core/rng.hpp"
#include "render/rig/bounded_least_squares.hpp"
#include "tests/support/blendshape_problems.hpp"
#include "tests/support/command.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {
using Eigen::MatrixXd;
using Eigen::VectorXd;
using testing_support::missing_python_modules;
using testing_support::oracle_missing;
using testing_support::ScratchDir;

constexpr int kProblems = 120, kRows = 99, kCols = 53;

// The problems file is native float64s, problem after problem: rows, cols, the stacked matrix
// row by row, the stacked b, lo, hi. For each the script prints x and lsq_linear's cost (half
// the squared residual), and its status (1 or 2: converged).
constexpr const char* kScript = R"(
import sys
import numpy as np
from scipy.optimize import lsq_linear

data = np.fromfile(sys.argv[1], dtype=np.float64)
at = 0
while at < data.size:
    rows, cols = int(data[at]), int(data[at + 1])
    at += 2
    a = data[at:at + rows * cols].reshape(rows, cols)
    at += rows * cols
    b = data[at:at + rows]
    at += rows
    lo = data[at:at + cols]
    hi = data[at + cols:at + 2 * cols]
    at += 2 * cols
    r = lsq_linear(a, b, bounds=(lo, hi), method="bvls", tol=1e-12, max_iter=10000)
    print(r.status, "%.17g" % r.cost, " ".join("%.17g" % v for v in r.x))
)";

struct Case {
  BoundedLeastSquaresProblem problem;
  VectorXd b, x_prev;
};

Case random_case(int index, Rng& rng) {
  const bool regularised = index % 2 == 1, temporal = index % 4 >= 2;
  Case c;
  c.problem.a = testing_support::correlated_shapes(kRows, kCols, rng);
  if (regularised) c.problem.r = testing_support::ridge_and_pairs(kCols, 1e-3, 0.05);
  c.problem.tau = temporal ? rng.uniform(0.01, 0.5) : 0;
  c.problem.lo = VectorXd::Zero(kCols);
  c.problem.hi = VectorXd::Ones(kCols);
  c.b =
      testing_support::observe(c.problem.a, testing_support::random_weights(kCols, rng), 0.05, rng);
  c.x_prev = testing_support::random_weights(kCols, rng).cwiseMax(0).cwiseMin(1);
  return c;
}

void append(std::string& bytes, double value) {
  bytes.append(reinterpret_cast<const char*>(&value), sizeof value);
}

// A; chol(R)'; sqrt(tau) I over b; 0; sqrt(tau) x_prev, so that half its squared residual is
// the whole objective.
std::string stacked_bytes(const Case& c) {
  const BoundedLeastSquaresProblem& p = c.problem;
  MatrixXd a = p.a;
  VectorXd b = c.b;
  const auto stack = [&](const MatrixXd& rows, const VectorXd& values) {
    a.conservativeResize(a.rows() + rows.rows(), Eigen::NoChange);
    a.bottomRows(rows.rows()) = rows;
    b.conservativeResize(b.size() + values.size());
    b.tail(values.size()) = values;
  };
  if (p.r.size() != 0) {
    const Eigen::LLT<MatrixXd> chol(p.r);
    stack(chol.matrixU(), VectorXd::Zero(kCols));
  }
  if (p.tau > 0) {
    stack(std::sqrt(p.tau) * MatrixXd::Identity(kCols, kCols), std::sqrt(p.tau) * c.x_prev);
  }
  std::string bytes;
  append(bytes, static_cast<double>(a.rows()));
  append(bytes, kCols);
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    for (int j = 0; j < kCols; ++j) append(bytes, a(i, j));
  }
  for (const VectorXd& v : {b, p.lo, p.hi}) {
    for (Eigen::Index i = 0; i < v.size(); ++i) append(bytes, v[i]);
  }
  return bytes;
}

TEST(BoundedLeastSquaresScipy, AgreesWithBvlsOnRandomRigProblems) {
  if (oracle_missing(missing_python_modules({"numpy", "scipy"}))) return;
  const ScratchDir dir("bounded_least_squares_scipy");
  Rng rng(99);
  std::vector<Case> cases;
  std::string bytes;
  for (int i = 0; i < kProblems; ++i) {
    cases.push_back(random_case(i, rng));
    bytes += stacked_bytes(cases.back());
  }
  write_file(dir / "problems.f64", bytes);
  const testing_support::CommandResult r =
      testing_support::run_python_script(dir / "check.py", kScript, {dir / "problems.f64"});
  ASSERT_EQ(r.exit_code, 0) << r.err;

  std::istringstream out(r.out);
  double worst_x = 0, worst_objective = 0;
  int at_bounds = 0;
  for (int i = 0; i < kProblems; ++i) {
    int status = 0;
    double cost = 0;
    VectorXd x_scipy(kCols);
    out >> status >> cost;
    for (int j = 0; j < kCols; ++j) out >> x_scipy[j];
    ASSERT_TRUE(out) << r.out;
    EXPECT_GE(status, 1) << "problem " << i << ": scipy did not converge";
    const Case& c = cases[i];
    const BoundedLeastSquares solver(c.problem);
    const BoundedLeastSquaresResult result = solver.solve(c.b, c.x_prev);
    ASSERT_TRUE(result.converged) << "problem " << i;
    const double dx = (result.x - x_scipy).cwiseAbs().maxCoeff();
    const double objective = solver.objective(c.b, c.x_prev, result.x);
    const double relative = std::abs(objective - cost) / cost;
    EXPECT_LT(dx, 1e-6) << "problem " << i;
    EXPECT_LT(relative, 1e-9) << "problem " << i << ": " << objective << " against " << cost;
    worst_x = std::max(worst_x, dx);
    worst_objective = std::max(worst_objective, relative);
    at_bounds += static_cast<int>((result.x.array() == 0 || result.x.array() == 1).count());
  }
  std::printf(
      "%d problems, %d of %d weights on a bound: |x - x_scipy| <= %.3g, objective within "
      "%.3g relative\n",
      kProblems, at_bounds, kProblems * kCols, worst_x, worst_objective);
  EXPECT_GT(at_bounds, kProblems * kCols / 5);  // the bounds bind
}

}  // namespace
}  // namespace lasyn
