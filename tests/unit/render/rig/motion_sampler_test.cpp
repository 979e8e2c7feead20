#include "render/rig/motion_sampler.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "face/face_bvh.hpp"

namespace lasyn {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

HeadPose pose_of(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation) {
  HeadPose pose;
  pose.translation = translation;
  pose.rotation_deg = zxy_euler_degrees(rotation);
  return pose;
}

FaceMotion random_motion(int frames) {
  Rng rng(7);
  FaceMotion motion;
  motion.markers.resize(frames, 99);
  for (int i = 0; i < frames; ++i) {
    for (int j = 0; j < 99; ++j) motion.markers(i, j) = rng.uniform(-5, 5);
    HeadPose pose;
    pose.translation = Eigen::Vector3d(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3));
    pose.rotation_deg =
        Eigen::Vector3d(rng.uniform(-20, 20), rng.uniform(-30, 30), rng.uniform(-10, 10));
    motion.head.push_back(pose);
  }
  return motion;
}

double rotation_error(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

TEST(MotionSampler, ExactAtEveryCaptureFrame) {
  const FaceMotion motion = random_motion(40);
  for (int i = 0; i < 40; ++i) {
    const FacePose pose = sample_motion(motion, i / 100.0);
    ASSERT_EQ(pose.markers, motion.markers.row(i).transpose()) << "frame " << i;
    ASSERT_EQ(pose.head.translation, motion.head[i].translation) << "frame " << i;
    ASSERT_EQ(pose.head.rotation_deg, motion.head[i].rotation_deg) << "frame " << i;
  }
}

TEST(MotionSampler, VideoFramesAt25FpsAreEveryFourthCaptureFrame) {
  const FaceMotion motion = random_motion(101);
  const std::vector<FacePose> poses = sample_motion_at_frames(motion, 25.0, 26);
  ASSERT_EQ(poses.size(), 26u);
  for (int k = 0; k < 26; ++k) {
    EXPECT_EQ(poses[k].markers, motion.markers.row(4 * k).transpose()) << "video frame " << k;
    EXPECT_EQ(poses[k].head.rotation_deg, motion.head[4 * k].rotation_deg) << "video frame " << k;
  }
}

TEST(MotionSampler, MidpointIsTheMeanOfMarkersAndTranslation) {
  const FaceMotion motion = random_motion(10);
  // 30 fps puts frame 1 at 3.333... capture frames: a third of the way from 3 to 4.
  const FacePose third = sample_motion_at_frames(motion, 30.0, 2)[1];
  EXPECT_LT((third.markers - (2 * motion.markers.row(3) + motion.markers.row(4)).transpose() / 3)
                .cwiseAbs()
                .maxCoeff(),
            1e-12);
  const FacePose mid = sample_motion(motion, 0.055);
  EXPECT_LT((mid.markers - (motion.markers.row(5) + motion.markers.row(6)).transpose() / 2)
                .cwiseAbs()
                .maxCoeff(),
            1e-12);
  EXPECT_LT(
      (mid.head.translation - (motion.head[5].translation + motion.head[6].translation) / 2).norm(),
      1e-12);
  EXPECT_NEAR(mid.markers(17), (motion.markers(5, 17) + motion.markers(6, 17)) / 2, 1e-12);
}

TEST(MotionSampler, RotationFollowsTheGreatCircleBetweenFrames) {
  // Frame 1 is frame 0 turned a further 90 degrees about the frame's own x axis, both tilted
  // 30 degrees about z and 20 about an oblique axis: slerp at w turns 90 w degrees about that
  // same local axis, a rotation written down by hand below. Per-angle Euler interpolation
  // would not give it.
  const Eigen::Matrix3d base = (Eigen::AngleAxisd(30 * kDeg, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(20 * kDeg, Eigen::Vector3d(1, 2, 3).normalized()))
                                   .toRotationMatrix();
  const auto turned = [&](double degrees) -> Eigen::Matrix3d {
    return base * Eigen::AngleAxisd(degrees * kDeg, Eigen::Vector3d::UnitX()).toRotationMatrix();
  };
  FaceMotion motion;
  motion.markers = Eigen::MatrixXd::Zero(2, 99);
  motion.head = {pose_of(turned(0), Eigen::Vector3d::Zero()),
                 pose_of(turned(90), Eigen::Vector3d(4, 0, -2))};
  for (const double w : {0.25, 1.0 / 3, 0.5, 0.9}) {
    const FacePose pose = sample_motion(motion, w / 100);
    EXPECT_LT(rotation_error(pose.head.rotation(), turned(90 * w)), 1e-12) << "w = " << w;
    EXPECT_LT((pose.head.translation - w * Eigen::Vector3d(4, 0, -2)).norm(), 1e-12);
  }
  // The Euler angles of the halfway pose, against an independent decomposition.
  const Eigen::Vector3d halfway = sample_motion(motion, 0.005).head.rotation_deg;
  HeadPose expected;
  expected.rotation_deg = halfway;
  EXPECT_LT(rotation_error(expected.rotation(), turned(45)), 1e-12);
}

TEST(MotionSampler, RotationTakesTheShortArcAcrossTheEulerSeam) {
  // Yaw 170 then -170: 20 degrees apart through 180, not 340 through 0.
  FaceMotion motion;
  motion.markers = Eigen::MatrixXd::Zero(2, 99);
  motion.head.resize(2);
  motion.head[0].rotation_deg = Eigen::Vector3d(0, 170, 0);
  motion.head[1].rotation_deg = Eigen::Vector3d(0, -170, 0);
  const FacePose mid = sample_motion(motion, 0.005);
  const Eigen::Matrix3d yaw180 =
      Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_LT(rotation_error(mid.head.rotation(), yaw180), 1e-12);
  const FacePose quarter = sample_motion(motion, 0.0025);
  EXPECT_LT(
      rotation_error(quarter.head.rotation(),
                     Eigen::AngleAxisd(175 * kDeg, Eigen::Vector3d::UnitY()).toRotationMatrix()),
      1e-12);
}

TEST(MotionSampler, ClampsBeforeTheFirstAndAfterTheLastFrame) {
  const FaceMotion motion = random_motion(12);
  EXPECT_EQ(sample_motion(motion, -0.5).markers, motion.markers.row(0).transpose());
  EXPECT_EQ(sample_motion(motion, 0.115).markers, motion.markers.row(11).transpose());
  EXPECT_EQ(sample_motion(motion, 30.0).head.rotation_deg, motion.head[11].rotation_deg);
  // 25 fps for a second asks for 0.96 s, far past the 0.11 s of capture: all the last frame.
  const std::vector<FacePose> poses = sample_motion_at_frames(motion, 25.0, 25);
  EXPECT_EQ(poses.back().markers, motion.markers.row(11).transpose());
  EXPECT_EQ(poses[3].head.translation, motion.head[11].translation);
}

TEST(MotionSampler, OneFrameMotionIsConstant) {
  const FaceMotion motion = random_motion(1);
  EXPECT_EQ(sample_motion(motion, 0.37).markers, motion.markers.row(0).transpose());
}

TEST(MotionSampler, RejectsBadMotionAndTimes) {
  using ::testing::HasSubstr;
  using ::testing::ThrowsMessage;
  FaceMotion empty;
  EXPECT_THAT([&] { sample_motion(empty, 0); }, ThrowsMessage<Error>(HasSubstr("no frames")));
  FaceMotion narrow = random_motion(3);
  narrow.markers.conservativeResize(3, 98);
  EXPECT_THAT([&] { sample_motion(narrow, 0); }, ThrowsMessage<Error>(HasSubstr("3 x 98")));
  const FaceMotion motion = random_motion(3);
  EXPECT_THAT([&] { sample_motion(motion, std::nan("")); },
              ThrowsMessage<Error>(HasSubstr("not finite")));
  EXPECT_THAT([&] { sample_motion_at_frames(motion, 0.0, 3); },
              ThrowsMessage<Error>(HasSubstr("video frame rate")));
  EXPECT_THAT([&] { sample_motion_at_frames(motion, 25.0, -1); },
              ThrowsMessage<Error>(HasSubstr("negative frame count")));
  FaceMotion still = random_motion(3);
  still.frame_rate = 0;
  EXPECT_THAT([&] { sample_motion(still, 0); }, ThrowsMessage<Error>(HasSubstr("frame rate")));
}

}  // namespace
}  // namespace lasyn
