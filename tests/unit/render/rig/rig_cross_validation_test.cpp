// The rig cross-validation against a brute-force one written here: every marker left out in
// turn, the masked bounded least squares solved from cold, and the interpolant of the other
// markers built and evaluated directly (no Rippa formula, no Woodbury update).
#include "render/rig/rig_cross_validation.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "tests/support/blendshape_problems.hpp"

namespace lasyn {
namespace {

constexpr int kMarkers = 12, kShapes = 8;

// A Wendland C2 kernel over random points in a 6 cm cube: symmetric positive definite.
Eigen::MatrixXd kernel(Rng& rng) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < kMarkers; ++i)
    points.emplace_back(rng.uniform(0, 6), rng.uniform(0, 6), rng.uniform(0, 6));
  Eigen::MatrixXd phi(kMarkers, kMarkers);
  for (int i = 0; i < kMarkers; ++i) {
    for (int j = 0; j < kMarkers; ++j) {
      const double r = (points[i] - points[j]).norm() / 8.0;
      phi(i, j) = r < 1 ? std::pow(1 - r, 4) * (4 * r + 1) : 0.0;
    }
  }
  return phi;
}

BoundedLeastSquaresProblem problem(Rng& rng) {
  BoundedLeastSquaresProblem p;
  p.a = testing_support::correlated_shapes(3 * kMarkers, kShapes, rng);
  p.r = 0.05 * Eigen::MatrixXd::Identity(kShapes, kShapes);  // calms the near-twin columns
  p.lo = Eigen::VectorXd::Zero(kShapes);
  p.hi = Eigen::VectorXd::Ones(kShapes);
  return p;
}

// The interpolant of the other markers' offsets, at marker m, less m's own offset.
Eigen::Vector3d interpolant_error(const Eigen::MatrixXd& phi, const Eigen::VectorXd& field, int m) {
  std::vector<int> others;
  for (int j = 0; j < kMarkers; ++j) {
    if (j != m) others.push_back(j);
  }
  const int n = kMarkers - 1;
  Eigen::MatrixXd block(n, n), values(n, 3);
  Eigen::RowVectorXd at_m(n);
  for (int i = 0; i < n; ++i) {
    values.row(i) = field.segment<3>(3 * others[i]).transpose();
    at_m[i] = phi(m, others[i]);
    for (int j = 0; j < n; ++j) block(i, j) = phi(others[i], others[j]);
  }
  const Eigen::Vector3d predicted = (at_m * block.partialPivLu().solve(values)).transpose();
  return field.segment<3>(3 * m) - predicted;
}

double brute_force_share(const BoundedLeastSquaresProblem& p, const Eigen::MatrixXd& phi,
                         const Eigen::VectorXd& b) {
  const Eigen::VectorXd none = Eigen::VectorXd::Zero(kShapes);
  double aa = 0, ab = 0, bb = 0;
  for (int m = 0; m < kMarkers; ++m) {
    BoundedLeastSquaresProblem masked = p;
    masked.a.middleRows(3 * m, 3).setZero();
    Eigen::VectorXd b_m = b;
    b_m.segment<3>(3 * m).setZero();
    const Eigen::VectorXd w_m = BoundedLeastSquares(masked).solve(b_m, none).x;
    const Eigen::Vector3d hybrid = interpolant_error(phi, b - p.a * w_m, m);
    const Eigen::Vector3d markers = interpolant_error(phi, b, m);
    aa += hybrid.squaredNorm(), ab += hybrid.dot(markers), bb += markers.squaredNorm();
  }
  return std::clamp((bb - ab) / (aa - 2 * ab + bb), 0.0, 1.0);
}

struct Case {
  BoundedLeastSquaresProblem p;
  Eigen::MatrixXd phi;
  Eigen::VectorXd b, w;
};

// Offsets from weights drawn in [lo, hi] plus noise and a part of size `other` that no shape
// makes, and the full problem's solution.
Case make_case(std::uint64_t seed, double lo, double hi, double other) {
  Rng rng(seed);
  Case c{problem(rng), kernel(rng), {}, {}};
  Eigen::VectorXd x(kShapes);
  for (int k = 0; k < kShapes; ++k) x[k] = rng.uniform(lo, hi);
  c.b = testing_support::observe(c.p.a, x, 0.02, rng);
  for (int i = 0; i < 3 * kMarkers; i += 5) c.b[i] += rng.normal(0, other);
  c.w = BoundedLeastSquares(c.p).solve(c.b, Eigen::VectorXd::Zero(kShapes)).x;
  return c;
}

// Weights well inside the box: no held-out solve changes which are free, so the Woodbury update
// is the masked problem's answer and the share is the brute force's.
TEST(RigCrossValidation, EqualsTheBruteForceWhereTheActiveSetHolds) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const Case c = make_case(seed, 0.35, 0.65, 0.05);
    ASSERT_TRUE(((c.w.array() > 0) && (c.w.array() < 1)).all()) << "seed " << seed;
    const RigCrossValidation cv(c.p, c.phi.inverse());
    const double share = cv.shape_share(c.b, Eigen::VectorXd::Zero(kShapes), c.w);
    EXPECT_NEAR(share, brute_force_share(c.p, c.phi, c.b), 1e-9) << "seed " << seed;
  }
}

// Weights beyond the bounds, so that they bind: a held-out solve that moves a free weight out of
// the box is solved whole, one that would free a weight at a bound is not noticed. Measured: the
// largest difference from the brute force over these 20 cases, 2.1e-4.
TEST(RigCrossValidation, StaysCloseToTheBruteForceWhereBoundsBind) {
  double largest = 0;
  int shares_strictly_inside = 0;
  for (std::uint64_t seed = 21; seed <= 40; ++seed) {
    const Case c = make_case(seed, -0.4, 1.4, 0.2);
    const RigCrossValidation cv(c.p, c.phi.inverse());
    const double share = cv.shape_share(c.b, Eigen::VectorXd::Zero(kShapes), c.w);
    largest = std::max(largest, std::abs(share - brute_force_share(c.p, c.phi, c.b)));
    shares_strictly_inside += share > 0 && share < 1;
  }
  std::printf("largest difference from the brute force where bounds bind: %.2g\n", largest);
  EXPECT_LT(largest, 0.002);
  EXPECT_GT(shares_strictly_inside, 5);  // the share is a blend, not a switch
}

// Offsets the shapes make exactly (weights free, no noise, no other part): a held-out marker is
// predicted without error by the hybrid, so the shapes are kept whole.
TEST(RigCrossValidation, KeepsShapesThatPredictEveryMarker) {
  Rng rng(41);
  const BoundedLeastSquaresProblem p = problem(rng);
  const Eigen::MatrixXd phi = kernel(rng);
  Eigen::VectorXd x = Eigen::VectorXd::Constant(kShapes, 0.5);
  const Eigen::VectorXd b = p.a * x;
  const Eigen::VectorXd w = BoundedLeastSquares(p).solve(b, Eigen::VectorXd::Zero(kShapes)).x;
  EXPECT_NEAR(
      RigCrossValidation(p, phi.inverse()).shape_share(b, Eigen::VectorXd::Zero(kShapes), w), 1.0,
      1e-6);
}

TEST(RigCrossValidation, RefusesAKernelOfTheWrongSize) {
  Rng rng(42);
  EXPECT_THROW(RigCrossValidation(problem(rng), Eigen::MatrixXd::Identity(5, 5)), Error);
}

}  // namespace
}  // namespace lasyn
