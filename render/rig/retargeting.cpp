#include "render/rig/retargeting.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include "core/error.hpp"

namespace lasyn {
namespace {

void check_layout(const Eigen::Matrix3Xd& points, Eigen::Index count, const char* what) {
  if (points.cols() != count || !points.allFinite()) {
    throw Error(fmt::format("retargeting: {} must be 3 x {} finite values, got 3 x {}", what, count,
                            points.cols()));
  }
}

Eigen::Matrix3Xd apply(const Eigen::Matrix4d& transform, const Eigen::Matrix3Xd& points) {
  return (transform.topLeftCorner<3, 3>() * points).colwise() + transform.topRightCorner<3, 1>();
}

}  // namespace

Retargeting::Retargeting(const Eigen::Matrix3Xd& actor_neutral,
                         const Eigen::Matrix3Xd& avatar_neutral)
    : avatar_neutral_(avatar_neutral) {
  const Eigen::Index n = actor_neutral.cols();
  if (n < 4) throw Error(fmt::format("retargeting: {} markers, need at least 4", n));
  check_layout(actor_neutral, n, "the actor's neutral markers");
  check_layout(avatar_neutral, n, "the avatar's neutral markers");

  similarity_ = Eigen::umeyama(actor_neutral, avatar_neutral, true);
  centres_ = apply(similarity_, actor_neutral);
  // The thin-plate system [K P; P^T 0] [w; a] = [r; 0], P = [y_i^T 1].
  Eigen::MatrixXd system = Eigen::MatrixXd::Zero(n + 4, n + 4);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      system(i, j) = (centres_.col(i) - centres_.col(j)).norm();
    }
    system.block<1, 3>(i, n) = centres_.col(i).transpose();
    system(i, n + 3) = 1.0;
  }
  system.bottomLeftCorner(4, n) = system.topRightCorner(n, 4).transpose();
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n + 4, 3);
  rhs.topRows(n) = (avatar_neutral - centres_).transpose();
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(system);
  if (!lu.isInvertible()) {
    throw Error("retargeting: the neutral markers are degenerate (all in one plane?)");
  }
  const Eigen::MatrixXd solution = lu.solve(rhs);
  kernel_weights_ = solution.topRows(n).transpose();
  affine_ = solution.bottomRows(4).transpose();
}

Eigen::Matrix3Xd Retargeting::warp(const Eigen::Matrix3Xd& actor_points) const {
  if (!actor_points.allFinite()) throw Error("retargeting: actor markers are not finite");
  const Eigen::Matrix3Xd y = apply(similarity_, actor_points);
  Eigen::Matrix3Xd result = y;
  for (Eigen::Index k = 0; k < y.cols(); ++k) {
    result.col(k) += affine_.leftCols<3>() * y.col(k) + affine_.col(3);
    for (Eigen::Index i = 0; i < centres_.cols(); ++i) {
      result.col(k) += kernel_weights_.col(i) * (y.col(k) - centres_.col(i)).norm();
    }
  }
  return result;
}

Eigen::Matrix3Xd Retargeting::offsets(const Eigen::Matrix3Xd& actor_markers) const {
  check_layout(actor_markers, avatar_neutral_.cols(), "the actor's markers");
  return warp(actor_markers) - avatar_neutral_;
}

}  // namespace lasyn
