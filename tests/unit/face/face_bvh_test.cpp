#include "face/face_bvh.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <span>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "face/marker_layout.hpp"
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

// The skull markers exactly on the template (random_motion jitters every marker), so that the
// head pose fitted to world-space markers is the one they were placed with.
FaceMotion rigid_skull_motion(std::size_t frames, std::uint64_t seed) {
  FaceMotion motion = random_motion(frames, seed);
  const Eigen::VectorXd neutral = neutral_template();
  for (int k = 0; k < 3 * kMarkerCount; ++k) {
    if (marker_set()[k / 3].stable) motion.markers.col(k).setConstant(neutral[k]);
  }
  return motion;
}

Eigen::Vector3d world_marker(const FaceMotion& motion, std::size_t frame, int marker) {
  return motion.head[frame].to_world(
      motion.markers.row(static_cast<Eigen::Index>(frame)).segment<3>(3 * marker).transpose());
}

// Mocap of the markers alone: under a root `root_name` whose 6 channels hold `rig` (HeadPose
// conventions) if given, under a root without channels if not, or each marker its own ROOT when
// `root_name` is empty. The markers come in reverse marker_set() order, each with 3 position
// channels holding its position in its parent's frame.
Bvh marker_mocap(const FaceMotion& motion, const std::string& root_name,
                 const std::vector<HeadPose>& rig = {}) {
  Bvh bvh;
  bvh.frame_time = 1.0 / motion.frame_rate;
  bvh.frame_count = motion.frames();
  std::size_t column = 0;
  if (!root_name.empty()) {
    BvhJoint root;
    root.name = root_name;
    root.offset = Eigen::Vector3d(1, 2, 3);
    if (!rig.empty()) {
      root.channels = {BvhChannel::Xposition, BvhChannel::Yposition, BvhChannel::Zposition,
                       BvhChannel::Zrotation, BvhChannel::Xrotation, BvhChannel::Yrotation};
    }
    column = root.channels.size();
    bvh.joints.push_back(root);
  }
  for (int i = kMarkerCount - 1; i >= 0; --i) {
    BvhJoint joint;
    joint.name = std::string(marker_set()[i].name);
    joint.parent = root_name.empty() ? -1 : 0;
    joint.channels = {BvhChannel::Zposition, BvhChannel::Xposition, BvhChannel::Yposition};
    joint.first_channel = column;
    joint.end_site = Eigen::Vector3d(0, 0, 1);
    column += 3;
    bvh.joints.push_back(joint);
  }
  for (std::size_t f = 0; f < motion.frames(); ++f) {
    Eigen::Vector3d origin = root_name.empty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(1, 2, 3);
    Eigen::Matrix3d turn = Eigen::Matrix3d::Identity();
    if (!rig.empty()) {
      const Eigen::Vector3d& r = rig[f].rotation_deg;
      origin = rig[f].translation;
      turn = rig[f].rotation();
      bvh.motion.insert(bvh.motion.end(),
                        {origin.x(), origin.y(), origin.z(), r.z(), r.x(), r.y()});
    }
    for (int i = kMarkerCount - 1; i >= 0; --i) {
      const Eigen::Vector3d local = turn.transpose() * (world_marker(motion, f, i) - origin);
      bvh.motion.insert(bvh.motion.end(), {local.z(), local.x(), local.y()});
    }
  }
  return bvh;
}

