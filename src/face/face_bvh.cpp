#include "face/face_bvh.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "face/marker_set.hpp"
#include "face/world_markers.hpp"
#include "formats/bvh_kinematics.hpp"

namespace lasyn {
namespace {

using C = BvhChannel;
constexpr double kDegrees = 180.0 / std::numbers::pi;

int axis_of(C channel) {
  switch (channel) {
    case C::Xposition:
    case C::Xrotation: return 0;
    case C::Yposition:
    case C::Yrotation: return 1;
    case C::Zposition:
    case C::Zrotation: return 2;
  }
  return 0;
}

bool is_rotation(C channel) {
  return channel == C::Xrotation || channel == C::Yrotation || channel == C::Zrotation;
}

bool has_all_positions(const BvhJoint& joint) {
  int mask = 0;
  for (C c : joint.channels) {
    if (!is_rotation(c)) mask |= 1 << axis_of(c);
  }
  return mask == 7;
}

// The head pose of one frame from the root's channels, whatever their order.
HeadPose root_pose(const BvhJoint& root, std::span<const double> frame, bool zxy_order) {
  HeadPose pose;
  pose.translation = root.offset;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  for (std::size_t k = 0; k < root.channels.size(); ++k) {
    const C c = root.channels[k];
    const double value = frame[root.first_channel + k];
    if (!is_rotation(c)) {
      pose.translation[axis_of(c)] = value;
    } else if (zxy_order) {
      pose.rotation_deg[axis_of(c)] = value;
    } else {
      rotation *=
          Eigen::AngleAxisd(value / kDegrees, Eigen::Vector3d::Unit(axis_of(c))).toRotationMatrix();
    }
  }
  if (!zxy_order) pose.rotation_deg = zxy_euler_degrees(rotation);
  return pose;
}

bool is_zxy(const BvhJoint& root) {
  std::vector<C> rotations;
  std::copy_if(root.channels.begin(), root.channels.end(), std::back_inserter(rotations),
               is_rotation);
  return rotations == std::vector<C>{C::Zrotation, C::Xrotation, C::Yrotation};
}

// The marker joints when `bvh` has the corpus layout (a 6-channel Head root and every other
// joint a child of it with 3 position channels: a marker), else none. In file order, or in
// marker_set() order when they are exactly the template's markers.
std::vector<const BvhJoint*> head_layout_markers(const Bvh& bvh) {
  const BvhJoint& root = bvh.joints.front();
  const std::size_t rotations =
      std::count_if(root.channels.begin(), root.channels.end(), is_rotation);
  if (root.name != kHeadJointName || !has_all_positions(root) || rotations != 3) return {};
  std::vector<const BvhJoint*> markers;
  for (std::size_t j = 1; j < bvh.joints.size(); ++j) {
    const BvhJoint& joint = bvh.joints[j];
    if (joint.parent != 0 || !has_all_positions(joint)) return {};
    markers.push_back(&joint);
  }
  std::vector<const BvhJoint*> in_template_order;
  for (const MarkerInfo& m : marker_set()) {
    const auto it = std::find_if(markers.begin(), markers.end(),
                                 [&](const BvhJoint* j) { return j->name == m.name; });
    if (it != markers.end()) in_template_order.push_back(*it);
  }
  return in_template_order.size() == markers.size() && markers.size() == kMarkerCount
             ? in_template_order
             : markers;
}

MarkerLayout layout_of(const std::vector<const BvhJoint*>& markers) {
  std::vector<std::string> names;
  Eigen::Matrix3Xd rest(3, static_cast<Eigen::Index>(markers.size()));
  for (std::size_t i = 0; i < markers.size(); ++i) {
    names.push_back(markers[i]->name);
    rest.col(static_cast<Eigen::Index>(i)) = markers[i]->offset;
  }
  return marker_layout(std::move(names), rest);
}

FaceMotion read_head_layout(const Bvh& bvh, const std::vector<const BvhJoint*>& markers,
                            const std::string& file) {
  const BvhJoint& root = bvh.joints.front();
  FaceMotion motion;
  motion.layout = layout_of(markers);
  for (std::size_t i = 0; i < markers.size(); ++i) {
    if (motion.layout.find(markers[i]->name) != static_cast<int>(i))
      throw Error(file, "marker joint \"" + markers[i]->name + "\" appears twice");
  }
  motion.frame_rate = 1.0 / bvh.frame_time;
  motion.head.reserve(bvh.frame_count);
  motion.markers.resize(static_cast<Eigen::Index>(bvh.frame_count), motion.layout.coordinates());
  const bool zxy = is_zxy(root);
  for (std::size_t f = 0; f < bvh.frame_count; ++f) {
    const std::span<const double> frame = bvh.frame(f);
    motion.head.push_back(root_pose(root, frame, zxy));
    for (std::size_t i = 0; i < markers.size(); ++i) {
      const BvhJoint& joint = *markers[i];
      for (std::size_t k = 0; k < joint.channels.size(); ++k) {
        if (is_rotation(joint.channels[k])) continue;
        motion.markers(static_cast<Eigen::Index>(f),
                       3 * static_cast<Eigen::Index>(i) + axis_of(joint.channels[k])) =
            frame[joint.first_channel + k];
      }
    }
  }
  return motion;
}

// Any other hierarchy that names the markers: their world trajectories by forward kinematics,
// then the head pose fitted to the stable ones.
FaceMotion read_world_markers(const Bvh& bvh, const std::string& file) {
  std::vector<int> joints;
  for (const MarkerInfo& m : marker_set()) {
    const std::optional<int> index = bvh.find_joint(m.name);
    if (!index) throw Error(file, "marker joint \"" + std::string(m.name) + "\" is missing");
    joints.push_back(*index);
  }
  Eigen::MatrixXd trajectories;
  try {
    trajectories = bvh_trajectories(bvh);
  } catch (const Error& e) {
    throw Error(file, e.what());
  }
  Eigen::MatrixXd world(trajectories.rows(), 3 * kMarkerCount);
  for (int i = 0; i < kMarkerCount; ++i) {
    world.middleCols<3>(3 * i) = trajectories.middleCols<3>(3 * joints[i]);
  }
  return face_motion_from_world_markers(world, 1.0 / bvh.frame_time, file);
}

}  // namespace

Eigen::Vector3d zxy_euler_degrees(const Eigen::Matrix3d& r) {
  // R = Rz(c) Rx(a) Ry(b) has R(2,1) = sin a, R(2,0) = -cos a sin b, R(2,2) = cos a cos b,
  // R(0,1) = -sin c cos a and R(1,1) = cos c cos a.
  const double a = std::asin(std::clamp(r(2, 1), -1.0, 1.0));
  const double b = std::atan2(-r(2, 0), r(2, 2));
  const double c = std::atan2(-r(0, 1), r(1, 1));
  return Eigen::Vector3d(a, b, c) * kDegrees;
}

Bvh face_motion_to_bvh(const FaceMotion& motion) {
  Bvh bvh;
  bvh.frame_time = 1.0 / motion.frame_rate;
  bvh.frame_count = motion.frames();
  BvhJoint root;
  root.name = std::string(kHeadJointName);
  root.channels = {C::Xposition, C::Yposition, C::Zposition,
                   C::Zrotation, C::Xrotation, C::Yrotation};
  if (!motion.head.empty()) root.offset = motion.head.front().translation;
  bvh.joints.push_back(root);
  std::size_t column = root.channels.size();
  const MarkerLayout& layout = motion.layout;
  for (int m = 0; m < layout.size(); ++m) {
    BvhJoint joint;
    joint.name = layout.names[static_cast<std::size_t>(m)];
    joint.parent = 0;
    joint.offset = layout.rest.col(m);
    joint.channels = {C::Xposition, C::Yposition, C::Zposition};
    joint.end_site = Eigen::Vector3d::Zero();
    joint.first_channel = column;
    column += 3;
    bvh.joints.push_back(joint);
  }
  bvh.motion.reserve(bvh.frame_count * column);
  for (std::size_t f = 0; f < motion.frames(); ++f) {
    const HeadPose& pose = motion.head[f];
    const Eigen::Vector3d& t = pose.translation;
    const Eigen::Vector3d& r = pose.rotation_deg;
    bvh.motion.insert(bvh.motion.end(), {t.x(), t.y(), t.z(), r.z(), r.x(), r.y()});
    for (Eigen::Index k = 0; k < layout.coordinates(); ++k)
      bvh.motion.push_back(motion.markers(static_cast<Eigen::Index>(f), k));
  }
  return bvh;
}

FaceMotion face_motion_from_bvh(const Bvh& bvh, const std::string& file) {
  if (bvh.joints.empty()) throw Error(file, "no joints");
  const std::vector<const BvhJoint*> markers = head_layout_markers(bvh);
  return markers.empty() ? read_world_markers(bvh, file) : read_head_layout(bvh, markers, file);
}

FaceMotion read_face_motion(const std::filesystem::path& path) {
  return face_motion_from_bvh(read_bvh(path), path.string());
}

void write_face_motion(const std::filesystem::path& path, const FaceMotion& motion) {
  write_bvh(path, face_motion_to_bvh(motion));
}

}  // namespace lasyn
