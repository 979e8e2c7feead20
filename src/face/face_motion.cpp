#include "face/face_motion.hpp"

#include <cmath>
#include <numbers>

namespace lasyn {

Eigen::Matrix3d HeadPose::rotation() const {
  const Eigen::Vector3d r = rotation_deg * (std::numbers::pi / 180.0);
  return (Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()))
      .toRotationMatrix();
}

FaceMotion as_exported(FaceMotion motion) {
  const auto quantize = [](double x) { return std::round(x * 1e4) / 1e4; };
  motion.markers = motion.markers.unaryExpr(quantize);
  for (HeadPose& pose : motion.head) {
    pose.translation = pose.translation.unaryExpr(quantize);
    pose.rotation_deg = pose.rotation_deg.unaryExpr(quantize);
  }
  return motion;
}

}  // namespace lasyn
