#pragma once

// An animated head as one glTF 2.0 binary file (.glb): a mesh with morph targets (expression
// shapes) whose weights change over time, on a node whose rotation and translation carry the
// head's pose. Any glTF viewer plays it; Blender and assimp import it (their tests say how).
//
// What the file holds:
// - one mesh with one triangle primitive: POSITION (float VEC3, with min and max), NORMAL and
//   COLOR_0 (float VEC3, linear RGB) when given, uint32 indices; one morph target per shape
//   with dense POSITION deltas (with min and max, as the spec requires of POSITION accessors);
//   the targets' names in `mesh.extras.targetNames`, the convention Blender, three.js and
//   assimp read; `mesh.weights` all 0, the neutral face. No NORMAL deltas: shading keeps the
//   base mesh's normals. Dense targets cost 12 bytes per vertex each (the 26,719-vertex ICT
//   FaceKit head with 53 targets is 17 MB of them); sparse accessors would shrink shapes that
//   move few vertices, and are not written.
// - two nodes: the pose node "head" (node 0), the scene's root, which the animation rotates
//   and translates, and its child, node 1 (named after the mesh), which holds the mesh and
//   whose fixed translation -pivot puts the pivot at the pose node's origin. A vertex v of
//   frame f is then at scale * (R_f (v - pivot) + pivot + t_f): the head turns about the pivot
//   (a point between the ears, say) and moves by t_f. At rest both nodes' rotations are the
//   identity and the head node's translation is the pivot.
// - one animation, "laugh" by default, with three LINEAR samplers sharing one input: frame f at
//   time f / frame_rate seconds. Its channels: the mesh node's `weights` (frames x targets
//   floats, frame after frame), the head node's `rotation` (unit quaternions x, y, z, w, each
//   flipped to the hemisphere of the one before so that interpolation takes the short way)
//   and `translation`. With no targets there is no weights channel.
//
// glTF's axes are y up, +z the front of the asset and +x its left, as lasyn's head frame is
// (x to the subject's left, y up, z forward; face/marker_set.hpp), so head-frame coordinates
// go in unchanged; `scale` turns the caller's units into glTF's metres (0.01 for centimetres).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace lasyn {

struct GltfMesh {
  std::vector<Eigen::Vector3f> positions;               // the caller's units
  std::vector<std::array<std::uint32_t, 3>> triangles;  // counter-clockwise from outside
  std::vector<Eigen::Vector3f> normals;                 // none, or one per vertex
  std::vector<Eigen::Vector3f> colours;                 // none, or one per vertex, 0..1
};

struct GltfMorphTarget {
  std::string name;                              // unique, not empty
  std::vector<Eigen::Vector3f> position_deltas;  // one per vertex, the caller's units
};

struct GltfPoseFrame {
  std::vector<float> weights;                                    // one per target
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  // about the pivot
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();         // the caller's units
};

struct GltfAnimation {
  std::string mesh_name = "face";
  std::string animation_name = "laugh";
  GltfMesh mesh;
  std::vector<GltfMorphTarget> targets;
  double scale = 1.0;                               // metres per unit of the caller's
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();  // the caller's units, the mesh's frame
  double frame_rate = 30.0;                         // frames per second
  std::vector<GltfPoseFrame> frames;                // at least one
};

// The .glb's bytes: the 12-byte header, the JSON chunk (padded with spaces) and the BIN chunk,
// every chunk and every accessor 4-byte aligned. Throws Error, naming `file`, for a mesh,
// target or frame that does not fit together (sizes, indices, duplicate names), values that
// are not finite, zero-length normals or quaternions (both are normalised), colours outside
// 0..1, a scale or frame rate that is not positive, or more than 4 GiB.
std::string format_gltf_animation(const GltfAnimation& animation,
                                  const std::string& file = "glTF binary");
void write_gltf_animation(const std::filesystem::path& path, const GltfAnimation& animation);

}  // namespace lasyn
