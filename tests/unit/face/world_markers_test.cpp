#include "face/world_markers.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <numbers>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "corpus/demo/laugh_face.hpp"
#include "corpus/demo/laugh_plan.hpp"
#include "face/marker_set.hpp"
#include "face/rigid_fit.hpp"

namespace lasyn {
namespace {

using testing::HasSubstr;
using testing::ThrowsMessage;

constexpr double kDegrees = 180.0 / std::numbers::pi;

Eigen::Vector3d marker_of(const Eigen::MatrixXd& values, Eigen::Index frame, int marker) {
  return values.row(frame).segment<3>(3 * marker).transpose();
}

// Random head poses, the skull markers exactly on the template and every other marker moved by
// up to a centimetre or so, as a laughing face moves them.
FaceMotion deforming_motion(int frames, std::uint64_t seed) {
  Rng rng(seed);
  FaceMotion motion;
  motion.frame_rate = 100.0;
  motion.markers.resize(frames, 3 * kMarkerCount);
  const Eigen::VectorXd neutral = neutral_template();
  for (int f = 0; f < frames; ++f) {
    HeadPose pose;
    pose.translation = Eigen::Vector3d(rng.normal(0, 3), rng.normal(160, 3), rng.normal(0, 3));
    pose.rotation_deg = Eigen::Vector3d(rng.normal(0, 20), rng.normal(0, 30), rng.normal(0, 20));
    motion.head.push_back(pose);
    for (int i = 0; i < kMarkerCount; ++i) {
      const double spread = marker_set()[i].stable ? 0.0 : 0.5;
      for (int d = 0; d < 3; ++d)
        motion.markers(f, 3 * i + d) = neutral[3 * i + d] + rng.normal(0, spread);
    }
  }
  return motion;
}

Eigen::MatrixXd world_of(const FaceMotion& motion) {
  Eigen::MatrixXd world(motion.markers.rows(), motion.markers.cols());
  for (Eigen::Index f = 0; f < world.rows(); ++f) {
    for (int i = 0; i < kMarkerCount; ++i) {
      world.row(f).segment<3>(3 * i) =
          motion.head[f].to_world(marker_of(motion.markers, f, i)).transpose();
    }
  }
  return world;
}

// The angle of the rotation taking one pose's orientation to the other's, degrees.
double rotation_error_deg(const HeadPose& a, const HeadPose& b) {
  return Eigen::AngleAxisd(a.rotation().transpose() * b.rotation()).angle() * kDegrees;
}

void expect_same_motion(const FaceMotion& actual, const FaceMotion& expected, double tolerance) {
  ASSERT_EQ(actual.frames(), expected.frames());
  EXPECT_EQ(actual.frame_rate, expected.frame_rate);
  for (std::size_t f = 0; f < expected.frames(); ++f) {
    EXPECT_LT((actual.head[f].translation - expected.head[f].translation).norm(), tolerance);
    EXPECT_LT((actual.head[f].rotation_deg - expected.head[f].rotation_deg).norm(), tolerance)
        << "frame " << f;
  }
  EXPECT_LT((actual.markers - expected.markers).cwiseAbs().maxCoeff(), tolerance);
}

TEST(WorldMarkers, StableWeightsPickTheSkullMarkers) {
  const Eigen::VectorXd weights = stable_marker_weights();
  ASSERT_EQ(weights.size(), kMarkerCount);
  EXPECT_EQ(weights.sum(), 4.0);
  for (const char* name : {"FOREHEAD_L", "FOREHEAD_C", "FOREHEAD_R", "NOSE_BRIDGE"}) {
    EXPECT_EQ(weights[*marker_index(name)], 1.0) << name;
  }
}

TEST(WorldMarkers, RecoversPosesAndHeadFrameMarkersExactly) {
  const FaceMotion motion = deforming_motion(200, 1);
  const FaceMotion back = face_motion_from_world_markers(world_of(motion), 100.0, "w.c3d");
  expect_same_motion(back, motion, 1e-9);
}

// A subject whose skull markers sit elsewhere than on the template: the head frame found is the
// true one moved by one fixed rigid offset, the fit of the template to the subject's markers.
TEST(WorldMarkers, OtherSkullShapesOnlyOffsetTheHeadFrame) {
  Rng rng(2);
  FaceMotion motion = deforming_motion(50, 3);
  Eigen::Matrix3Xd subject =
      Eigen::Map<const Eigen::Matrix3Xd>(neutral_template().data(), 3, kMarkerCount);
  const Eigen::Matrix3Xd neutral = subject;
  for (int i = 0; i < kMarkerCount; ++i) {
    if (!marker_set()[i].stable) continue;
    subject.col(i) += Eigen::Vector3d(rng.normal(0, 0.4), rng.normal(0, 0.4), rng.normal(0, 0.4));
    for (Eigen::Index f = 0; f < motion.markers.rows(); ++f) {
      motion.markers.row(f).segment<3>(3 * i) = subject.col(i).transpose();
    }
  }
  const Eigen::Isometry3d offset = fit_rigid(neutral, subject, stable_marker_weights());
  ASSERT_GT(Eigen::AngleAxisd(offset.linear()).angle() * kDegrees, 0.5);  // a real offset

  const FaceMotion back = face_motion_from_world_markers(world_of(motion), 100.0, "s.c3d");
  for (std::size_t f = 0; f < motion.frames(); ++f) {
    const HeadPose& truth = motion.head[f];
    EXPECT_LT((back.head[f].rotation() - truth.rotation() * offset.linear()).norm(), 1e-9);
    EXPECT_LT((back.head[f].translation - truth.to_world(offset.translation())).norm(), 1e-9);
  }
}

LaughPlan demo_plan(std::uint64_t seed) {
  Rng rng(seed);
  return plan_laugh("demo", UtteranceKind::Full, rng);
}

// The demo generator keeps the skull markers on the template; without marker noise its motion
// comes back exactly.
TEST(WorldMarkers, RecoversDemoLaughWithoutNoiseExactly) {
  Rng rng(4);
  const FaceMotion motion = synthesize_laugh_face(demo_plan(5), rng, LaughFaceOptions{0.0});
  ASSERT_GT(motion.frames(), 100u);
  expect_same_motion(face_motion_from_world_markers(world_of(motion), 100.0, "d.bvh"), motion,
                     1e-9);
}

// With the demo's optical noise (sigma = 0.03 cm on every coordinate, skull markers included),
// the fit's error is that of least squares on the four skull markers: to first order the
// rotation error (head frame, radians) has covariance sigma^2 N^-1 with
// N = sum_i (|q_i|^2 I - q_i q_i^T) over the markers q_i about their centroid c, and the error
// of the head-frame origin sigma^2 (I / 4 + [c]x N^-1 [c]x^T). The measured mean squares must
// match those predictions: over 1000 frames or more the RMS errors' sampling error is under 1.5 %,
// while fitting markers that deform, or with the wrong weights, is off by far more.
TEST(WorldMarkers, DemoLaughNoiseGivesThePredictedPoseError) {
  const double sigma = LaughFaceOptions{}.marker_noise_cm;
  std::vector<HeadPose> truth, found;
  Eigen::MatrixXd marker_errors(0, 3 * kMarkerCount);
  for (std::uint64_t seed = 10; truth.size() < 1000; ++seed) {
    Rng rng(seed);
    const FaceMotion motion = synthesize_laugh_face(demo_plan(seed), rng);
    const FaceMotion back = face_motion_from_world_markers(world_of(motion), 100.0, "d.bvh");
    truth.insert(truth.end(), motion.head.begin(), motion.head.end());
    found.insert(found.end(), back.head.begin(), back.head.end());
    marker_errors.conservativeResize(marker_errors.rows() + motion.markers.rows(), Eigen::NoChange);
    marker_errors.bottomRows(motion.markers.rows()) = back.markers - motion.markers;
  }

  Eigen::Matrix3Xd stable(3, 0);
  const Eigen::VectorXd neutral = neutral_template();
  for (int i = 0; i < kMarkerCount; ++i) {
    if (!marker_set()[i].stable) continue;
    stable.conservativeResize(Eigen::NoChange, stable.cols() + 1);
    stable.col(stable.cols() - 1) = neutral.segment<3>(3 * i);
  }
  const Eigen::Vector3d c = stable.rowwise().mean();
  Eigen::Matrix3d n = Eigen::Matrix3d::Zero();
  for (Eigen::Index i = 0; i < stable.cols(); ++i) {
    const Eigen::Vector3d q = stable.col(i) - c;
    n += q.squaredNorm() * Eigen::Matrix3d::Identity() - q * q.transpose();
  }
  Eigen::Matrix3d cross;
  cross << 0, -c.z(), c.y(), c.z(), 0, -c.x(), -c.y(), c.x(), 0;
  const double predicted_rotation = sigma * std::sqrt(n.inverse().trace()) * kDegrees;
  const double predicted_translation =
      sigma * std::sqrt(3.0 / static_cast<double>(stable.cols()) +
                        (cross * n.inverse() * cross.transpose()).trace());

  double rotation_sum = 0, translation_sum = 0;
  for (std::size_t f = 0; f < truth.size(); ++f) {
    rotation_sum += std::pow(rotation_error_deg(found[f], truth[f]), 2);
    translation_sum += (found[f].translation - truth[f].translation).squaredNorm();
  }
  const double frames = static_cast<double>(truth.size());
  const double rotation_rms = std::sqrt(rotation_sum / frames);
  const double translation_rms = std::sqrt(translation_sum / frames);
  const double marker_rms =
      std::sqrt(marker_errors.squaredNorm() / (frames * kMarkerCount));  // per marker, 3-D
  std::printf(
      "%zu frames: head rotation error RMS %.4f deg (predicted %.4f), origin %.4f cm "
      "(predicted %.4f), head-frame markers %.4f cm RMS\n",
      truth.size(), rotation_rms, predicted_rotation, translation_rms, predicted_translation,
      marker_rms);
  EXPECT_NEAR(rotation_rms / predicted_rotation, 1.0, 0.1);
  EXPECT_NEAR(translation_rms / predicted_translation, 1.0, 0.1);
}

TEST(WorldMarkers, AllMarkersCanCarryWeight) {
  FaceMotion motion = deforming_motion(20, 6);
  for (Eigen::Index f = 0; f < motion.markers.rows(); ++f) {
    motion.markers.row(f) = neutral_template().transpose();  // a face that does not move
  }
  const FaceMotion back = face_motion_from_world_markers(world_of(motion), 50.0, "r.c3d",
                                                         Eigen::VectorXd::Ones(kMarkerCount));
  motion.frame_rate = 50.0;
  expect_same_motion(back, motion, 1e-9);
}

TEST(WorldMarkers, RejectsBadInputNamingFileAndFrame) {
  const FaceMotion motion = deforming_motion(20, 7);
  const Eigen::MatrixXd world = world_of(motion);
  const auto expect_error = [](const std::function<void()>& call, const std::string& message) {
    EXPECT_THAT(call, ThrowsMessage<Error>(HasSubstr(message)));
  };
  expect_error([&] { face_motion_from_world_markers(world.leftCols(98), 100, "a.c3d"); },
               "a.c3d: 98 marker coordinates per frame, 99 expected");
  expect_error([&] { face_motion_from_world_markers(world, 0.0, "b.c3d"); },
               "b.c3d: frame rate 0 Hz is not a finite positive number");
  expect_error(
      [&] { face_motion_from_world_markers(world, 100, "c.c3d", Eigen::VectorXd::Ones(32)); },
      "c.c3d: 32 marker weights given, one per marker (33) expected");
  Eigen::VectorXd two = Eigen::VectorXd::Zero(kMarkerCount);
  two[0] = two[1] = 1;
  expect_error([&] { face_motion_from_world_markers(world, 100, "d.c3d", two); },
               "d.c3d: marker weights: rigid fit: 2 weighted points");

  Eigen::MatrixXd broken = world;
  broken(3, 3 * *marker_index("CHIN_C") + 1) = std::numeric_limits<double>::quiet_NaN();
  expect_error([&] { face_motion_from_world_markers(broken, 100, "e.c3d"); },
               "e.c3d: frame 3: marker CHIN_C has a non-finite coordinate");

  Eigen::MatrixXd collinear = world;
  for (const char* name : {"FOREHEAD_L", "FOREHEAD_C", "FOREHEAD_R", "NOSE_BRIDGE"}) {
    const int i = *marker_index(name);
    collinear.row(12).segment<3>(3 * i) << 1.0 + i, 160.0 + 2 * i, -3.0 * i;
  }
  expect_error([&] { face_motion_from_world_markers(collinear, 100, "f.c3d"); },
               "f.c3d: frame 12: stable markers are collinear, so the head rotation is not "
               "determined");
}

}  // namespace
}  // namespace lasyn
