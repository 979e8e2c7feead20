#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <span>
#include <vector>

#include "formats/bvh.hpp"

namespace lasyn {

// Forward kinematics of a Bvh: where its joints and End Sites are in the world at a frame.
//
// Conventions, those of assimp's BVH importer (the integration test bvh_assimp_test checks them
// frame by frame on the CMU files that Debian's assimp-testmodels ships):
// - A joint's local transform is translation * rotation, and world = parent_world * local (the
//   world of a ROOT is its local transform).
// - The translation is the joint's OFFSET, except that the values of its position channels
//   replace the corresponding OFFSET components. assimp only reads position channels of joints
//   with exactly 6 channels, where all three are replaced; for other joints with position
//   channels (rare: 3-channel translating joints, say) lasyn still applies them, assimp does not.
// - The rotation is the product of the elemental rotations in the order the channels are
//   listed: "Zrotation Xrotation Yrotation" gives Rz * Rx * Ry. Angles are in degrees, and an
//   elemental rotation turns counter-clockwise about its axis in a right-handed frame (column
//   vectors: world_point = R * local_point).
// - An End Site sits at its joint's world transform applied to the End Site OFFSET.
// Positions are in the units of the file's offsets.

// Rotation of `joint` given the channel values of one frame (a row of Bvh::motion).
Eigen::Matrix3d bvh_rotation(const BvhJoint& joint, std::span<const double> frame);
// Translation of `joint` relative to its parent at that frame.
Eigen::Vector3d bvh_translation(const BvhJoint& joint, std::span<const double> frame);
Eigen::Isometry3d bvh_local_transform(const BvhJoint& joint, std::span<const double> frame);

// World transform of every joint at frame `index`, in Bvh::joints order. Throws Error when the
// frame does not exist.
std::vector<Eigen::Isometry3d> bvh_world_transforms(const Bvh& bvh, std::size_t index);

// World positions at frame `index`: column j is joint j.
Eigen::Matrix3Xd bvh_joint_positions(const Bvh& bvh, std::size_t index);
// The joints that have an End Site, ascending; they order End Site results below.
std::vector<int> bvh_end_site_joints(const Bvh& bvh);
// World positions of the End Sites at frame `index`: column k belongs to bvh_end_site_joints()[k].
Eigen::Matrix3Xd bvh_end_site_positions(const Bvh& bvh, std::size_t index);

// Which points bvh_trajectories reports.
enum class BvhPoints { joints, joints_and_end_sites };

// All frames at once: a frames x (3 * points) matrix whose row f holds x, y, z of each point at
// frame f; the points are the joints in Bvh::joints order, followed, when asked, by the End Sites
// in bvh_end_site_joints() order.
Eigen::MatrixXd bvh_trajectories(const Bvh& bvh, BvhPoints points = BvhPoints::joints);

}  // namespace lasyn
