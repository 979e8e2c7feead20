#include "render/rig/thin_plate_spline.hpp"

#include <fmt/format.h>

#include <Eigen/LU>

#include "core/error.hpp"

namespace lasyn {

ThinPlateSpline::ThinPlateSpline(const Eigen::Matrix3Xd& centres, const Eigen::MatrixXd& values,
                                 const char* what)
    : centres_(centres) {
  const Eigen::Index n = centres.cols();
  if (n < 4) throw Error(fmt::format("{}: {} points, need at least 4", what, n));
  if (values.cols() != n)
    throw Error(fmt::format("{}: {} values for {} points", what, values.cols(), n));
  // The system [K P; P^T 0] [w; a] = [v; 0], P = [y_i^T 1].
  Eigen::MatrixXd system = Eigen::MatrixXd::Zero(n + 4, n + 4);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) system(i, j) = (centres.col(i) - centres.col(j)).norm();
    system.block<1, 3>(i, n) = centres.col(i).transpose();
    system(i, n + 3) = 1.0;
  }
  system.bottomLeftCorner(4, n) = system.topRightCorner(n, 4).transpose();
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n + 4, values.rows());
  rhs.topRows(n) = values.transpose();
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(system);
  if (!lu.isInvertible())
    throw Error(fmt::format("{}: the points are degenerate (all in one plane?)", what));
  const Eigen::MatrixXd solution = lu.solve(rhs);
  kernel_weights_ = solution.topRows(n).transpose();
  affine_ = solution.bottomRows(4).transpose();
}

Eigen::MatrixXd ThinPlateSpline::evaluate(const Eigen::Matrix3Xd& points) const {
  Eigen::MatrixXd result(affine_.rows(), points.cols());
  for (Eigen::Index k = 0; k < points.cols(); ++k) {
    result.col(k) = affine_.leftCols<3>() * points.col(k) + affine_.col(3);
    for (Eigen::Index i = 0; i < centres_.cols(); ++i)
      result.col(k) += kernel_weights_.col(i) * (points.col(k) - centres_.col(i)).norm();
  }
  return result;
}

}  // namespace lasyn
