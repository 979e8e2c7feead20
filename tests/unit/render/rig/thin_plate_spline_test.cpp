#include "render/rig/thin_plate_spline.hpp"

#include <gtest/gtest.h>

#include "core/rng.hpp"
#include "tests/support/error_text.hpp"

namespace lasyn {
namespace {
using testing_support::error_of;

Eigen::Matrix3Xd random_points(Eigen::Index n, std::uint64_t seed) {
  Rng rng(seed);
  Eigen::Matrix3Xd p(3, n);
  for (Eigen::Index i = 0; i < p.size(); ++i) p.data()[i] = rng.normal(0, 5);
  return p;
}

TEST(ThinPlateSpline, InterpolatesAtTheCentres) {
  const Eigen::Matrix3Xd centres = random_points(20, 1);
  const Eigen::MatrixXd values = random_points(20, 2);
  const ThinPlateSpline spline(centres, values, "test");
  EXPECT_LT((spline.evaluate(centres) - values).cwiseAbs().maxCoeff(), 1e-9);
}

// An affine field is in the spline's own space: it comes back exactly anywhere, far from the
// centres too, which a radial basis without the affine part cannot do.
TEST(ThinPlateSpline, ReproducesAffineFieldsEverywhere) {
  const Eigen::Matrix3Xd centres = random_points(12, 3);
  Eigen::Matrix<double, 2, 3> a;
  a << 0.3, -1.2, 0.5, 2.0, 0.1, -0.7;
  const Eigen::Vector2d b(4, -3);
  const Eigen::MatrixXd values = (a * centres).colwise() + b;
  const ThinPlateSpline spline(centres, values, "test");
  const Eigen::Matrix3Xd elsewhere = 3 * random_points(50, 4);
  const Eigen::MatrixXd expected = (a * elsewhere).colwise() + b;
  EXPECT_LT((spline.evaluate(elsewhere) - expected).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(ThinPlateSpline, RefusesTooFewOrFlatPoints) {
  EXPECT_EQ(error_of([] { ThinPlateSpline(random_points(3, 5), random_points(3, 6), "tps"); }),
            "tps: 3 points, need at least 4");
  Eigen::Matrix3Xd flat = random_points(6, 7);
  flat.row(2).setZero();
  EXPECT_EQ(error_of([&] { ThinPlateSpline(flat, random_points(6, 8), "tps"); }),
            "tps: the points are degenerate (all in one plane?)");
  EXPECT_EQ(error_of([] { ThinPlateSpline(random_points(5, 9), random_points(4, 8), "tps"); }),
            "tps: 4 values for 5 points");
}

}  // namespace
}  // namespace lasyn
