#pragma once

#include <Eigen/Core>
#include <vector>

#include "face/face_motion.hpp"

namespace lasyn {

// The six head-pose values lasyn models: the translation (cm, as the BVH root carries it),
// then the rotation vector (axis times angle, in degrees) of the head's rotation relative to
// a reference orientation, the corpus's mean one: R = reference * exp([v]x).
//
// Why a rotation vector about the mean: Euler angles wrap at +-180 degrees and lose a degree
// of freedom at gimbal lock, and quaternions take four values tied by a unit norm and a sign
// ambiguity. A head turns by tens of degrees about its mean orientation, where the rotation
// vector is nearly linear in the motion (Gaussian states and the smoothing of parameter
// generation behave as on any other feature), has no singularity short of 180 degrees from
// the reference, and converts back exactly through the exponential map.
inline constexpr int kHeadPoseFeatures = 6;
using HeadPoseVector = Eigen::Matrix<double, kHeadPoseFeatures, 1>;

HeadPoseVector head_pose_features(const HeadPose& pose, const Eigen::Matrix3d& reference);
HeadPose head_pose_from_features(const HeadPoseVector& features, const Eigen::Matrix3d& reference);

// The rotation nearest (in the Frobenius norm) to `matrix_sum`, a sum of rotation matrices:
// their chordal mean, via the SVD. Identity for a zero sum.
Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& matrix_sum);

// The chordal mean orientation of the poses.
Eigen::Matrix3d mean_rotation(const std::vector<HeadPose>& poses);

}  // namespace lasyn
