#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "face/face_motion.hpp"
#include "face/head_pose_features.hpp"
#include "formats/htk_label.hpp"
#include "formats/visual_model.hpp"

namespace lasyn {

// How far a synthesized motion is from the original of the same utterance.
struct MotionError {
  double marker_rmse_cm = 0;            // over frames and the 99 head-frame coordinates
  double head_translation_rmse_cm = 0;  // over frames and the 3 translation values
  double head_rotation_rmse_deg = 0;    // RMS over frames of the geodesic angle between poses
  double largest_marker_jump_cm = 0;    // of the scored motion: largest_marker_jump
  // The head's movement within the utterance: the same two RMSEs once each motion's own mean
  // pose (mean translation, chordal mean orientation) is taken out of it. A subject's posture
  // differs from one recording to the next, and no transcription can tell it; this is what
  // remains for a model to get right.
  double head_movement_translation_rmse_cm = 0;
  double head_movement_rotation_rmse_deg = 0;
};

// Squared errors summed with their frame count, so that a corpus-level score is the RMSE over
// every frame of every utterance (long utterances weigh more), not a mean of per-utterance
// RMSEs.
struct ScoreTotals {
  double marker_squares = 0;       // cm^2, summed over frames x 3 coordinates per marker
  double translation_squares = 0;  // cm^2, summed over frames x 3 values
  double rotation_squares = 0;     // deg^2, summed over frames
  double movement_translation_squares = 0, movement_rotation_squares = 0;  // posture removed
  std::size_t frames = 0;
  std::size_t marker_values = 0;      // the coordinates marker_squares sums over
  Eigen::VectorXd squares_by_marker;  // marker_squares marker by marker (empty: none added)
  double largest_marker_jump_cm = 0;  // the largest of any utterance added

  void add(const ScoreTotals& other);
  // Throws Error when no frame was added.
  MotionError finish() const;
  // Per marker, the RMSE over frames and its 3 coordinates, cm. Throws Error as finish().
  Eigen::VectorXd marker_rmse_cm() const;
};

// Both motions are checked (check_face_motion) and must have the same markers, frame count and
// rate.
ScoreTotals motion_error_sums(const FaceMotion& synthesized, const FaceMotion& original);
MotionError score_motion(const FaceMotion& synthesized, const FaceMotion& original);

// The largest displacement (Euclidean, cm, head frame) of any marker between consecutive
// frames: how smooth the motion is. 0 for fewer than two frames.
double largest_marker_jump(const FaceMotion& motion);

// The geodesic angle (degrees, in [0, 180]) of the rotation taking `a` to `b`: a^T b.
double rotation_angle_deg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

// Per visual class (kVisualClassNames order) the mean head-frame markers and head pose
// features (head_pose_features about model.head_reference) over the training frames of that
// class, and the mean head features over every training frame.
struct ClassMeans {
  std::vector<std::string> classes;  // N, B, L
  std::vector<Eigen::VectorXd>
      markers;                       // 3 per marker each; the neutral face for a class never seen
  std::vector<HeadPoseVector> head;  // overall_head for a class never seen
  std::vector<std::size_t> frames;   // training frames of each class
  HeadPoseVector overall_head = HeadPoseVector::Zero();
};

// Throws Error for a label list per motion that does not pair up, an invalid motion, labels
// other than N, B and L, or no training frames at all.
ClassMeans class_means(const VisualModel& model, const std::vector<FaceMotion>& training,
                       const std::vector<std::vector<Label>>& training_labels);

// The baselines synthesized motion is compared against, `frames` frames at the model's rate.
// The neutral face throughout, the head at the training data's mean pose.
FaceMotion neutral_baseline(const VisualModel& model, const ClassMeans& means, std::size_t frames);
// Each frame the mean face and head pose of its class under `labels` (frame_classes); frames
// outside every label take the neutral baseline's. Throws Error for a frame whose class had no
// training frames.
FaceMotion class_mean_baseline(const VisualModel& model, const ClassMeans& means,
                               const std::vector<Label>& labels, std::size_t frames);

}  // namespace lasyn
