#include "rendering/avatar_animation.hpp"

#include "core/error.hpp"
#include "face/face_bvh.hpp"
#include "face/head_pose_features.hpp"
#include "formats/visual_model.hpp"
#include "render/avatar/scene_avatar.hpp"
#include "render/rig/motion_sampler.hpp"

namespace lasyn {
namespace {

Eigen::Matrix3Xd as_points(const Eigen::VectorXd& markers) {
  return Eigen::Map<const Eigen::Matrix3Xd>(markers.data(), 3, kMarkerCount);
}

}  // namespace

// The actor's neutral face (3 x 33) and the orientation the head is performed relative to,
// with the neutral file read once.
struct AvatarAnimation::ActorRest {
  Eigen::Matrix3Xd neutral;
  Eigen::Matrix3d orientation;

  ActorRest(const std::filesystem::path& file, const FaceMotion& motion) {
    if (file.extension() == ".json") {
      const VisualModel model = read_visual_model(file);
      if (model.dimensions() != 3 * kMarkerCount) {
        throw Error(file.string(), "the visual model does not hold the 33 markers");
      }
      neutral = as_points(model.neutral);
      orientation = model.head_reference;
      return;
    }
    if (file.empty()) {
      neutral = as_points(motion.markers.row(0).transpose());
    } else {
      neutral = as_points(read_face_motion(file).markers.row(0).transpose());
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

}  // namespace

std::shared_ptr<const RiggedAvatar> rig_scene_avatar(const SceneDescription& scene,
                                                     const std::string& scene_name) {
  AvatarMesh mesh = build_avatar(scene.avatar, scene_name);
  FaceRig rig(mesh);
  return std::make_shared<const RiggedAvatar>(RiggedAvatar{std::move(mesh), std::move(rig)});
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
      retargeting_(rest.neutral, marker_layout(avatar_->mesh)),
      blinks_(blinks, seconds) {}

void AvatarAnimation::positions(double t, std::vector<Eigen::Vector3f>& out) const {
  const FacePose pose = sample_motion(motion_, t);
  RigFrame frame;
  frame.marker_offsets = retargeting_.offsets(as_points(pose.markers));
  frame.blink_left = frame.blink_right = blinks_.closure(t);
  frame.head.translation = pose.head.translation - centre_;
  frame.head.rotation_deg = zxy_euler_degrees(orientation_.transpose() * pose.head.rotation());
  avatar_->rig.deform(frame, out);
}

}  // namespace lasyn
