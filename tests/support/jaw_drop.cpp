#include "tests/support/jaw_drop.hpp"

#include "face/marker_set.hpp"

namespace lasyn::testing_support {

Eigen::Matrix3Xd jaw_drop_offsets(double drop) {
  Eigen::Matrix3Xd offsets = Eigen::Matrix3Xd::Zero(3, kMarkerCount);
  for (int m = 0; m < kMarkerCount; ++m) {
    const MarkerInfo& marker = marker_set()[m];
    if (marker.region == FaceRegion::Chin || marker.region == FaceRegion::Jaw ||
        marker.name.starts_with("LOWER_LIP")) {
      offsets(1, m) = -drop;
    }
  }
  return offsets;
}

FaceMotion jaw_drop_motion(double drop, double at) {
  FaceMotion motion;
  const int frames = 200;
  motion.head.assign(frames, HeadPose{{0.0, 160.0, 0.0}, Eigen::Vector3d::Zero()});
  motion.markers = neutral_template().transpose().replicate(frames, 1);
  const Eigen::Matrix3Xd offsets = jaw_drop_offsets(drop);
  const Eigen::RowVectorXd dropped =
      Eigen::Map<const Eigen::RowVectorXd>(offsets.data(), offsets.size());
  for (int f = static_cast<int>(at * motion.frame_rate); f < frames; ++f) {
    motion.markers.row(f) += dropped;
  }
  return motion;
}

}  // namespace lasyn::testing_support
