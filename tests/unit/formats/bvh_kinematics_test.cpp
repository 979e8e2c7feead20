#include "formats/bvh_kinematics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace lasyn {
namespace {

constexpr double kTolerance = 1e-12;

Bvh parse(const std::string& text) { return parse_bvh(text, "kinematics.bvh"); }

void expect_near(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected) {
  EXPECT_LT((actual - expected).norm(), kTolerance)
      << "actual " << actual.transpose() << ", expected " << expected.transpose();
}

// A root translating and turning about Y, a child turning about X, a grandchild with an End Site.
// Frame 0, by hand (Ry(90): z -> x, x -> -z; Rx(90): y -> z, z -> -y):
//   the root's position channels (10, 0, 0) replace its OFFSET (100, 100, 100);
//   the child's offset (0, 0, 5) turned by Ry(90) is (5, 0, 0): child at (15, 0, 0);
//   the grandchild's (0, 2, 0) turned by Rx(90) is (0, 0, 2), by Ry(90) (2, 0, 0): (17, 0, 0);
//   the End Site's (0, 0, 1) turned by Rx(90) is (0, -1, 0), unchanged by Ry(90): (17, -1, 0).
// Frame 1 is the rest pose.
const char* const kChain =
    "HIERARCHY\n"
    "ROOT Root\n{\n OFFSET 100 100 100\n"
    " CHANNELS 6 Xposition Yposition Zposition Yrotation Xrotation Zrotation\n"
    " JOINT Child\n {\n  OFFSET 0 0 5\n  CHANNELS 3 Zrotation Xrotation Yrotation\n"
    "  JOINT Grandchild\n  {\n   OFFSET 0 2 0\n   CHANNELS 0\n"
    "   End Site\n   {\n    OFFSET 0 0 1\n   }\n  }\n }\n}\n"
    "MOTION\nFrames: 2\nFrame Time: 0.01\n"
    "10 0 0 90 0 0 0 90 0\n"
    "0 0 0 0 0 0 0 0 0\n";

TEST(BvhKinematics, ChainWithRightAngles) {
  const Bvh bvh = parse(kChain);
  const Eigen::Matrix3Xd joints = bvh_joint_positions(bvh, 0);
  ASSERT_EQ(joints.cols(), 3);
  expect_near(joints.col(0), {10, 0, 0});
  expect_near(joints.col(1), {15, 0, 0});
  expect_near(joints.col(2), {17, 0, 0});
  EXPECT_EQ(bvh_end_site_joints(bvh), std::vector<int>{2});
  const Eigen::Matrix3Xd sites = bvh_end_site_positions(bvh, 0);
  ASSERT_EQ(sites.cols(), 1);
  expect_near(sites.col(0), {17, -1, 0});

  const Eigen::Matrix3Xd rest = bvh_joint_positions(bvh, 1);
  expect_near(rest.col(0), {0, 0, 0});
  expect_near(rest.col(1), {0, 0, 5});
  expect_near(rest.col(2), {0, 2, 5});
  expect_near(bvh_end_site_positions(bvh, 1).col(0), {0, 2, 6});
}

TEST(BvhKinematics, WorldTransformsCarryOrientation) {
  const std::vector<Eigen::Isometry3d> world = bvh_world_transforms(parse(kChain), 0);
  ASSERT_EQ(world.size(), 3u);
  // Ry(90) * Rx(90) maps x -> -z, y -> x, z -> -y.
  const Eigen::Matrix3d& r = world[2].linear();
  expect_near(r * Eigen::Vector3d::UnitX(), {0, 0, -1});
  expect_near(r * Eigen::Vector3d::UnitY(), {1, 0, 0});
  expect_near(r * Eigen::Vector3d::UnitZ(), {0, -1, 0});
  expect_near(world[2].translation(), {17, 0, 0});
}

// One joint with the given channels and values, for checking a local transform alone.
BvhJoint joint_with(std::vector<BvhChannel> channels, Eigen::Vector3d offset = {0, 0, 0}) {
  BvhJoint joint;
  joint.name = "j";
  joint.offset = offset;
  joint.channels = std::move(channels);
  return joint;
}

using C = BvhChannel;

TEST(BvhKinematics, ElementalRotationsTurnCounterClockwise) {
  const std::vector<double> ninety = {90};
  expect_near(bvh_rotation(joint_with({C::Xrotation}), ninety) * Eigen::Vector3d::UnitY(),
              Eigen::Vector3d::UnitZ());
  expect_near(bvh_rotation(joint_with({C::Yrotation}), ninety) * Eigen::Vector3d::UnitZ(),
              Eigen::Vector3d::UnitX());
  expect_near(bvh_rotation(joint_with({C::Zrotation}), ninety) * Eigen::Vector3d::UnitX(),
              Eigen::Vector3d::UnitY());
  const std::vector<double> thirty = {-30};
  expect_near(bvh_rotation(joint_with({C::Zrotation}), thirty) * Eigen::Vector3d::UnitX(),
              {std::sqrt(3.0) / 2, -0.5, 0});
}

TEST(BvhKinematics, RotationsComposeInChannelOrder) {
  const std::vector<double> angles = {90, 90};
  // Rz * Rx: Rx(90) takes y to z, which Rz leaves alone.
  expect_near(
      bvh_rotation(joint_with({C::Zrotation, C::Xrotation}), angles) * Eigen::Vector3d::UnitY(),
      {0, 0, 1});
  // Rx * Rz: Rz(90) takes y to -x, which Rx leaves alone.
  expect_near(
      bvh_rotation(joint_with({C::Xrotation, C::Zrotation}), angles) * Eigen::Vector3d::UnitY(),
      {-1, 0, 0});
}

TEST(BvhKinematics, PositionChannelsReplaceOnlyTheirOffsetComponent) {
  // "Yrotation Xposition Zrotation": x comes from the channel, y and z from the OFFSET; the
  // rotation is Ry(90) * Rz(90), which takes the child's (1, 0, 0) to (0, 1, 0).
  const Bvh bvh = parse(
      "HIERARCHY\nROOT A\n{\n OFFSET 1 2 3\n CHANNELS 3 Yrotation Xposition Zrotation\n"
      " JOINT B\n {\n  OFFSET 1 0 0\n }\n}\n"
      "ROOT D\n{\n OFFSET 5 5 5\n CHANNELS 1 Zposition\n End Site\n {\n  OFFSET 0 0 1\n }\n}\n"
      "MOTION\nFrames: 1\nFrame Time: 0.04\n90 7 90 9\n");
  const Eigen::Matrix3Xd joints = bvh_joint_positions(bvh, 0);
  expect_near(joints.col(0), {7, 2, 3});
  expect_near(joints.col(1), {7, 3, 3});
  // A second root is independent of the first.
  expect_near(joints.col(2), {5, 5, 9});
  expect_near(bvh_end_site_positions(bvh, 0).col(0), {5, 5, 10});
}

// Elemental rotation matrices written out, independently of the Eigen angle-axis code.
Eigen::Matrix3d explicit_rotation(BvhChannel axis, double degrees) {
  const double c = std::cos(degrees * std::numbers::pi / 180);
  const double s = std::sin(degrees * std::numbers::pi / 180);
  Eigen::Matrix3d m;
  if (axis == C::Xrotation) {
    m << 1, 0, 0, 0, c, -s, 0, s, c;
  } else if (axis == C::Yrotation) {
    m << c, 0, s, 0, 1, 0, -s, 0, c;
  } else {
    m << c, -s, 0, s, c, 0, 0, 0, 1;
  }
  return m;
}

TEST(BvhKinematics, EveryRotationOrderMatchesExplicitMatrices) {
  Rng rng(7);
  std::vector<BvhChannel> order = {C::Xrotation, C::Yrotation, C::Zrotation};
  std::sort(order.begin(), order.end());
  do {
    for (int trial = 0; trial < 20; ++trial) {
      const std::vector<double> angles = {rng.uniform(-180, 180), rng.uniform(-180, 180),
                                          rng.uniform(-180, 180)};
      const Eigen::Matrix3d expected = explicit_rotation(order[0], angles[0]) *
                                       explicit_rotation(order[1], angles[1]) *
                                       explicit_rotation(order[2], angles[2]);
      EXPECT_LT((bvh_rotation(joint_with(order), angles) - expected).norm(), kTolerance);
    }
  } while (std::next_permutation(order.begin(), order.end()));
}

TEST(BvhKinematics, TrajectoriesMatchFrameByFramePositions) {
  const Bvh bvh = parse(kChain);
  const Eigen::MatrixXd joints_only = bvh_trajectories(bvh);
  ASSERT_EQ(joints_only.rows(), 2);
  ASSERT_EQ(joints_only.cols(), 9);
  const Eigen::MatrixXd with_sites = bvh_trajectories(bvh, BvhPoints::joints_and_end_sites);
  ASSERT_EQ(with_sites.rows(), 2);
  ASSERT_EQ(with_sites.cols(), 12);
  for (std::size_t f = 0; f < 2; ++f) {
    const auto row = static_cast<Eigen::Index>(f);
    const Eigen::Matrix3Xd joints = bvh_joint_positions(bvh, f);
    for (Eigen::Index j = 0; j < 3; ++j) {
      expect_near(joints_only.block<1, 3>(row, 3 * j).transpose(), joints.col(j));
      expect_near(with_sites.block<1, 3>(row, 3 * j).transpose(), joints.col(j));
    }
    expect_near(with_sites.block<1, 3>(row, 9).transpose(), bvh_end_site_positions(bvh, f).col(0));
  }
  expect_near(joints_only.block<1, 3>(0, 6).transpose(), {17, 0, 0});
}

TEST(BvhKinematics, NoFramesGiveAnEmptyTrajectory) {
  Bvh bvh = parse(kChain);
  bvh.frame_count = 0;
  bvh.motion.clear();
  const Eigen::MatrixXd trajectories = bvh_trajectories(bvh, BvhPoints::joints_and_end_sites);
  EXPECT_EQ(trajectories.rows(), 0);
  EXPECT_EQ(trajectories.cols(), 12);
}

TEST(BvhKinematics, RejectsMissingFramesAndChannels) {
  Bvh bvh = parse(kChain);
  EXPECT_THROW(bvh_joint_positions(bvh, 2), Error);
  bvh.joints[1].first_channel = 7;  // its 3 channels would run past the 9 values of a frame
  EXPECT_THROW(bvh_trajectories(bvh), Error);
  bvh = parse(kChain);
  bvh.joints[1].parent = 2;
  EXPECT_THROW(bvh_world_transforms(bvh, 0), Error);
}

}  // namespace
}  // namespace lasyn
