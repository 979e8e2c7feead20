#pragma once

// Retargeting: carries an actor's marker motion onto an avatar whose neutral marker layout
// differs (another face shape, another scale).
//
// The map from actor space to avatar space is a similarity S (Umeyama's least-squares scale,
// rotation and translation of the actor's neutral onto the avatar's) followed by a thin-plate
// warp of what S leaves over:
//   warp(x) = y + A y + b + sum_i w_i |y - y_i|,   y = S(x), y_i = S(actor_neutral_i),
// the 3-D biharmonic kernel |r| with an affine part (A, b), solved so that warp maps every
// actor neutral marker exactly onto the avatar's. A frame's avatar offsets are then
//   offsets = warp(actor markers) - avatar_neutral,
// zero for the actor's neutral and the identity map when both layouts are equal.
#include <Eigen/Core>
#include <optional>

#include "render/rig/thin_plate_spline.hpp"

namespace lasyn {

class Retargeting {
 public:
  // Both 3 x N, N >= 4 points not all in one plane, finite. Throws Error otherwise.
  Retargeting(const Eigen::Matrix3Xd& actor_neutral, const Eigen::Matrix3Xd& avatar_neutral);

  // 3 x N actor marker positions -> 3 x N displacements from the avatar's neutral markers.
  Eigen::Matrix3Xd offsets(const Eigen::Matrix3Xd& actor_markers) const;

  // The whole map, for any points (3 x M).
  Eigen::Matrix3Xd warp(const Eigen::Matrix3Xd& actor_points) const;

 private:
  Eigen::Matrix4d similarity_;
  std::optional<ThinPlateSpline> residual_;  // what the similarity leaves, at y = S(x)
  Eigen::Matrix3Xd avatar_neutral_;
};

}  // namespace lasyn
