#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "face/marker_layout.hpp"

namespace lasyn {

// The rigid pose of the head frame (see marker_set.hpp) in the world, as a BVH root carries it:
// translation of the head-frame origin in cm, and Euler angles in degrees about the x (pitch),
// y (yaw) and z (roll) axes, composed in the BVH channel order Zrotation Xrotation Yrotation:
// R = Rz * Rx * Ry.
struct HeadPose {
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Vector3d rotation_deg = Eigen::Vector3d::Zero();  // (x, y, z) angles

  Eigen::Matrix3d rotation() const;
  Eigen::Vector3d to_world(const Eigen::Vector3d& head_point) const {
    return rotation() * head_point + translation;
  }
};

// Facial motion capture: per frame the head pose and the markers in the head frame.
struct FaceMotion {
  double frame_rate = 100.0;                // frames per second
  std::vector<HeadPose> head;               // one per frame
  Eigen::MatrixXd markers;                  // frames x 3 markers, cm, head frame
  MarkerLayout layout = template_layout();  // the markers' names in column order

  std::size_t frames() const { return head.size(); }
  double duration() const { return static_cast<double>(frames()) / frame_rate; }
};

// The motion with its markers in the order of `names`, which must be exactly its markers (in
// any order). Throws Error naming `file` and the first marker one side has and the other lacks.
FaceMotion with_marker_order(FaceMotion motion, const std::vector<std::string>& names,
                             const std::string& file);

// The motion as a motion-capture export stores it: every value rounded to 1e-4 (cm, degrees),
// a micrometre, far below any marker's noise, where full double precision would triple the size
// of a BVH file.
FaceMotion as_exported(FaceMotion motion);

}  // namespace lasyn
