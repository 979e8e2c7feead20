#pragma once

// The mandible's rigid motion from the chin markers: a rotation by angle theta about the hinge
// axis (through the avatar's jaw_pivot, along x), then a translation t:
//   p' = Rx(theta) (p - pivot) + pivot + t.
// theta is the least-squares rotation of the chin markers about the axis in the y-z plane,
//   theta = atan2(sum_i (a_i x b_i)_x, sum_i (a_i . b_i)_yz),
// a_i = neutral - pivot and b_i = neutral + offset - pivot, and t is the chin markers' mean
// residual after that rotation: the lateral shift and forward thrust a hinge cannot explain.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace lasyn {

struct AvatarMesh;

// `offsets`: 3 x kMarkerCount marker displacements in the head frame.
Eigen::Isometry3d jaw_motion(const AvatarMesh& mesh, const Eigen::Matrix3Xd& offsets);

}  // namespace lasyn
