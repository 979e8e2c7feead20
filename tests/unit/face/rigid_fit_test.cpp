#include "face/rigid_fit.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace lasyn {
namespace {

using testing::HasSubstr;
using testing::ThrowsMessage;

// Uniform on SO(3): a normalized 4-D Gaussian is a uniform unit quaternion.
Eigen::Matrix3d random_rotation(Rng& rng) {
  Eigen::Quaterniond q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  return q.normalized().toRotationMatrix();
}

Eigen::Vector3d random_axis(Rng& rng) {
  return Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()).normalized();
}

Eigen::Matrix3Xd random_points(Rng& rng, int count, double scale) {
  Eigen::Matrix3Xd points(3, count);
  for (int i = 0; i < count; ++i) {
    points.col(i) << rng.normal(0, scale), rng.normal(0, scale), rng.normal(0, scale);
  }
  return points;
}

Eigen::VectorXd random_weights(Rng& rng, int count) {
  Eigen::VectorXd weights(count);
  for (int i = 0; i < count; ++i) weights[i] = rng.uniform(0.1, 2.0);
  return weights;
}

double residual(const Eigen::Isometry3d& transform, const Eigen::Matrix3Xd& from,
                const Eigen::Matrix3Xd& to, const Eigen::VectorXd& weights) {
  double sum = 0;
  for (Eigen::Index i = 0; i < from.cols(); ++i) {
    sum += weights[i] * (transform * Eigen::Vector3d(from.col(i)) - to.col(i)).squaredNorm();
  }
  return sum;
}

// The transform moved by a rotation vector `turn` (about the fitted position of the weighted
// centroid, so that turning and shifting are independent) and a shift.
Eigen::Isometry3d perturbed(const Eigen::Isometry3d& transform, const Eigen::Vector3d& centre,
                            const Eigen::Vector3d& turn, const Eigen::Vector3d& shift) {
  Eigen::Isometry3d delta = Eigen::Isometry3d::Identity();
  if (turn.norm() > 0) delta.linear() = Eigen::AngleAxisd(turn.norm(), turn.normalized()).matrix();
  const Eigen::Vector3d pivot = transform * centre;
  delta.translation() = pivot - delta.linear() * pivot + shift;
  return delta * transform;
}

// Horn's closed-form solution (J. Opt. Soc. Am. A 4, 1987): the rotation's unit quaternion is the
// eigenvector of the largest eigenvalue of a symmetric 4x4 matrix built from the weighted
// cross-covariance. A different algorithm from the SVD one, and never a reflection.
Eigen::Isometry3d horn_fit(const Eigen::Matrix3Xd& from, const Eigen::Matrix3Xd& to,
                           const Eigen::VectorXd& weights) {
  const double total = weights.sum();
  const Eigen::Vector3d a_mean = from * weights / total;
  const Eigen::Vector3d b_mean = to * weights / total;
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
  for (Eigen::Index i = 0; i < from.cols(); ++i) {
    s += weights[i] * (from.col(i) - a_mean) * (to.col(i) - b_mean).transpose();
  }
  Eigen::Matrix4d n;
  n << s(0, 0) + s(1, 1) + s(2, 2), s(1, 2) - s(2, 1), s(2, 0) - s(0, 2), s(0, 1) - s(1, 0),
      s(1, 2) - s(2, 1), s(0, 0) - s(1, 1) - s(2, 2), s(0, 1) + s(1, 0), s(2, 0) + s(0, 2),
      s(2, 0) - s(0, 2), s(0, 1) + s(1, 0), -s(0, 0) + s(1, 1) - s(2, 2), s(1, 2) + s(2, 1),
      s(0, 1) - s(1, 0), s(2, 0) + s(0, 2), s(1, 2) + s(2, 1), -s(0, 0) - s(1, 1) + s(2, 2);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eigen(n);
  const Eigen::Vector4d q = eigen.eigenvectors().col(3);  // ascending eigenvalues
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  transform.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
  transform.translation() = b_mean - transform.linear() * a_mean;
  return transform;
}

