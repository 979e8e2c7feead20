#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace lasyn {

// The rigid motion (rotation and translation, no scale, no reflection) that best maps the
// points `from` onto `to` in the weighted least-squares sense:
//   argmin over R, t of  sum_i w_i |R from_i + t - to_i|^2
// by the Kabsch/Procrustes solution (SVD of the weighted cross-covariance, with the sign of
// the last singular vector flipped when the best orthogonal map would be a reflection).
// Throws Error when fewer than three points carry weight or they are collinear, where the
// rotation is not determined.
Eigen::Isometry3d fit_rigid(const Eigen::Matrix3Xd& from, const Eigen::Matrix3Xd& to,
                            const Eigen::VectorXd& weights);

}  // namespace lasyn
