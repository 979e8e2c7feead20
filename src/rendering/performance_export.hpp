#pragma once

// A performance as other tools take it in, at the video's frames (t_k = k / fps, as the video
// shows them): the expression weights and head pose as a Live Link Face CSV, and the head with
// its shapes as an animated glTF (formats/live_link_face_csv.hpp, formats/gltf_animation.hpp).
//
// Weights are the shape solve's, by ARKit name (face/arkit_shapes.hpp; shapes the rig knows by
// no ARKit name have no Live Link column), with eyeBlinkLeft and eyeBlinkRight the blink model's
// closures, which is what shuts the lids. The head angles are the rig's HeadPose (R = Rz Rx Ry):
// HeadYaw the angle about y (positive turns the face to the subject's left), HeadPitch about x
// (positive tips the chin down), HeadRoll about z (positive tilts the head to the subject's
// right shoulder), in Live Link's half turns (degrees / 180); the eyes do not turn (0).
//
// The glTF holds what the weights and the pose can say: the solved shapes and the head's
// rotation and translation (about the head frame's origin, between the ears). The part of the
// markers' motion the shapes leave to the marker interpolant, the jaw hinge's small correction
// and the neck's easing into the shoulders are not weights, so a viewer shows the shapes alone.
#include <cstddef>
#include <filesystem>

#include "render/video/video_options.hpp"
#include "rendering/avatar_animation.hpp"

namespace lasyn {

// Both throw Error unless the animation has the shape solve (a head with expression shapes).
void write_weights_csv(const std::filesystem::path& path, const AvatarAnimation& animation,
                       const VideoOptions& video, std::size_t frames);
void write_performance_gltf(const std::filesystem::path& path, const AvatarAnimation& animation,
                            const VideoOptions& video, std::size_t frames);

}  // namespace lasyn
