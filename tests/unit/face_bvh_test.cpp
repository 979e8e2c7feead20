#include "face/face_bvh.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "face/marker_set.hpp"
#include "formats/bvh_kinematics.hpp"

namespace lasyn {
namespace {

FaceMotion random_motion(std::size_t frames, std::uint64_t seed) {
  Rng rng(seed);
  FaceMotion motion;
  motion.markers.resize(static_cast<Eigen::Index>(frames), 3 * kMarkerCount);
  const Eigen::VectorXd neutral = neutral_template();
  for (std::size_t f = 0; f < frames; ++f) {
    HeadPose pose;
    pose.translation = Eigen::Vector3d(rng.normal(0, 2), 160 + rng.normal(0, 2), rng.normal(0, 2));
    pose.rotation_deg = Eigen::Vector3d(rng.normal(0, 15), rng.normal(0, 15), rng.normal(0, 15));
    motion.head.push_back(pose);
    for (int k = 0; k < 3 * kMarkerCount; ++k) {
      motion.markers(static_cast<Eigen::Index>(f), k) = neutral[k] + rng.normal(0, 0.5);
    }
  }
  return motion;
}

TEST(FaceBvh, RoundTripsThroughBvhTextExactly) {
  const FaceMotion motion = random_motion(25, 1);
  const std::string text = format_bvh(face_motion_to_bvh(motion));
  const FaceMotion back = face_motion_from_bvh(parse_bvh(text, "x.bvh"), "x.bvh");
  ASSERT_EQ(back.frames(), motion.frames());
  EXPECT_DOUBLE_EQ(back.frame_rate, 100.0);
  EXPECT_EQ(back.markers, motion.markers);
  for (std::size_t f = 0; f < motion.frames(); ++f) {
    EXPECT_EQ(back.head[f].translation, motion.head[f].translation);
    EXPECT_EQ(back.head[f].rotation_deg, motion.head[f].rotation_deg);
  }
}

TEST(FaceBvh, LayoutIsHeadRootWithOneChildPerMarker) {
  const Bvh bvh = face_motion_to_bvh(random_motion(2, 2));
  ASSERT_EQ(bvh.joints.size(), 1u + kMarkerCount);
  EXPECT_EQ(bvh.joints[0].name, "Head");
  EXPECT_EQ(bvh.channel_count(), 6u + 3u * kMarkerCount);  // 105, as in the paper's data
  for (int i = 0; i < kMarkerCount; ++i) {
    const BvhJoint& joint = bvh.joints[1 + i];
    EXPECT_EQ(joint.name, marker_set()[i].name);
    EXPECT_EQ(joint.parent, 0);
    EXPECT_EQ(joint.offset,
              Eigen::Vector3d(marker_set()[i].x, marker_set()[i].y, marker_set()[i].z));
  }
}

// Forward kinematics of the written BVH (the generic BVH code) must put every marker where the
// head pose puts it: world = R * head_point + t.
TEST(FaceBvh, ForwardKinematicsAgreesWithHeadPose) {
  const FaceMotion motion = random_motion(10, 3);
  const Bvh bvh = face_motion_to_bvh(motion);
  for (std::size_t f = 0; f < motion.frames(); ++f) {
    const Eigen::Matrix3Xd world = bvh_joint_positions(bvh, f);
    for (int i = 0; i < kMarkerCount; ++i) {
      const Eigen::Vector3d head_point =
          motion.markers.row(static_cast<Eigen::Index>(f)).segment<3>(3 * i);
      const Eigen::Vector3d expected = motion.head[f].to_world(head_point);
      EXPECT_LT((world.col(1 + i) - expected).norm(), 1e-9);
    }
  }
}

TEST(FaceBvh, HeadPoseRotationIsZxyAboutFixedAxes) {
  HeadPose pose;
  pose.rotation_deg = Eigen::Vector3d(0, 90, 0);  // yaw: +z (forward) turns to +x
  EXPECT_LT((pose.rotation() * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitX()).norm(), 1e-12);
  pose.rotation_deg = Eigen::Vector3d(90, 0, 0);  // pitch: +y (up) turns to +z
  EXPECT_LT((pose.rotation() * Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
  pose.rotation_deg = Eigen::Vector3d(0, 0, 90);  // roll: +x turns to +y
  EXPECT_LT((pose.rotation() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-12);
}

TEST(FaceBvh, ZxyEulerInvertsHeadPose) {
  Rng rng(4);
  for (int i = 0; i < 200; ++i) {
    HeadPose pose;
    pose.rotation_deg =
        Eigen::Vector3d(rng.uniform(-80, 80), rng.uniform(-170, 170), rng.uniform(-170, 170));
    const Eigen::Vector3d back = zxy_euler_degrees(pose.rotation());
    EXPECT_LT((back - pose.rotation_deg).norm(), 1e-9);
  }
}

// A root whose rotation channels come in another order is converted, not misread.
TEST(FaceBvh, ReadsOtherRootRotationOrders) {
  Bvh bvh = face_motion_to_bvh(random_motion(3, 5));
  BvhJoint& root = bvh.joints[0];
  root.channels = {BvhChannel::Xposition, BvhChannel::Yposition, BvhChannel::Zposition,
                   BvhChannel::Xrotation, BvhChannel::Yrotation, BvhChannel::Zrotation};
  const std::vector<Eigen::Isometry3d> expected = bvh_world_transforms(bvh, 1);
  const FaceMotion motion = face_motion_from_bvh(bvh, "xyz.bvh");
  EXPECT_LT((motion.head[1].rotation() - expected[0].rotation()).norm(), 1e-12);
  EXPECT_LT((motion.head[1].translation - expected[0].translation()).norm(), 1e-12);
}

TEST(FaceBvh, RejectsBvhWithoutTheLayout) {
  Bvh bvh = face_motion_to_bvh(random_motion(2, 6));
  Bvh missing = bvh;
  missing.joints[5].name = "SOMETHING_ELSE";
  EXPECT_THAT([&] { face_motion_from_bvh(missing, "m.bvh"); },
              testing::ThrowsMessage<Error>(
                  testing::HasSubstr("m.bvh: marker joint \"BROW_L_MID\" is missing")));
  Bvh rotations_only = bvh;
  rotations_only.joints[0].channels.resize(3);
  EXPECT_THAT([&] { face_motion_from_bvh(rotations_only, "r.bvh"); },
              testing::ThrowsMessage<Error>(
                  testing::HasSubstr("r.bvh: root joint \"Head\" must carry the head pose")));
}

}  // namespace
}  // namespace lasyn
