#include "render/rig/motion_sampler.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "face/face_bvh.hpp"
#include "face/marker_set.hpp"

namespace lasyn {
namespace {

void check_motion(const FaceMotion& motion) {
  if (motion.frames() == 0) throw Error("face motion: no frames to sample");
  if (!std::isfinite(motion.frame_rate) || motion.frame_rate <= 0)
    throw Error(
        fmt::format("face motion: frame rate {:f} is not a positive number", motion.frame_rate));
  if (motion.markers.rows() != static_cast<Eigen::Index>(motion.frames()) ||
      motion.markers.cols() != motion.layout.coordinates())
    throw Error(fmt::format("face motion: marker matrix is {} x {}, expected {} x {}",
                            motion.markers.rows(), motion.markers.cols(), motion.frames(),
                            motion.layout.coordinates()));
}

FacePose frame_pose(const FaceMotion& motion, std::size_t i) {
  return {motion.markers.row(static_cast<Eigen::Index>(i)).transpose(), motion.head[i]};
}

HeadPose blend(const HeadPose& a, const HeadPose& b, double w) {
  const Eigen::Quaterniond qa(a.rotation()), qb(b.rotation());
  HeadPose pose;
  pose.translation = (1 - w) * a.translation + w * b.translation;
  pose.rotation_deg = zxy_euler_degrees(qa.slerp(w, qb).toRotationMatrix());
  return pose;
}

FacePose sample_checked(const FaceMotion& motion, double t) {
  if (!std::isfinite(t)) throw Error("face motion: sample time is not finite");
  const double position = t * motion.frame_rate;
  const std::size_t last = motion.frames() - 1;
  if (position <= 0) return frame_pose(motion, 0);
  if (position >= static_cast<double>(last)) return frame_pose(motion, last);
  // k / fps * rate is not always a whole number in floating point even when k / fps is a
  // frame's time (0.29 * 100 = 28.999...); within 1e-9 frames it is that frame.
  const double nearest = std::round(position);
  if (std::abs(position - nearest) < 1e-9)
    return frame_pose(motion, static_cast<std::size_t>(nearest));
  const auto i = static_cast<std::size_t>(std::floor(position));
  const double w = position - static_cast<double>(i);
  const auto row = static_cast<Eigen::Index>(i);
  return {((1 - w) * motion.markers.row(row) + w * motion.markers.row(row + 1)).transpose(),
          blend(motion.head[i], motion.head[i + 1], w)};
}

}  // namespace

FacePose sample_motion(const FaceMotion& motion, double t) {
  check_motion(motion);
  return sample_checked(motion, t);
}

std::vector<FacePose> sample_motion_at_frames(const FaceMotion& motion, double fps, int frames) {
  check_motion(motion);
  if (!std::isfinite(fps) || fps <= 0)
    throw Error(fmt::format("face motion: video frame rate {:f} is not a positive number", fps));
  if (frames < 0) throw Error(fmt::format("face motion: negative frame count {}", frames));
  std::vector<FacePose> poses;
  poses.reserve(static_cast<std::size_t>(frames));
  for (int k = 0; k < frames; ++k) poses.push_back(sample_checked(motion, k / fps));
  return poses;
}

}  // namespace lasyn
