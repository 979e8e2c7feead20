#include "face/face_motion.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"

namespace lasyn {

Eigen::Matrix3d HeadPose::rotation() const {
  const Eigen::Vector3d r = rotation_deg * (std::numbers::pi / 180.0);
  return (Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()))
      .toRotationMatrix();
}

FaceMotion with_marker_order(FaceMotion motion, const std::vector<std::string>& names,
                             const std::string& file) {
  if (motion.layout.names == names) return motion;
  for (const std::string& name : motion.layout.names) {
    if (std::find(names.begin(), names.end(), name) == names.end())
      throw Error(file, "marker \"" + name + "\" is not one of the corpus's markers");
  }
  MarkerLayout layout{names, Eigen::Matrix3Xd(3, static_cast<Eigen::Index>(names.size()))};
  Eigen::MatrixXd markers(motion.markers.rows(), layout.coordinates());
  for (int i = 0; i < layout.size(); ++i) {
    const std::optional<int> from = motion.layout.find(names[static_cast<std::size_t>(i)]);
    if (!from)
      throw Error(file, "no marker \"" + names[static_cast<std::size_t>(i)] +
                            "\", which the corpus's marker list names");
    layout.rest.col(i) = motion.layout.rest.col(*from);
    markers.middleCols<3>(3 * i) = motion.markers.middleCols<3>(3 * *from);
  }
  motion.layout = std::move(layout);
  motion.markers = std::move(markers);
  return motion;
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
