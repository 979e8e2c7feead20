#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "face/face_motion.hpp"
#include "formats/scene_file.hpp"
#include "render/avatar/avatar_mesh.hpp"
#include "render/rig/blink_model.hpp"
#include "render/rig/expression_solve.hpp"
#include "render/rig/face_rig.hpp"
#include "rendering/marker_binding.hpp"

namespace lasyn {

// A facial motion performed by a scene's avatar: the vertex positions at any time t.
//
// The motion is sampled at t (markers interpolated between the 100 Hz frames, head rotation
// slerped), the markers' displacements from the actor's neutral face are carried onto the
// avatar's marker layout (marker_binding.hpp: retargeted, and bound where the motion's markers
// are not the template's), and the rig deforms the mesh, with blinks from the scene's blink model.
//
// The actor's neutral face is `neutral`: a visual model (WORK/visual/model.json, whose neutral
// face and mean head orientation the synthesized motions share) or a BVH (its first frame);
// empty: the motion's first frame (laughs in the corpus start at rest). The head's rotation is
// performed relative to the reference orientation (the model's, else the motion's mean) and its
// translation relative to the motion's mean position, so the head stays framed.
// With the shape solve, the expression weights are solved once, at the motion's own frames in
// order (each tied to the one before), and interpolated linearly in between as the markers are.
// The scene's avatar and its rig, built once for any number of performances: building the head
// and the rig's weights takes over a second, as long as rendering dozens of small frames.
// `solve` is the marker-to-expression solve when the scene's rig uses the head's shapes
// (SceneRig: "shapes", or "auto" on a head that has them), else empty.
struct RiggedAvatar {
  AvatarMesh mesh;
  FaceRig rig;
  std::unique_ptr<const ExpressionSolve> solve;
};
std::shared_ptr<const RiggedAvatar> rig_scene_avatar(const SceneDescription& scene,
                                                     const std::string& scene_name);

class AvatarAnimation {
 public:
  // `seconds`: how long the performance lasts (the audio's duration), for the blink model.
  AvatarAnimation(std::shared_ptr<const RiggedAvatar> avatar, const SceneBlinks& blinks,
                  FaceMotion motion, const std::filesystem::path& neutral, double seconds);

  const AvatarMesh& avatar() const { return avatar_->mesh; }
  const FaceRig& rig() const { return avatar_->rig; }
  void positions(double t, std::vector<Eigen::Vector3f>& out) const;
  // The expression weights at t (one per AvatarMesh::expressions), empty without the shape
  // solve; and the rig frame the avatar is deformed by at t.
  Eigen::VectorXd expression_weights(double t) const;
  RigFrame rig_frame(double t) const;

 private:
  struct ActorRest;
  AvatarAnimation(std::shared_ptr<const RiggedAvatar> avatar, const SceneBlinks& blinks,
                  const ActorRest& rest, FaceMotion&& motion, double seconds);

  std::shared_ptr<const RiggedAvatar> avatar_;
  FaceMotion motion_;
  Eigen::Matrix3d orientation_;
  Eigen::Vector3d centre_;
  MarkerBinding binding_;
  BlinkModel blinks_;
  std::vector<Eigen::VectorXd> weights_;  // per motion frame, with the shape solve
};

}  // namespace lasyn
