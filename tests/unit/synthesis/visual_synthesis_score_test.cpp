#include "synthesis/visual_synthesis_score.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/error.hpp"
#include "face/face_bvh.hpp"
#include "face/marker_set.hpp"

namespace lasyn {
namespace {

constexpr double kDegrees = 180.0 / std::numbers::pi;

// Frame t has every marker coordinate at values[t] and the head at translation
// (values[t], 0, 0) and pitch values[t] degrees: the arithmetic of every mean is then done on
// the values alone (with an identity reference a pure pitch is the rotation vector (p, 0, 0)).
FaceMotion motion_of(const std::vector<double>& values) {
  FaceMotion motion;
  motion.frame_rate = 100;
  motion.markers.resize(static_cast<Eigen::Index>(values.size()), 99);
  for (std::size_t t = 0; t < values.size(); ++t) {
    motion.markers.row(static_cast<Eigen::Index>(t)).setConstant(values[t]);
    HeadPose pose;
    pose.translation = Eigen::Vector3d(values[t], 0, 0);
    pose.rotation_deg = Eigen::Vector3d(values[t], 0, 0);
    motion.head.push_back(pose);
  }
  return motion;
}

VisualModel identity_model() {
  VisualModel model;
  model.frame_rate = 100;
  model.markers = template_layout().names;
  model.neutral = neutral_template();
  model.pca_mean = Eigen::VectorXd::Zero(99);
  model.pca_basis = Eigen::MatrixXd::Identity(99, 2);
  return model;
}

Label label(double start, double end, const std::string& name) {
  return Label{to_htk_units(start), to_htk_units(end), name, std::nullopt};
}

HeadPose turned(const HeadPose& pose, double degrees, const Eigen::Vector3d& axis) {
  HeadPose out = pose;
  out.rotation_deg = zxy_euler_degrees(
      pose.rotation() *
      Eigen::AngleAxisd(degrees / kDegrees, axis.normalized()).toRotationMatrix());
  return out;
}

TEST(VisualSynthesisScore, AConstantOffsetGivesThatMarkerRmse) {
  const FaceMotion original = motion_of({0.5, 1.0, -2.0, 0.25});
  FaceMotion synthesized = original;
  synthesized.markers.array() += 0.3;
  const MotionError e = score_motion(synthesized, original);
  EXPECT_NEAR(e.marker_rmse_cm, 0.3, 1e-12);
  EXPECT_EQ(e.head_translation_rmse_cm, 0);
  EXPECT_NEAR(e.head_rotation_rmse_deg, 0, 1e-9);
}

TEST(VisualSynthesisScore, MarkerRmseAveragesSquaresOverFramesAndCoordinates) {
  const FaceMotion original = motion_of({0, 0});
  FaceMotion synthesized = original;
  synthesized.markers.row(1).setConstant(0.3);  // frame 0 exact: sqrt(0.09 / 2)
  synthesized.markers(0, 7) = 99 * 0.01;        // one coordinate: adds 0.9801 / 198
  const double expected = std::sqrt((99 * 0.09 + 0.9801) / 198);
  EXPECT_NEAR(score_motion(synthesized, original).marker_rmse_cm, expected, 1e-12);
}

// Marker by marker: coordinate 7 is marker 2's y, so only marker 2 carries that error.
TEST(VisualSynthesisScore, MarkerRmseByMarkerNamesWhereTheErrorIs) {
  const FaceMotion original = motion_of({0, 0});
  FaceMotion synthesized = original;
  synthesized.markers(0, 7) = 0.6;
  synthesized.markers.col(30).setConstant(0.1);  // marker 10, x, both frames
  ScoreTotals totals = motion_error_sums(synthesized, original);
  totals.add(motion_error_sums(original, original));  // two more exact frames
  const Eigen::VectorXd by_marker = totals.marker_rmse_cm();
  ASSERT_EQ(by_marker.size(), kMarkerCount);
  EXPECT_NEAR(by_marker[2], std::sqrt(0.36 / 12), 1e-12);
  EXPECT_NEAR(by_marker[10], std::sqrt(0.02 / 12), 1e-12);
  EXPECT_NEAR(by_marker.squaredNorm() / kMarkerCount, std::pow(totals.finish().marker_rmse_cm, 2),
              1e-12);
  EXPECT_EQ(by_marker.sum(), by_marker[2] + by_marker[10]);
}

TEST(VisualSynthesisScore, HeadTranslationRmseIsOverTheThreeValues) {
  const FaceMotion original = motion_of({1, 2, 3});
  FaceMotion synthesized = original;
  for (HeadPose& pose : synthesized.head) pose.translation += Eigen::Vector3d(1, 2, 2);
  const MotionError e = score_motion(synthesized, original);
  EXPECT_NEAR(e.head_translation_rmse_cm, std::sqrt(3.0), 1e-12);  // sqrt(9 / 3)
  EXPECT_EQ(e.marker_rmse_cm, 0);
}

TEST(VisualSynthesisScore, HeadRotationRmseIsTheGeodesicAngle) {
  FaceMotion original = motion_of({0, 0, 0});
  original.head[0].rotation_deg << 10, -20, 5;
  original.head[1].rotation_deg << -30, 45, 12;
  original.head[2].rotation_deg << 80, 170, -60;
  FaceMotion synthesized = original;
  const Eigen::Vector3d axis(1, 2, -2);
  for (HeadPose& pose : synthesized.head) pose = turned(pose, 3, axis);
  EXPECT_NEAR(score_motion(synthesized, original).head_rotation_rmse_deg, 3, 1e-9);
  // Different angles per frame: the RMS, sqrt((9 + 16 + 144) / 3).
  synthesized.head[1] = turned(original.head[1], 4, Eigen::Vector3d(0, 0, 1));
  synthesized.head[2] = turned(original.head[2], -12, Eigen::Vector3d(3, -1, 0.5));
  EXPECT_NEAR(score_motion(synthesized, original).head_rotation_rmse_deg,
              std::sqrt((9.0 + 16 + 144) / 3), 1e-9);
}

TEST(VisualSynthesisScore, HeadMovementLeavesThePostureOut) {
  // Another posture (the whole head moved and turned in the world) changes the pose RMSEs but
  // not the movement.
  FaceMotion original = motion_of({0, 2, 4});
  original.head[1].rotation_deg << 2, 7, -3;
  FaceMotion synthesized = original;
  const Eigen::Matrix3d posture =
      Eigen::AngleAxisd(3 / kDegrees, Eigen::Vector3d(1, 2, -2).normalized()).toRotationMatrix();
  for (HeadPose& pose : synthesized.head) {
    pose.translation += Eigen::Vector3d(1, -2, 0.5);
    pose.rotation_deg = zxy_euler_degrees(posture * pose.rotation());
  }
  const MotionError moved = score_motion(synthesized, original);
  EXPECT_NEAR(moved.head_rotation_rmse_deg, 3, 1e-9);
  EXPECT_GT(moved.head_translation_rmse_cm, 1);
  EXPECT_NEAR(moved.head_movement_rotation_rmse_deg, 0, 1e-9);
  EXPECT_NEAR(moved.head_movement_translation_rmse_cm, 0, 1e-12);
  // A still head against one pitching 0, 2, 4 degrees and moving 0, 2, 4 cm: movements of
  // -2, 0, 2 about the means are all missed.
  const FaceMotion nodding = motion_of({0, 2, 4});
  const FaceMotion still = motion_of({7, 7, 7});
  const MotionError e = score_motion(still, nodding);
  EXPECT_NEAR(e.head_movement_rotation_rmse_deg, std::sqrt(8.0 / 3), 1e-9);
  EXPECT_NEAR(e.head_movement_translation_rmse_cm, std::sqrt(8.0 / 9), 1e-12);
}

TEST(VisualSynthesisScore, RotationAngleIsPreciseForTinyAnglesAndHalfTurns) {
  const Eigen::Matrix3d a = Eigen::AngleAxisd(0.7, Eigen::Vector3d(0, 0.6, 0.8)).toRotationMatrix();
  for (const double degrees : {1e-6, 0.01, 90.0, 179.9}) {
    const Eigen::Matrix3d b =
        a * Eigen::AngleAxisd(degrees / kDegrees, Eigen::Vector3d::UnitX()).toRotationMatrix();
    EXPECT_NEAR(rotation_angle_deg(a, b), degrees, 1e-9 * std::max(1.0, degrees)) << degrees;
    EXPECT_NEAR(rotation_angle_deg(b, a), degrees, 1e-9 * std::max(1.0, degrees)) << degrees;
  }
}

TEST(VisualSynthesisScore, LargestJumpIsThePerMarkerDistanceBetweenFrames) {
  FaceMotion motion = motion_of({0, 0.1, 0.2, 0.3});  // every marker moves by 0.1*sqrt(3)
  EXPECT_NEAR(largest_marker_jump(motion), 0.1 * std::sqrt(3.0), 1e-12);
  motion.markers.row(2).segment<3>(3 * 5) += Eigen::RowVector3d(0.3, 0.4, 0);
  // Marker 5 moves by (0.4, 0.5, 0.1) into frame 2 and by (-0.2, -0.3, 0.1) out of it.
  EXPECT_NEAR(largest_marker_jump(motion), std::sqrt(0.16 + 0.25 + 0.01), 1e-12);
  EXPECT_EQ(largest_marker_jump(motion_of({4})), 0);
  // The head does not move the head-frame markers.
  FaceMotion still = motion_of({1, 1});
  still.head[1].translation << 5, 5, 5;
  EXPECT_EQ(largest_marker_jump(still), 0);
}

TEST(VisualSynthesisScore, ScoreReportsTheJumpOfTheScoredMotion) {
  const FaceMotion original = motion_of({0, 1, 2});
  const FaceMotion synthesized = motion_of({0, 0.1, 0.2});
  EXPECT_NEAR(score_motion(synthesized, original).largest_marker_jump_cm, 0.1 * std::sqrt(3.0),
              1e-12);
}

TEST(VisualSynthesisScore, CorpusRmseIsOverAllFramesNotAMeanOfUtterances) {
  const FaceMotion a = motion_of({0});
  FaceMotion a_synth = a;
  a_synth.markers.array() += 3;
  const FaceMotion b = motion_of({0, 0, 0});
  FaceMotion b_synth = b;
  b_synth.markers.array() += 1;
  b_synth.markers.row(1).array() += 0.5;  // a jump of 0.5 sqrt(3) in utterance b
  ScoreTotals totals;
  totals.add(motion_error_sums(a_synth, a));
  totals.add(motion_error_sums(b_synth, b));
  EXPECT_EQ(totals.frames, 4u);
  const MotionError e = totals.finish();
  // (9 + 1 + 2.25 + 1) / 4 per coordinate; a mean of the per-utterance RMSEs would say 2.1.
  EXPECT_NEAR(e.marker_rmse_cm, std::sqrt(13.25 / 4), 1e-12);
  EXPECT_NEAR(e.largest_marker_jump_cm, 0.5 * std::sqrt(3.0), 1e-12);
}

TEST(VisualSynthesisScore, MismatchedOrInvalidMotionsAreErrors) {
  const FaceMotion original = motion_of({0, 1, 2});
  EXPECT_THROW(score_motion(motion_of({0, 1}), original), Error);
  FaceMotion other_rate = original;
  other_rate.frame_rate = 50;
  EXPECT_THROW(score_motion(other_rate, original), Error);
  FaceMotion bad = original;
  bad.markers(1, 3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(score_motion(bad, original), Error);
  EXPECT_THROW(score_motion(original, bad), Error);
  bad = original;
  bad.head.pop_back();
  EXPECT_THROW(score_motion(bad, original), Error);
  EXPECT_THROW(ScoreTotals{}.finish(), Error);
}

// Two hand-made utterances: frames at 100 Hz, class by frame centre.
//   u1: values 1 2 | 10 20     labels N [0, 0.02) L [0.02, 0.04)
//   u2: values 3 | 5 7 | 100   labels N [0, 0.01) B [0.01, 0.03), frame 3 unlabelled
struct TwoUtterances {
  std::vector<FaceMotion> motions{motion_of({1, 2, 10, 20}), motion_of({3, 5, 7, 100})};
  std::vector<std::vector<Label>> labels{{label(0, 0.02, "N"), label(0.02, 0.04, "L")},
                                         {label(0, 0.01, "N"), label(0.01, 0.03, "B")}};
};

TEST(VisualSynthesisScore, ClassMeansAverageTheTrainingFramesOfEachClass) {
  const TwoUtterances data;
  const ClassMeans means = class_means(identity_model(), data.motions, data.labels);
  ASSERT_EQ(means.classes, (std::vector<std::string>{"N", "B", "L"}));
  EXPECT_EQ(means.frames, (std::vector<std::size_t>{3, 2, 2}));
  const double expected[3] = {2, 6, 15};  // (1 + 2 + 3) / 3, (5 + 7) / 2, (10 + 20) / 2
  for (int c = 0; c < 3; ++c) {
    ASSERT_EQ(means.markers[c].size(), 99);
    EXPECT_NEAR(means.markers[c].minCoeff(), expected[c], 1e-12);
    EXPECT_NEAR(means.markers[c].maxCoeff(), expected[c], 1e-12);
    HeadPoseVector head;
    head << expected[c], 0, 0, expected[c], 0, 0;
    EXPECT_LT((means.head[c] - head).cwiseAbs().maxCoeff(), 1e-9) << c;
  }
  HeadPoseVector overall;  // every frame, the unlabelled one too: 148 / 8
  overall << 18.5, 0, 0, 18.5, 0, 0;
  EXPECT_LT((means.overall_head - overall).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(VisualSynthesisScore, ClassMeansOfHeadAreRelativeToTheReference) {
  const TwoUtterances data;
  VisualModel model = identity_model();
  model.head_reference =
      Eigen::AngleAxisd(5 / kDegrees, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const ClassMeans means = class_means(model, data.motions, data.labels);
  // Pitches about the same axis as the reference: the features are the pitch minus 5 degrees.
  EXPECT_NEAR(means.head[0][3], 2 - 5, 1e-9);
  EXPECT_NEAR(means.head[2][3], 15 - 5, 1e-9);
  EXPECT_NEAR(means.overall_head[3], 18.5 - 5, 1e-9);
  EXPECT_NEAR(means.overall_head[0], 18.5, 1e-12);
}

TEST(VisualSynthesisScore, TheNeutralBaselineIsTheNeutralFaceAtTheMeanHeadPose) {
  const TwoUtterances data;
  const VisualModel model = identity_model();
  const FaceMotion baseline =
      neutral_baseline(model, class_means(model, data.motions, data.labels), 5);
  ASSERT_EQ(baseline.frames(), 5u);
  ASSERT_EQ(baseline.markers.rows(), 5);
  ASSERT_EQ(baseline.markers.cols(), 99);
  EXPECT_EQ(baseline.frame_rate, 100);
  for (int t = 0; t < 5; ++t) {
    EXPECT_EQ(baseline.markers.row(t).transpose(), model.neutral);
    EXPECT_NEAR(baseline.head[t].translation.x(), 18.5, 1e-12);
    EXPECT_LT((baseline.head[t].rotation_deg - Eigen::Vector3d(18.5, 0, 0)).norm(), 1e-9);
  }
  EXPECT_THROW(neutral_baseline(model, class_means(model, data.motions, data.labels), 0), Error);
}

TEST(VisualSynthesisScore, TheClassMeanBaselineFollowsTheLabels) {
  const TwoUtterances data;
  const VisualModel model = identity_model();
  const ClassMeans means = class_means(model, data.motions, data.labels);
  // Frames 0-1 N, 2-4 L, 5 unlabelled (the neutral baseline's face and head).
  const std::vector<Label> labels{label(0, 0.02, "N"), label(0.02, 0.05, "L")};
  const FaceMotion baseline = class_mean_baseline(model, means, labels, 6);
  ASSERT_EQ(baseline.frames(), 6u);
  const double face[6] = {2, 2, 15, 15, 15, 0};
  const double pitch[6] = {2, 2, 15, 15, 15, 18.5};
  for (int t = 0; t < 6; ++t) {
    if (t < 5) {
      EXPECT_NEAR(baseline.markers.row(t).minCoeff(), face[t], 1e-12) << t;
      EXPECT_NEAR(baseline.markers.row(t).maxCoeff(), face[t], 1e-12) << t;
    } else {
      EXPECT_EQ(baseline.markers.row(t).transpose(), model.neutral);
    }
    EXPECT_NEAR(baseline.head[t].rotation_deg.x(), pitch[t], 1e-9) << t;
    EXPECT_NEAR(baseline.head[t].translation.x(), pitch[t], 1e-9) << t;
  }
  // Scoring the baseline against u1 itself: frames 0-1 off by 1 and 0, 2-3 by 5 and 5.
  const FaceMotion b4 = class_mean_baseline(model, means, data.labels[0], 4);
  EXPECT_NEAR(score_motion(b4, data.motions[0]).marker_rmse_cm, std::sqrt((1.0 + 0 + 25 + 25) / 4),
              1e-12);
}

TEST(VisualSynthesisScore, BadTrainingDataAndUnseenClassesAreErrors) {
  const VisualModel model = identity_model();
  TwoUtterances data;
  data.labels.pop_back();
  EXPECT_THROW(class_means(model, data.motions, data.labels), Error);
  data = TwoUtterances{};
  data.labels[1][1].name = "X";
  EXPECT_THROW(class_means(model, data.motions, data.labels), Error);
  EXPECT_THROW(class_means(model, {}, {}), Error);
  data = TwoUtterances{};
  data.motions[0].markers(0, 0) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(class_means(model, data.motions, data.labels), Error);

  // No B frame in training: a B frame cannot take B's mean.
  data = TwoUtterances{};
  data.labels[1] = {label(0, 0.01, "N")};
  const ClassMeans means = class_means(model, data.motions, data.labels);
  EXPECT_EQ(means.frames[1], 0u);
  EXPECT_THROW(class_mean_baseline(model, means, {label(0, 0.02, "B")}, 3), Error);
  EXPECT_NO_THROW(class_mean_baseline(model, means, {label(0, 0.02, "L")}, 3));
  ClassMeans broken = means;
  broken.markers.pop_back();
  EXPECT_THROW(class_mean_baseline(model, broken, {}, 3), Error);
}

}  // namespace
}  // namespace lasyn