void expect_same(const Eigen::Isometry3d& actual, const Eigen::Isometry3d& expected,
                 double tolerance) {
  EXPECT_LT((actual.linear() - expected.linear()).norm(), tolerance)
      << "actual\n"
      << actual.linear() << "\nexpected\n"
      << expected.linear();
  EXPECT_LT((actual.translation() - expected.translation()).norm(), tolerance)
      << "actual " << actual.translation().transpose() << ", expected "
      << expected.translation().transpose();
}

Eigen::Isometry3d rigid(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation) {
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  transform.linear() = rotation;
  transform.translation() = translation;
  return transform;
}

Eigen::Matrix3Xd apply(const Eigen::Isometry3d& transform, const Eigen::Matrix3Xd& points) {
  return (transform.linear() * points).colwise() + transform.translation();
}

TEST(RigidFit, RecoversRandomRigidTransformsExactly) {
  Rng rng(1);
  for (int trial = 0; trial < 300; ++trial) {
    const int count = rng.integer(3, 12);
    const Eigen::Matrix3Xd from = random_points(rng, count, 10.0);
    const Eigen::Isometry3d truth =
        rigid(random_rotation(rng),
              Eigen::Vector3d(rng.normal(0, 50), rng.normal(0, 50), rng.normal(0, 50)));
    const Eigen::Isometry3d fit = fit_rigid(from, apply(truth, from), random_weights(rng, count));
    expect_same(fit, truth, 1e-12);
  }
}

TEST(RigidFit, RecoversRotationsNearAndAt180Degrees) {
  Rng rng(2);
  for (int k = 0; k <= 10; ++k) {
    for (int trial = 0; trial < 10; ++trial) {
      const double angle = std::numbers::pi - (k == 10 ? 0.0 : std::pow(10.0, -k));
      const Eigen::Isometry3d truth =
          rigid(Eigen::AngleAxisd(angle, random_axis(rng)).matrix(), Eigen::Vector3d(3, -7, 20));
      const Eigen::Matrix3Xd from = random_points(rng, 6, 8.0);
      expect_same(fit_rigid(from, apply(truth, from), random_weights(rng, 6)), truth, 1e-12);
    }
  }
}

// With noise there is no exact answer; the fit must be the least-squares optimum, which Horn's
// quaternion method finds by other means.
TEST(RigidFit, NoisyFitAgreesWithHornsQuaternionMethod) {
  Rng rng(3);
  for (int trial = 0; trial < 100; ++trial) {
    const int count = rng.integer(3, 20);
    const Eigen::Matrix3Xd from = random_points(rng, count, 5.0);
    const Eigen::Isometry3d truth = rigid(random_rotation(rng), Eigen::Vector3d(1, 2, 3));
    const Eigen::Matrix3Xd to = apply(truth, from) + random_points(rng, count, 0.5);
    const Eigen::VectorXd weights = random_weights(rng, count);
    expect_same(fit_rigid(from, to, weights), horn_fit(from, to, weights), 1e-9);
  }
}

// The brute-force view of optimality: the weighted residual is stationary at the fit (central
// differences along the six rigid directions vanish) and no nearby rigid motion does better.
TEST(RigidFit, NoisyFitBeatsEveryPerturbation) {
  Rng rng(4);
  for (int trial = 0; trial < 20; ++trial) {
    const int count = rng.integer(4, 15);
    const Eigen::Matrix3Xd from = random_points(rng, count, 5.0);
    const Eigen::Matrix3Xd to =
        apply(rigid(random_rotation(rng), Eigen::Vector3d(0, 160, 0)), from) +
        random_points(rng, count, 1.0);
    const Eigen::VectorXd weights = random_weights(rng, count);
    const Eigen::Isometry3d fit = fit_rigid(from, to, weights);
    const Eigen::Vector3d centre = from * weights / weights.sum();
    const double best = residual(fit, from, to, weights);
    const double h = 1e-5;
    for (int d = 0; d < 6; ++d) {
      Eigen::Vector3d turn = Eigen::Vector3d::Zero(), shift = Eigen::Vector3d::Zero();
      (d < 3 ? turn : shift)[d % 3] = h;
      const double slope = (residual(perturbed(fit, centre, turn, shift), from, to, weights) -
                            residual(perturbed(fit, centre, -turn, -shift), from, to, weights)) /
                           (2 * h);
      EXPECT_LT(std::abs(slope), 1e-6 * (1 + best)) << "direction " << d;
    }
    for (int k = 0; k < 300; ++k) {
      const double size = std::pow(10.0, rng.uniform(-4, -1));
      const Eigen::Isometry3d other =
          perturbed(fit, centre, size * random_axis(rng), size * random_axis(rng));
      EXPECT_GT(residual(other, from, to, weights), best);
    }
  }
}

