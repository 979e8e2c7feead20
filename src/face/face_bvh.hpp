#pragma once

#include <filesystem>
#include <string>

#include "face/face_motion.hpp"
#include "formats/bvh.hpp"

namespace lasyn {

// The corpus's BVH layout for facial motion capture:
//   ROOT Head      6 channels: Xposition Yposition Zposition Zrotation Xrotation Yrotation
//                  (the head pose, HeadPose conventions: cm and degrees)
//     JOINT <marker>  one per marker of marker_set(), in its order; OFFSET = the neutral
//                     template position, 3 channels Xposition Yposition Zposition = the marker's
//                     position in the head frame (cm); an End Site at offset 0 closes each.
// Position channels replace the OFFSET (as in assimp and most BVH tools), so any BVH viewer
// shows the markers moving on the moving head, and the rest pose is the neutral face.
inline constexpr std::string_view kHeadJointName = "Head";

Bvh face_motion_to_bvh(const FaceMotion& motion);

// Accepts any BVH with this layout: marker joints found by name among the root's children
// (in any order, with their 3 position channels in any order), and root rotation channels in
// any order (converted to the ZXY convention). `file` names the source in errors.
FaceMotion face_motion_from_bvh(const Bvh& bvh, const std::string& file);

FaceMotion read_face_motion(const std::filesystem::path& path);
void write_face_motion(const std::filesystem::path& path, const FaceMotion& motion);

// Euler angles (degrees, HeadPose order: R = Rz * Rx * Ry) of a rotation matrix.
Eigen::Vector3d zxy_euler_degrees(const Eigen::Matrix3d& rotation);

}  // namespace lasyn
