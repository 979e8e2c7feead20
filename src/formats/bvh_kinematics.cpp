#include "formats/bvh_kinematics.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <string>

#include "core/error.hpp"

namespace lasyn {
namespace {

// The values of `joint` in `frame`, checked so that a hand-built Bvh cannot read out of bounds.
std::span<const double> joint_values(const BvhJoint& joint, std::span<const double> frame) {
  if (joint.first_channel > frame.size() ||
      joint.channels.size() > frame.size() - joint.first_channel) {
    throw Error(fmt::format("BVH joint '{}': its channels lie beyond the {} values of the frame",
                            joint.name, frame.size()));
  }
  return frame.subspan(joint.first_channel, joint.channels.size());
}

// rotation = rotation * R_axis(degrees), computed on the only two columns that R_axis mixes (y and
// z for the x axis) instead of as a full matrix product.
void turn(Eigen::Matrix3d& rotation, int axis, double degrees) {
  const double radians = degrees * (std::numbers::pi / 180.0);
  const double c = std::cos(radians);
  const double s = std::sin(radians);
  const int i = (axis + 1) % 3;
  const int j = (axis + 2) % 3;
  const Eigen::Vector3d column_i = rotation.col(i);
  rotation.col(i) = c * column_i + s * rotation.col(j);
  rotation.col(j) = c * rotation.col(j) - s * column_i;
}

bool is_rotation(BvhChannel channel) {
  return channel == BvhChannel::Xrotation || channel == BvhChannel::Yrotation ||
         channel == BvhChannel::Zrotation;
}

// Fills `world` with the world transform of every joint; reusing the vector across frames keeps
// bvh_trajectories free of per-frame allocation.
void world_transforms(const Bvh& bvh, std::span<const double> frame,
                      std::vector<Eigen::Isometry3d>& world) {
  world.resize(bvh.joints.size());
  for (std::size_t j = 0; j < bvh.joints.size(); ++j) {
    const BvhJoint& joint = bvh.joints[j];
    const Eigen::Isometry3d local = bvh_local_transform(joint, frame);
    if (joint.parent < 0) {
      world[j] = local;
    } else if (static_cast<std::size_t>(joint.parent) < j) {
      world[j] = world[static_cast<std::size_t>(joint.parent)] * local;
    } else {
      throw Error("BVH joint '" + joint.name + "' comes before its parent");
    }
  }
}

}  // namespace

Eigen::Matrix3d bvh_rotation(const BvhJoint& joint, std::span<const double> frame) {
  const std::span<const double> values = joint_values(joint, frame);
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  for (std::size_t k = 0; k < values.size(); ++k) {
    const BvhChannel channel = joint.channels[k];
    if (is_rotation(channel)) {
      turn(rotation, static_cast<int>(channel) - static_cast<int>(BvhChannel::Xrotation),
           values[k]);
    }
  }
  return rotation;
}

Eigen::Vector3d bvh_translation(const BvhJoint& joint, std::span<const double> frame) {
  const std::span<const double> values = joint_values(joint, frame);
  Eigen::Vector3d translation = joint.offset;
  for (std::size_t k = 0; k < values.size(); ++k) {
    const BvhChannel channel = joint.channels[k];
    // Xposition, Yposition, Zposition are channels 0, 1, 2.
    if (!is_rotation(channel)) translation[static_cast<int>(channel)] = values[k];
  }
  return translation;
}

Eigen::Isometry3d bvh_local_transform(const BvhJoint& joint, std::span<const double> frame) {
  Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
  local.linear() = bvh_rotation(joint, frame);
  local.translation() = bvh_translation(joint, frame);
  return local;
}

std::vector<Eigen::Isometry3d> bvh_world_transforms(const Bvh& bvh, std::size_t index) {
  std::vector<Eigen::Isometry3d> world;
  world_transforms(bvh, bvh.frame(index), world);
  return world;
}

Eigen::Matrix3Xd bvh_joint_positions(const Bvh& bvh, std::size_t index) {
  const std::vector<Eigen::Isometry3d> world = bvh_world_transforms(bvh, index);
  Eigen::Matrix3Xd positions(3, static_cast<Eigen::Index>(world.size()));
  for (std::size_t j = 0; j < world.size(); ++j) {
    positions.col(static_cast<Eigen::Index>(j)) = world[j].translation();
  }
  return positions;
}

std::vector<int> bvh_end_site_joints(const Bvh& bvh) {
  std::vector<int> joints;
  for (std::size_t j = 0; j < bvh.joints.size(); ++j) {
    if (bvh.joints[j].end_site) joints.push_back(static_cast<int>(j));
  }
  return joints;
}

Eigen::Matrix3Xd bvh_end_site_positions(const Bvh& bvh, std::size_t index) {
  const std::vector<Eigen::Isometry3d> world = bvh_world_transforms(bvh, index);
  const std::vector<int> sites = bvh_end_site_joints(bvh);
  Eigen::Matrix3Xd positions(3, static_cast<Eigen::Index>(sites.size()));
  for (std::size_t k = 0; k < sites.size(); ++k) {
    const auto j = static_cast<std::size_t>(sites[k]);
    positions.col(static_cast<Eigen::Index>(k)) = world[j] * *bvh.joints[j].end_site;
  }
  return positions;
}

Eigen::MatrixXd bvh_trajectories(const Bvh& bvh, BvhPoints points) {
  const std::vector<int> sites =
      points == BvhPoints::joints_and_end_sites ? bvh_end_site_joints(bvh) : std::vector<int>();
  const std::size_t joints = bvh.joints.size();
  Eigen::MatrixXd result(static_cast<Eigen::Index>(bvh.frame_count),
                         static_cast<Eigen::Index>(3 * (joints + sites.size())));
  std::vector<Eigen::Isometry3d> world;
  for (std::size_t f = 0; f < bvh.frame_count; ++f) {
    world_transforms(bvh, bvh.frame(f), world);
    const auto row = static_cast<Eigen::Index>(f);
    for (std::size_t j = 0; j < joints; ++j) {
      result.block<1, 3>(row, static_cast<Eigen::Index>(3 * j)) =
          world[j].translation().transpose();
    }
    for (std::size_t k = 0; k < sites.size(); ++k) {
      const auto j = static_cast<std::size_t>(sites[k]);
      result.block<1, 3>(row, static_cast<Eigen::Index>(3 * (joints + k))) =
          (world[j] * *bvh.joints[j].end_site).transpose();
    }
  }
  return result;
}

}  // namespace lasyn
