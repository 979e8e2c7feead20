#pragma once

#include <filesystem>
#include <string>

#include "face/face_motion.hpp"
#include "formats/bvh.hpp"

namespace lasyn {

// The corpus's BVH layout for facial motion capture:
//   ROOT Head      6 channels: Xposition Yposition Zposition Zrotation Xrotation Yrotation
//                  (the head pose, HeadPose conventions: cm and degrees)
//     JOINT <marker>  one per marker of the motion's layout (marker_layout.hpp), in its order:
//                     the template's 33 for the demo corpus, a corpus's own set after import;
//                     OFFSET = the marker's rest position, 3 channels Xposition Yposition
//                     Zposition = its position in the head frame (cm); an End Site at offset 0
//                     closes each.
// Position channels replace the OFFSET (as in assimp and most BVH tools), so any BVH viewer
// shows the markers moving on the moving head, and the rest pose is the neutral face.
inline constexpr std::string_view kHeadJointName = "Head";

Bvh face_motion_to_bvh(const FaceMotion& motion);

// Reads two kinds of BVH. `file` names the source in errors.
// - This layout: a first ROOT named Head with 3 position and 3 rotation channels (rotations in
//   any order, converted to the ZXY convention), and every other joint a child of it with 3
//   position channels (in any order): a marker, of any name. Read directly: the root's channels are
//   the head pose and the markers' channels their head-frame positions. The markers keep the file's
//   order, unless they are exactly the template's, which are put in marker_set() order.
// - Any other hierarchy whose joints include the 33 markers by name: world-space marker mocap,
//   such as a root of any name (with or without channels) whose children are the markers with
//   3 position channels each, or each marker its own ROOT. The markers' world positions come
//   from forward kinematics (bvh_trajectories), and the head pose and head-frame markers from
//   face_motion_from_world_markers with the stable markers. Throws naming the first missing
//   marker (marker_set() order) when some are absent.
FaceMotion face_motion_from_bvh(const Bvh& bvh, const std::string& file);

FaceMotion read_face_motion(const std::filesystem::path& path);
void write_face_motion(const std::filesystem::path& path, const FaceMotion& motion);

// Euler angles (degrees, HeadPose order: R = Rz * Rx * Ry) of a rotation matrix.
Eigen::Vector3d zxy_euler_degrees(const Eigen::Matrix3d& rotation);

}  // namespace lasyn
