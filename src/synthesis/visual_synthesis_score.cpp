#include "synthesis/visual_synthesis_score.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/error.hpp"
#include "face/head_pose_features.hpp"
#include "face/visual_segments.hpp"
#include "synthesis/visual_motion_synthesis.hpp"

namespace lasyn {
namespace {

constexpr double kDegrees = 180.0 / std::numbers::pi;
constexpr std::size_t kClasses = kVisualClassNames.size();

bool same_rate(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(a, b); }

void check_model_face(const VisualModel& model) {
  const auto coordinates = static_cast<Eigen::Index>(3 * model.markers.size());
  if (model.neutral.size() != coordinates || !model.neutral.allFinite()) {
    throw Error("visual model",
                fmt::format("neutral must hold {} finite values, 3 per marker", coordinates));
  }
  if (!std::isfinite(model.frame_rate) || model.frame_rate <= 0) {
    throw Error("visual model", "frame rate is not positive");
  }
}

void check_means(const ClassMeans& means, Eigen::Index coordinates) {
  const bool shaped = means.classes.size() == kClasses && means.markers.size() == kClasses &&
                      means.head.size() == kClasses && means.frames.size() == kClasses;
  if (!shaped) throw Error("class means", "expected one entry per class N, B, L");
  for (std::size_t c = 0; c < kClasses; ++c) {
    if (means.classes[c] != kVisualClassNames[c]) {
      throw Error("class means", fmt::format("class {} is \"{}\", expected {}", c, means.classes[c],
                                             kVisualClassNames[c]));
    }
    if (means.markers[c].size() != coordinates) {
      throw Error("class means", fmt::format("markers of class {} have {} values", means.classes[c],
                                             means.markers[c].size()));
    }
  }
}

// `frames` frames at the model's rate, every one the neutral face with the head at `pose`.
FaceMotion still_motion(const VisualModel& model, std::size_t frames, const HeadPose& pose) {
  if (frames == 0) throw Error("baseline", "no frames");
  if (frames > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    throw Error("baseline", fmt::format("{} frames are too many", frames));
  }
  FaceMotion motion;
  motion.frame_rate = model.frame_rate;
  motion.layout = marker_layout_of(model);
  motion.markers = model.neutral.transpose().replicate(static_cast<Eigen::Index>(frames), 1);
  motion.head.assign(frames, pose);
  return motion;
}

// The mean translation and the chordal mean orientation of a motion's head.
struct MeanPose {
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation;
};

MeanPose mean_pose(const FaceMotion& motion) {
  MeanPose mean;
  for (const HeadPose& pose : motion.head) mean.translation += pose.translation;
  mean.translation /= static_cast<double>(motion.frames());
  mean.rotation = mean_rotation(motion.head);
  return mean;
}

}  // namespace

void ScoreTotals::add(const ScoreTotals& other) {
  marker_squares += other.marker_squares;
  translation_squares += other.translation_squares;
  rotation_squares += other.rotation_squares;
  movement_translation_squares += other.movement_translation_squares;
  movement_rotation_squares += other.movement_rotation_squares;
  frames += other.frames;
  marker_values += other.marker_values;
  if (squares_by_marker.size() == 0)
    squares_by_marker = other.squares_by_marker;
  else if (other.squares_by_marker.size() != 0)
    squares_by_marker += other.squares_by_marker;
  largest_marker_jump_cm = std::max(largest_marker_jump_cm, other.largest_marker_jump_cm);
}

MotionError ScoreTotals::finish() const {
  if (frames == 0) throw Error("motion scores: no frames to score");
  const double n = static_cast<double>(frames);
  MotionError e;
  e.marker_rmse_cm = std::sqrt(marker_squares / static_cast<double>(marker_values));
  e.head_translation_rmse_cm = std::sqrt(translation_squares / (3 * n));
  e.head_rotation_rmse_deg = std::sqrt(rotation_squares / n);
  e.largest_marker_jump_cm = largest_marker_jump_cm;
  e.head_movement_translation_rmse_cm = std::sqrt(movement_translation_squares / (3 * n));
  e.head_movement_rotation_rmse_deg = std::sqrt(movement_rotation_squares / n);
  return e;
}

Eigen::VectorXd ScoreTotals::marker_rmse_cm() const {
  if (frames == 0) throw Error("motion scores: no frames to score");
  return (squares_by_marker / (3.0 * static_cast<double>(frames))).cwiseSqrt();
}

double rotation_angle_deg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  // atan2 on the quaternion keeps full precision for small angles, where acos of the trace
  // loses half the digits (a 1e-4 degree error would read as about 0.03 degrees).
  const Eigen::Quaterniond q(a.transpose() * b);
  return 2.0 * std::atan2(q.vec().norm(), std::abs(q.w())) * kDegrees;
}

double largest_marker_jump(const FaceMotion& motion) {
  check_face_motion(motion, "face motion");
  double largest = 0;
  for (Eigen::Index t = 1; t < motion.markers.rows(); ++t) {
    for (int m = 0; m < motion.layout.size(); ++m) {
      const double jump =
          (motion.markers.row(t).segment<3>(3 * m) - motion.markers.row(t - 1).segment<3>(3 * m))
              .norm();
      largest = std::max(largest, jump);
    }
  }
  return largest;
}

