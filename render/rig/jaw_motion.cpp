#include "render/rig/jaw_motion.hpp"

#include <cmath>

#include "render/avatar/avatar_mesh.hpp"

namespace lasyn {

Eigen::Isometry3d jaw_motion(const AvatarMesh& mesh, const Eigen::Matrix3Xd& offsets) {
  const Eigen::Vector3d pivot = mesh.jaw_pivot.cast<double>();
  int chin[3];
  int count = 0;
  for (int m = 0; m < kMarkerCount; ++m) {
    if (marker_set()[m].region == FaceRegion::Chin) chin[count++] = m;
  }
  double cross = 0, dot = 0;
  for (int k = 0; k < count; ++k) {
    const Eigen::Vector3d a = mesh.marker_position(chin[k]).cast<double>() - pivot;
    const Eigen::Vector3d b = a + offsets.col(chin[k]);
    cross += a.y() * b.z() - a.z() * b.y();
    dot += a.y() * b.y() + a.z() * b.z();
  }
  const double theta = (cross == 0 && dot == 0) ? 0.0 : std::atan2(cross, dot);
  const Eigen::Matrix3d rotation = Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitX()).matrix();
  Eigen::Vector3d residual = Eigen::Vector3d::Zero();
  for (int k = 0; k < count; ++k) {
    const Eigen::Vector3d p = mesh.marker_position(chin[k]).cast<double>();
    residual += p + offsets.col(chin[k]) - (rotation * (p - pivot) + pivot);
  }
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
  motion.linear() = rotation;
  motion.translation() = pivot - rotation * pivot + residual / count;
  return motion;
}

}  // namespace lasyn
