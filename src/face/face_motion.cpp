#include "face/face_motion.hpp"

#include <numbers>

namespace lasyn {

Eigen::Matrix3d HeadPose::rotation() const {
  const Eigen::Vector3d r = rotation_deg * (std::numbers::pi / 180.0);
  return (Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()))
      .toRotationMatrix();
}

}  // namespace lasyn
