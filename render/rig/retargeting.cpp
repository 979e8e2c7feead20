#include "render/rig/retargeting.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>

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
  const Eigen::Matrix3Xd centres = apply(similarity_, actor_neutral);
  residual_.emplace(centres, avatar_neutral - centres, "retargeting: the neutral markers");
}

Eigen::Matrix3Xd Retargeting::warp(const Eigen::Matrix3Xd& actor_points) const {
  if (!actor_points.allFinite()) throw Error("retargeting: actor markers are not finite");
  const Eigen::Matrix3Xd y = apply(similarity_, actor_points);
  return y + residual_->evaluate(y);
}

Eigen::Matrix3Xd Retargeting::offsets(const Eigen::Matrix3Xd& actor_markers) const {
  check_layout(actor_markers, avatar_neutral_.cols(), "the actor's markers");
  return warp(actor_markers) - avatar_neutral_;
}

}  // namespace lasyn
