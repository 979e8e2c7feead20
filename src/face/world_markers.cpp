#include "face/world_markers.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/error.hpp"
#include "face/face_bvh.hpp"
#include "face/marker_set.hpp"
#include "face/rigid_fit.hpp"

namespace lasyn {
namespace {

Eigen::Matrix3Xd as_points(const Eigen::VectorXd& values) {
  return Eigen::Map<const Eigen::Matrix3Xd>(values.data(), 3, kMarkerCount);
}

// The weights to fit with, checked once on the template itself so that a fit failing later can
// only be the frame's fault.
Eigen::VectorXd checked_weights(const Eigen::VectorXd& weights, const Eigen::Matrix3Xd& neutral,
                                const std::string& file) {
  const Eigen::VectorXd chosen = weights.size() == 0 ? stable_marker_weights() : weights;
  if (chosen.size() != kMarkerCount) {
    throw Error(file, fmt::format("{} marker weights given, one per marker ({}) expected",
                                  chosen.size(), kMarkerCount));
  }
  try {
    fit_rigid(neutral, neutral, chosen);
  } catch (const Error& e) {
    throw Error(file, std::string("marker weights: ") + e.what());
  }
  return chosen;
}

void check_finite(const Eigen::Matrix3Xd& points, Eigen::Index frame, const std::string& file) {
  for (int i = 0; i < kMarkerCount; ++i) {
    if (!points.col(i).allFinite()) {
      throw Error(file, fmt::format("frame {}: marker {} has a non-finite coordinate", frame,
                                    marker_set()[i].name));
    }
  }
}

// The head pose of one frame: the rigid motion of the template onto the observed markers.
HeadPose fit_head(const Eigen::Matrix3Xd& neutral, const Eigen::Matrix3Xd& observed,
                  const Eigen::VectorXd& weights, Eigen::Index frame, const std::string& file,
                  bool stable_weights) {
  Eigen::Isometry3d fit;
  try {
    fit = fit_rigid(neutral, observed, weights);
  } catch (const Error&) {
    // The weights, the template and the coordinates passed their checks: only the geometry of
    // this frame's weighted markers is left to blame.
    throw Error(file, fmt::format("frame {}: {} markers are collinear, so the head rotation is "
                                  "not determined",
                                  frame, stable_weights ? "stable" : "weighted"));
  }
  HeadPose pose;
  pose.translation = fit.translation();
  pose.rotation_deg = zxy_euler_degrees(fit.linear());
  return pose;
}

}  // namespace

Eigen::VectorXd stable_marker_weights() {
  Eigen::VectorXd weights(kMarkerCount);
  for (int i = 0; i < kMarkerCount; ++i) weights[i] = marker_set()[i].stable ? 1.0 : 0.0;
  return weights;
}

FaceMotion face_motion_from_world_markers(const Eigen::MatrixXd& world, double frame_rate,
                                          const std::string& file, const Eigen::VectorXd& weights) {
  if (world.cols() != 3 * kMarkerCount) {
    throw Error(file, fmt::format("{} marker coordinates per frame, {} expected", world.cols(),
                                  3 * kMarkerCount));
  }
  if (!std::isfinite(frame_rate) || frame_rate <= 0) {
    throw Error(file, fmt::format("frame rate {} Hz is not a finite positive number", frame_rate));
  }
  const Eigen::Matrix3Xd neutral = as_points(neutral_template());
  const Eigen::VectorXd w = checked_weights(weights, neutral, file);

  FaceMotion motion;
  motion.frame_rate = frame_rate;
  motion.head.reserve(static_cast<std::size_t>(world.rows()));
  motion.markers.resize(world.rows(), 3 * kMarkerCount);
  for (Eigen::Index f = 0; f < world.rows(); ++f) {
    const Eigen::VectorXd row = world.row(f).transpose();
    const Eigen::Matrix3Xd observed = as_points(row);
    check_finite(observed, f, file);
    const HeadPose pose = fit_head(neutral, observed, w, f, file, weights.size() == 0);
    // Through the pose as stored, so that HeadPose::to_world gives the observed markers back.
    const Eigen::Matrix3Xd head =
        pose.rotation().transpose() * (observed.colwise() - pose.translation);
    motion.markers.row(f) = Eigen::Map<const Eigen::RowVectorXd>(head.data(), 3 * kMarkerCount);
    motion.head.push_back(pose);
  }
  return motion;
}

}  // namespace lasyn