// Mirrored points are best matched by a reflection; the fit must still be a proper rotation, and
// the best one.
TEST(RigidFit, MirroredPointsGiveTheBestProperRotation) {
  Rng rng(5);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Matrix3Xd from = random_points(rng, 8, 5.0);
    const Eigen::Matrix3d mirror = Eigen::Vector3d(-1, 1, 1).asDiagonal();
    const Eigen::Matrix3Xd to = random_rotation(rng) * mirror * from;
    const Eigen::VectorXd weights = random_weights(rng, 8);
    const Eigen::Isometry3d fit = fit_rigid(from, to, weights);
    EXPECT_NEAR(fit.linear().determinant(), 1.0, 1e-12);
    EXPECT_LT((fit.linear().transpose() * fit.linear() - Eigen::Matrix3d::Identity()).norm(),
              1e-12);
    expect_same(fit, horn_fit(from, to, weights), 1e-9);
  }
}

TEST(RigidFit, ZeroWeightPointsAreIgnored) {
  Rng rng(6);
  const Eigen::Matrix3Xd from = random_points(rng, 5, 5.0);
  const Eigen::Matrix3Xd to = apply(rigid(random_rotation(rng), Eigen::Vector3d(4, 5, 6)), from) +
                              random_points(rng, 5, 0.3);
  const Eigen::VectorXd weights = random_weights(rng, 5);
  const Eigen::Isometry3d expected = fit_rigid(from, to, weights);

  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::Matrix3Xd from_more(3, 8), to_more(3, 8);
  Eigen::VectorXd weights_more(8);
  from_more << from.col(0), Eigen::Vector3d(nan, 0, 0), from.middleCols(1, 3),
      Eigen::Vector3d(1e300, -1e300, 5), from.col(4), Eigen::Vector3d(1, 2, 3);
  to_more << to.col(0), Eigen::Vector3d(1, 1, 1), to.middleCols(1, 3), Eigen::Vector3d(inf, 0, 0),
      to.col(4), Eigen::Vector3d(-1e5, 7, nan);
  weights_more << weights[0], 0, weights.segment(1, 3), 0, weights[4], 0;
  expect_same(fit_rigid(from_more, to_more, weights_more), expected, 1e-14);
}

// A weight of 2 counts a point twice.
TEST(RigidFit, WeightsCountPoints) {
  Rng rng(7);
  const Eigen::Matrix3Xd from = random_points(rng, 4, 5.0);
  const Eigen::Matrix3Xd to = apply(rigid(random_rotation(rng), Eigen::Vector3d(0, 1, 0)), from) +
                              random_points(rng, 4, 1.0);
  Eigen::Matrix3Xd from_twice(3, 5), to_twice(3, 5);
  from_twice << from, from.col(2);
  to_twice << to, to.col(2);
  expect_same(fit_rigid(from, to, Eigen::Vector4d(1, 1, 2, 1)),
              fit_rigid(from_twice, to_twice, Eigen::VectorXd::Ones(5)), 1e-12);
}