ScoreTotals motion_error_sums(const FaceMotion& synthesized, const FaceMotion& original) {
  check_face_motion(synthesized, "synthesized motion");
  check_face_motion(original, "original motion");
  if (synthesized.frames() != original.frames()) {
    throw Error("motion scores", fmt::format("synthesized motion has {} frames, the original {}",
                                             synthesized.frames(), original.frames()));
  }
  if (!same_rate(synthesized.frame_rate, original.frame_rate)) {
    throw Error("motion scores",
                fmt::format("synthesized motion is at {:f} Hz, the original at {:f} Hz",
                            synthesized.frame_rate, original.frame_rate));
  }
  if (synthesized.layout.names != original.layout.names)
    throw Error("motion scores", "the synthesized motion's markers are not the original's");
  ScoreTotals sums;
  sums.frames = original.frames();
  sums.marker_values = static_cast<std::size_t>(original.markers.size());
  const MeanPose synthesized_mean = mean_pose(synthesized), original_mean = mean_pose(original);
  const Eigen::RowVectorXd squares =
      (synthesized.markers - original.markers).colwise().squaredNorm();
  sums.marker_squares = squares.sum();
  sums.squares_by_marker =
      Eigen::Map<const Eigen::Matrix3Xd>(squares.data(), 3, original.layout.size())
          .colwise()
          .sum()
          .transpose();
  for (std::size_t t = 0; t < sums.frames; ++t) {
    const HeadPose& s = synthesized.head[t];
    const HeadPose& o = original.head[t];
    sums.translation_squares += (s.translation - o.translation).squaredNorm();
    const double angle = rotation_angle_deg(s.rotation(), o.rotation());
    sums.rotation_squares += angle * angle;
    sums.movement_translation_squares += ((s.translation - synthesized_mean.translation) -
                                          (o.translation - original_mean.translation))
                                             .squaredNorm();
    const double movement = rotation_angle_deg(synthesized_mean.rotation.transpose() * s.rotation(),
                                               original_mean.rotation.transpose() * o.rotation());
    sums.movement_rotation_squares += movement * movement;
  }
  sums.largest_marker_jump_cm = largest_marker_jump(synthesized);
  return sums;
}

MotionError score_motion(const FaceMotion& synthesized, const FaceMotion& original) {
  return motion_error_sums(synthesized, original).finish();
}

ClassMeans class_means(const VisualModel& model, const std::vector<FaceMotion>& training,
                       const std::vector<std::vector<Label>>& training_labels) {
  check_model_face(model);
  if (training.size() != training_labels.size()) {
    throw Error("class means", fmt::format("{} training motions but {} label lists",
                                           training.size(), training_labels.size()));
  }
  std::vector<Eigen::VectorXd> marker_sums(kClasses, Eigen::VectorXd::Zero(model.dimensions()));
  std::vector<HeadPoseVector> head_sums(kClasses, HeadPoseVector::Zero());
  ClassMeans means;
  means.frames.assign(kClasses, 0);
  std::size_t all_frames = 0;
  for (std::size_t u = 0; u < training.size(); ++u) {
    const std::string what = fmt::format("training utterance {}", u);
    const FaceMotion& motion = training[u];
    check_face_motion(motion, what);
    const std::vector<int> classes = frame_classes(
        training_labels[u], static_cast<int>(motion.frames()), motion.frame_rate, what + " labels");
    for (std::size_t t = 0; t < motion.frames(); ++t) {
      const HeadPoseVector head = head_pose_features(motion.head[t], model.head_reference);
      means.overall_head += head;
      ++all_frames;
      if (classes[t] < 0) continue;
      const auto c = static_cast<std::size_t>(classes[t]);
      marker_sums[c] += motion.markers.row(static_cast<Eigen::Index>(t)).transpose();
      head_sums[c] += head;
      ++means.frames[c];
    }
  }
  if (all_frames == 0) throw Error("class means", "no training frames");
  means.overall_head /= static_cast<double>(all_frames);
  for (std::size_t c = 0; c < kClasses; ++c) {
    means.classes.emplace_back(kVisualClassNames[c]);
    const double n = static_cast<double>(means.frames[c]);
    means.markers.push_back(n > 0 ? Eigen::VectorXd(marker_sums[c] / n) : model.neutral);
    means.head.push_back(n > 0 ? HeadPoseVector(head_sums[c] / n) : means.overall_head);
  }
  return means;
}

FaceMotion neutral_baseline(const VisualModel& model, const ClassMeans& means, std::size_t frames) {
  check_model_face(model);
  return still_motion(model, frames,
                      head_pose_from_features(means.overall_head, model.head_reference));
}

FaceMotion class_mean_baseline(const VisualModel& model, const ClassMeans& means,
                               const std::vector<Label>& labels, std::size_t frames) {
  check_model_face(model);
  check_means(means, model.dimensions());
  FaceMotion motion = neutral_baseline(model, means, frames);
  const std::vector<int> classes =
      frame_classes(labels, static_cast<int>(frames), model.frame_rate, "baseline labels");
  std::vector<HeadPose> poses;
  for (const HeadPoseVector& head : means.head) {
    poses.push_back(head_pose_from_features(head, model.head_reference));
  }
  for (std::size_t t = 0; t < frames; ++t) {
    if (classes[t] < 0) continue;
    const auto c = static_cast<std::size_t>(classes[t]);
    if (means.frames[c] == 0) {
      throw Error(
          "baseline labels",
          fmt::format("frame {} is of class {}, which no training frame had", t, means.classes[c]));
    }
    motion.markers.row(static_cast<Eigen::Index>(t)) = means.markers[c].transpose();
    motion.head[t] = poses[c];
  }
  return motion;
}

}  // namespace lasyn