void expect_same_motion(const FaceMotion& actual, const FaceMotion& expected) {
  ASSERT_EQ(actual.frames(), expected.frames());
  EXPECT_DOUBLE_EQ(actual.frame_rate, expected.frame_rate);
  for (std::size_t f = 0; f < expected.frames(); ++f) {
    EXPECT_LT((actual.head[f].translation - expected.head[f].translation).norm(), 1e-9);
    EXPECT_LT((actual.head[f].rotation_deg - expected.head[f].rotation_deg).norm(), 1e-9);
  }
  EXPECT_LT((actual.markers - expected.markers).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(FaceBvh, ReadsWorldSpaceMarkersUnderAChannelFreeRoot) {
  const FaceMotion motion = rigid_skull_motion(30, 7);
  const std::string text = format_bvh(marker_mocap(motion, "Markers"));
  expect_same_motion(face_motion_from_bvh(parse_bvh(text, "w.bvh"), "w.bvh"), motion);
}

TEST(FaceBvh, ReadsWorldSpaceMarkersThatAreEachARoot) {
  const FaceMotion motion = rigid_skull_motion(30, 8);
  const Bvh bvh = marker_mocap(motion, "");
  ASSERT_EQ(bvh.joints.size(), static_cast<std::size_t>(kMarkerCount));
  expect_same_motion(face_motion_from_bvh(bvh, "roots.bvh"), motion);
}

// Under a moving root that is not the head, forward kinematics still finds the markers' world
// positions, and the head pose comes from the skull markers, not from the root.
TEST(FaceBvh, ReadsMarkersUnderAMovingRootOfAnyName) {
  const FaceMotion motion = rigid_skull_motion(30, 9);
  const std::vector<HeadPose> rig = random_motion(30, 10).head;
  expect_same_motion(face_motion_from_bvh(marker_mocap(motion, "Rig", rig), "rig.bvh"), motion);
}

// Every marker where forward kinematics puts it: head.to_world(marker) is the joint's position.
void expect_markers_at_joints(const FaceMotion& motion, const Bvh& bvh) {
  ASSERT_EQ(motion.frames(), bvh.frame_count);
  for (std::size_t f = 0; f < bvh.frame_count; ++f) {
    const Eigen::Matrix3Xd joints = bvh_joint_positions(bvh, f);
    for (int i = 0; i < kMarkerCount; ++i) {
      const Eigen::Vector3d expected = joints.col(*bvh.find_joint(marker_set()[i].name));
      EXPECT_LT((world_marker(motion, f, i) - expected).norm(), 1e-9) << marker_set()[i].name;
    }
  }
}

// A Head root is read directly only with the whole layout; short of it (a root without position
// channels, a marker hanging from another marker) the file is world-space marker mocap.
TEST(FaceBvh, HeadRootsShortOfTheLayoutAreReadByForwardKinematics) {
  const Bvh bvh = face_motion_to_bvh(random_motion(4, 11));
  Bvh rotations_only = bvh;  // the root's position channels dropped
  rotations_only.joints[0].channels = {BvhChannel::Zrotation, BvhChannel::Xrotation,
                                       BvhChannel::Yrotation};
  for (int i = 1; i <= kMarkerCount; ++i) rotations_only.joints[i].first_channel -= 3;
  rotations_only.motion.clear();
  for (std::size_t f = 0; f < bvh.frame_count; ++f) {
    const std::span<const double> frame = bvh.frame(f);
    rotations_only.motion.insert(rotations_only.motion.end(), frame.begin() + 3, frame.end());
  }
  expect_markers_at_joints(face_motion_from_bvh(rotations_only, "r.bvh"), rotations_only);

  Bvh nested = bvh;
  nested.joints[5].parent = 4;
  expect_markers_at_joints(face_motion_from_bvh(nested, "n.bvh"), nested);
}

// The corpus layout with markers of any names (an imported corpus's own set) keeps them, in the
// file's order, with their offsets as rest positions; the template's names rest where the
// template puts them whatever the file says.
TEST(FaceBvh, ReadsTheCorpusLayoutWithAnyMarkerSet) {
  FaceMotion motion = random_motion(3, 6);
  Eigen::Matrix3Xd rest = Eigen::Matrix3Xd::Random(3, kMarkerCount);
  std::vector<std::string> names = template_layout().names;
  names[4] = "Face:Extra";
  std::swap(names[0], names[1]);
  motion.layout = marker_layout(names, rest);
  const FaceMotion back =
      face_motion_from_bvh(parse_bvh(format_bvh(face_motion_to_bvh(motion)), "o.bvh"), "o.bvh");
  EXPECT_EQ(back.layout.names, names);
  EXPECT_EQ(back.markers, motion.markers);
  EXPECT_TRUE(back.layout.rest.col(4).isApprox(rest.col(4), 1e-12));
  EXPECT_EQ(back.layout.rest.col(0), template_layout().rest.col(1));
  EXPECT_FALSE(back.layout.is_template());

  // The template's own markers in another order come back in marker_set() order.
  motion = random_motion(3, 7);
  Bvh shuffled = face_motion_to_bvh(motion);
  std::swap(shuffled.joints[1].name, shuffled.joints[2].name);
  const FaceMotion reordered = face_motion_from_bvh(shuffled, "s.bvh");
  EXPECT_TRUE(reordered.layout.is_template());
  EXPECT_EQ(reordered.markers.middleCols<3>(0), motion.markers.middleCols<3>(3));
  EXPECT_EQ(reordered.markers.middleCols<3>(3), motion.markers.middleCols<3>(0));

  Bvh twice = face_motion_to_bvh(random_motion(2, 8));
  twice.joints[2].name = twice.joints[1].name;
  EXPECT_THAT([&] { face_motion_from_bvh(twice, "t.bvh"); },
              testing::ThrowsMessage<Error>(
                  testing::HasSubstr("t.bvh: marker joint \"FOREHEAD_L\" appears twice")));
}

TEST(FaceBvh, MissingMarkersAreNamedFirstOneFirst) {
  // In file order CHIN_C comes first; the error names the first in marker_set() order.
  Bvh world = marker_mocap(rigid_skull_motion(2, 12), "Markers");
  for (BvhJoint& joint : world.joints) {
    if (joint.name == "BROW_L_MID" || joint.name == "CHIN_C") joint.name += "_GONE";
  }
  EXPECT_THAT([&] { face_motion_from_bvh(world, "w.bvh"); },
              testing::ThrowsMessage<Error>(
                  testing::HasSubstr("w.bvh: marker joint \"BROW_L_MID\" is missing")));
  Bvh body;
  body.joints.emplace_back().name = "Hips";
  EXPECT_THAT([&] { face_motion_from_bvh(body, "b.bvh"); },
              testing::ThrowsMessage<Error>(
                  testing::HasSubstr("b.bvh: marker joint \"FOREHEAD_L\" is missing")));
}

}  // namespace
}  // namespace lasyn
