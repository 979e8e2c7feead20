#include "face/head_pose_features.hpp"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "face/face_bvh.hpp"

namespace lasyn {
namespace {

constexpr double kDegrees = 180.0 / std::numbers::pi;

// The logarithm of a rotation, in radians. Through the unit quaternion rather than the arc
// cosine of the trace: atan2 of the vector part's norm against the scalar part keeps full
// precision at every angle, where acos loses half the digits near 0 and near 180 degrees.
Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& rotation) {
  Eigen::Quaterniond q(rotation);
  if (q.w() < 0) q.coeffs() = -q.coeffs();  // the rotation by less than 180 degrees
  const double half_sine = q.vec().norm();
  if (half_sine == 0) return Eigen::Vector3d::Zero();
  return q.vec() * (2.0 * std::atan2(half_sine, q.w()) / half_sine);
}

Eigen::Matrix3d rotation_exponential(const Eigen::Vector3d& radians) {
  const double angle = radians.norm();
  if (angle == 0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, radians / angle).toRotationMatrix();
}

}  // namespace

HeadPoseVector head_pose_features(const HeadPose& pose, const Eigen::Matrix3d& reference) {
  HeadPoseVector features;
  features << pose.translation, rotation_vector(reference.transpose() * pose.rotation()) * kDegrees;
  return features;
}

HeadPose head_pose_from_features(const HeadPoseVector& features, const Eigen::Matrix3d& reference) {
  HeadPose pose;
  pose.translation = features.head<3>();
  pose.rotation_deg =
      zxy_euler_degrees(reference * rotation_exponential(features.tail<3>() / kDegrees));
  return pose;
}

Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& matrix_sum) {
  if (!matrix_sum.allFinite()) throw Error("nearest rotation: the matrix has non-finite entries");
  if (matrix_sum.isZero(0)) return Eigen::Matrix3d::Identity();
  // Maximizes trace(R^T M): with M = U S V^T, R = U V^T, or U diag(1, 1, -1) V^T when that is a
  // reflection.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(matrix_sum,
                                              Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d u = svd.matrixU();
  if ((u * svd.matrixV().transpose()).determinant() < 0) u.col(2) = -u.col(2);
  return u * svd.matrixV().transpose();
}

Eigen::Matrix3d mean_rotation(const std::vector<HeadPose>& poses) {
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (const HeadPose& pose : poses) sum += pose.rotation();
  return nearest_rotation(sum);
}

}  // namespace lasyn