// Neither enormous coordinates nor enormous or tiny weights overflow the sums: the fit scales
// exactly with the points.
TEST(RigidFit, ExtremeScalesFitLikeOrdinaryOnes) {
  Rng rng(8);
  const Eigen::Matrix3Xd from = random_points(rng, 6, 5.0);
  const Eigen::Matrix3Xd to = apply(rigid(random_rotation(rng), Eigen::Vector3d(9, 8, 7)), from) +
                              random_points(rng, 6, 0.5);
  const Eigen::VectorXd weights = random_weights(rng, 6);
  const Eigen::Isometry3d ordinary = fit_rigid(from, to, weights);
  const double big = std::ldexp(1.0, 900);
  const Eigen::Isometry3d huge = fit_rigid(from * big, to * big, weights * 1e300);
  EXPECT_LT((huge.linear() - ordinary.linear()).norm(), 1e-12);
  EXPECT_LT((huge.translation() / big - ordinary.translation()).norm(), 1e-12);
  const Eigen::Isometry3d tiny = fit_rigid(from / big, to / big, weights * 1e-300);
  EXPECT_LT((tiny.linear() - ordinary.linear()).norm(), 1e-12);
  EXPECT_LT((tiny.translation() * big - ordinary.translation()).norm(), 1e-12);
}

TEST(RigidFit, ThreePointsDetermineTheMotion) {
  Rng rng(9);
  const Eigen::Matrix3Xd from = random_points(rng, 3, 5.0);
  const Eigen::Isometry3d truth = rigid(random_rotation(rng), Eigen::Vector3d(-2, 0, 40));
  expect_same(fit_rigid(from, apply(truth, from), Eigen::Vector3d(1, 1, 1)), truth, 1e-12);
}

TEST(RigidFit, RejectsDegenerateInput) {
  Rng rng(10);
  const Eigen::Matrix3Xd points = random_points(rng, 5, 5.0);
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(5);
  const auto expect_error = [](const Eigen::Matrix3Xd& from, const Eigen::Matrix3Xd& to,
                               const Eigen::VectorXd& weights, const std::string& message) {
    EXPECT_THAT([&] { fit_rigid(from, to, weights); }, ThrowsMessage<Error>(HasSubstr(message)));
  };
  expect_error(points, points.leftCols(4), ones, "5 points to map onto 4 points with 5 weights");
  expect_error(points, points, Eigen::VectorXd::Ones(4), "with 4 weights");

  Eigen::VectorXd negative = ones;
  negative[3] = -0.5;
  expect_error(points, points, negative, "weight -0.5 of point 3 is not a finite non-negative");
  Eigen::VectorXd not_a_number = ones;
  not_a_number[1] = std::numeric_limits<double>::quiet_NaN();
  expect_error(points, points, not_a_number, "weight nan of point 1");

  Eigen::Matrix3Xd infinite = points;
  infinite(2, 4) = std::numeric_limits<double>::infinity();
  expect_error(points, infinite, ones, "point 4 has a non-finite coordinate");

  const Eigen::VectorXd two = (Eigen::VectorXd(5) << 1, 0, 0, 2, 0).finished();
  expect_error(points, points, two, "2 weighted points, but a rotation needs at least 3");

  const Eigen::Vector3d direction = random_axis(rng);
  Eigen::Matrix3Xd line(3, 5);
  for (int i = 0; i < 5; ++i) line.col(i) = Eigen::Vector3d(1, 2, 3) + (0.7 * i - 1) * direction;
  expect_error(line, line, ones, "the weighted points are collinear");
  expect_error(points, line, ones, "the weighted points are collinear");
  expect_error(line, points, ones, "the weighted points are collinear");
  const Eigen::Matrix3Xd coincident = Eigen::Vector3d(1, 2, 3).replicate(1, 5);
  expect_error(points, coincident, ones, "the weighted points are collinear");
  // Collinear among the weighted points, whatever the others do.
  Eigen::Matrix3Xd mostly_line = line;
  mostly_line.col(1) << 50, -20, 7;
  Eigen::VectorXd skip_one = ones;
  skip_one[1] = 0;
  expect_error(mostly_line, mostly_line, skip_one, "the weighted points are collinear");
}

}  // namespace
}  // namespace lasyn
