#include "rendering/avatar_animation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "face/face_bvh.hpp"
#include "face/head_pose_features.hpp"
#include "formats/visual_model.hpp"
#include "render/avatar/scene_avatar.hpp"
#include "render/rig/motion_sampler.hpp"

namespace lasyn {
namespace {

Eigen::Matrix3Xd as_points(const Eigen::VectorXd& markers) {
  return Eigen::Map<const Eigen::Matrix3Xd>(markers.data(), 3, markers.size() / 3);
}

void check_markers(const std::vector<std::string>& neutral, const FaceMotion& motion,
                   const std::filesystem::path& file) {
  if (neutral != motion.layout.names)
    throw Error(file.string(), fmt::format("its {} markers are not the motion's {}", neutral.size(),
                                           motion.layout.size()));
}

}  // namespace

// The actor's neutral face (3 x the motion's markers) and the orientation the head is performed
// relative to, with the neutral file read once.
struct AvatarAnimation::ActorRest {
  Eigen::Matrix3Xd neutral;
  Eigen::Matrix3d orientation;

  ActorRest(const std::filesystem::path& file, const FaceMotion& motion) {
    if (file.extension() == ".json") {
      const VisualModel model = read_visual_model(file);
      check_markers(model.markers, motion, file);
      neutral = as_points(model.neutral);
      orientation = model.head_reference;
      return;
    }
    if (file.empty()) {
      neutral = as_points(motion.markers.row(0).transpose());
    } else {
      const FaceMotion first = read_face_motion(file);
      check_markers(first.layout.names, motion, file);
      neutral = as_points(first.markers.row(0).transpose());
    }
    orientation = mean_rotation(motion.head);
  }
};

namespace {

Eigen::Vector3d mean_translation(const FaceMotion& motion) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const HeadPose& pose : motion.head) sum += pose.translation;
  return sum / static_cast<double>(motion.frames());
}

Eigen::Matrix3Xd marker_layout(const AvatarMesh& avatar) {
  Eigen::Matrix3Xd layout(3, kMarkerCount);
  for (int m = 0; m < kMarkerCount; ++m) layout.col(m) = avatar.marker_position(m).cast<double>();
  return layout;
}

// The weights at t of rows sampled at `rate`: linear between neighbours and clamped at
// the ends, as sample_motion takes the markers.
Eigen::VectorXd interpolate(const std::vector<Eigen::VectorXd>& rows, double rate, double t) {
  const double position = std::clamp(t * rate, 0.0, static_cast<double>(rows.size() - 1));
  const auto i = static_cast<std::size_t>(std::floor(position));
  const double w = position - static_cast<double>(i);
  if (i + 1 >= rows.size() || w < 1e-9) return rows[i];
  return (1 - w) * rows[i] + w * rows[i + 1];
}

}  // namespace

std::shared_ptr<const RiggedAvatar> rig_scene_avatar(const SceneDescription& scene,
                                                     const std::string& scene_name) {
  AvatarMesh mesh = build_avatar(scene.avatar, scene_name);
  FaceRig rig(mesh);
  const bool shapes = scene.rig.kind == SceneRig::Kind::Shapes ||
                      (scene.rig.kind == SceneRig::Kind::Auto && !mesh.expressions.empty());
  if (shapes && mesh.expressions.empty()) {
    throw Error(scene_name, "/rig/kind: \"shapes\", but the head has no expression shapes");
  }
  std::unique_ptr<const ExpressionSolve> solve;
  try {
    if (shapes)
      solve = std::make_unique<const ExpressionSolve>(mesh, rig.expressions(),
                                                      rig.skin_weights().kernel_inverse, scene.rig);
  } catch (const Error& e) {
    throw Error(scene_name, std::string("/rig: ") + e.what());
  }
  return std::make_shared<const RiggedAvatar>(
      RiggedAvatar{std::move(mesh), std::move(rig), std::move(solve)});
}

AvatarAnimation::AvatarAnimation(std::shared_ptr<const RiggedAvatar> avatar,
                                 const SceneBlinks& blinks, FaceMotion motion,
                                 const std::filesystem::path& neutral, double seconds)
    : AvatarAnimation(std::move(avatar), blinks, ActorRest(neutral, motion), std::move(motion),
                      seconds) {}

AvatarAnimation::AvatarAnimation(std::shared_ptr<const RiggedAvatar> avatar,
                                 const SceneBlinks& blinks, const ActorRest& rest,
                                 FaceMotion&& motion, double seconds)
    : avatar_(std::move(avatar)),
      motion_(std::move(motion)),
      orientation_(rest.orientation),
      centre_(mean_translation(motion_)),
      binding_(motion_.layout, rest.neutral, marker_layout(avatar_->mesh)),
      blinks_(blinks, seconds) {
  if (!avatar_->solve) return;
  std::vector<Eigen::Matrix3Xd> targets;
  for (std::size_t i = 0; i < motion_.frames(); ++i) {
    RigFrame frame;
    frame.marker_offsets =
        binding_.offsets(as_points(motion_.markers.row(static_cast<Eigen::Index>(i)).transpose()));
    frame.blink_left = frame.blink_right =
        blinks_.closure(static_cast<double>(i) / motion_.frame_rate);
    targets.push_back(avatar_->rig.offsets_without_lids(frame));
  }
  weights_ = avatar_->solve->solve_sequence(targets);
}

Eigen::VectorXd AvatarAnimation::expression_weights(double t) const {
  if (weights_.empty()) return {};
  return interpolate(weights_, motion_.frame_rate, t);
}

RigFrame AvatarAnimation::rig_frame(double t) const {
  const FacePose pose = sample_motion(motion_, t);
  RigFrame frame;
  frame.marker_offsets = binding_.offsets(as_points(pose.markers));
  frame.blink_left = frame.blink_right = blinks_.closure(t);
  frame.head.translation = pose.head.translation - centre_;
  frame.head.rotation_deg = zxy_euler_degrees(orientation_.transpose() * pose.head.rotation());
  frame.expression_weights = expression_weights(t);
  return frame;
}

void AvatarAnimation::positions(double t, std::vector<Eigen::Vector3f>& out) const {
  avatar_->rig.deform(rig_frame(t), out);
}

}  // namespace lasyn
