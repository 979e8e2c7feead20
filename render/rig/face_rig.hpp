#pragma once

// The face rig: turns one frame of marker motion into the avatar's vertex positions.
//
// Expression shapes first, where the head has them and the frame gives their weights w:
//   p = neutral + sum_k w_k delta_k          (expression_blend.hpp, every part the shapes move)
// and the marker offsets d_j become what the shapes leave unexplained, d_j - sum_k w_k
// delta_k(marker j), so the interpolant below adds only that and every marker still lands on
// its captured position. Then per vertex p by rig part:
//   Face:   p + s_v (J p - p) + sum_j W[v][j] r_j
//                                          (marker_weights.hpp: geodesic RBF of the residuals r
//                                           near the markers, its harmonic extension beyond)
//   Jaw:    J p                            (jaw_motion.hpp: hinge fitted to the chin markers)
//   Skull, EyeLeft, EyeRight, Body: p      (rigid in the head frame)
// where s_v is the vertex's share of the mandible's motion (AvatarMesh::jaw_share, 0 where the
// mesh gives none) and r_j = d_j - s_j (J p_j - p_j) what the jaw leaves of marker j's offset,
// so the markers still land exactly, while skin beyond the markers that rides on the mandible
// (the lower lip's inner part, between its markers and the opening) follows it instead of the
// interpolant's sag towards the still mouth corners.
// then the eyelids close: p += c_left (blink_left - neutral) + c_right (blink_right - neutral)
// (the mesh's closed-eye poses, only where they differ from the neutral); the lid shapes' own
// displacement of the markers, c (blink - neutral) at each marker vertex, is taken off the
// offsets before they are interpolated, so a blink the markers do see is not applied twice.
// Last the head
// pose is blended in by the vertex's head weight w:
//   world = (1 - w) p + w (R p + t),
// R and t from RigFrame::head (face_motion.hpp), so the shoulders (w = 0) stay put.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "face/face_motion.hpp"
#include "render/avatar/avatar_mesh.hpp"
#include "render/rig/expression_blend.hpp"
#include "render/rig/marker_weights.hpp"

namespace lasyn {

struct RigFrame {
  Eigen::Matrix3Xd marker_offsets;         // 3 x 33: each marker's displacement from the avatar's
                                           // neutral marker position, avatar head frame, cm
  double blink_left = 0, blink_right = 0;  // 0 open .. 1 shut
  HeadPose head;                           // rigid head pose applied last (translation already
                                           // relative: the caller subtracts the mean position)
  Eigen::VectorXd expression_weights;      // one per AvatarMesh::expressions, or empty: none
};

class FaceRig {
 public:
  // Validates the mesh and precomputes the weights. Throws Error on a mesh the rig cannot
  // drive (see validate_avatar_mesh and marker_weights).
  explicit FaceRig(const AvatarMesh& mesh);

  std::size_t vertex_count() const { return mesh_.vertex_count(); }

  // World positions of every vertex for this frame (resized to vertex_count()). Throws Error
  // when the offsets are not 3 x 33 and finite, a closure is outside [0, 1], the pose is not
  // finite, or the expression weights are neither empty nor one finite value per shape.
  void deform(const RigFrame& frame, std::vector<Eigen::Vector3f>& positions) const;

  // Per vertex (the renderer's marker-region AOV): FaceRegion::Mouth on the lips and inside
  // the mouth (is_mouth_material: teeth, gums, tongue, cavity), else the FaceRegion index of
  // the geodesically nearest marker on Face vertices, -1 elsewhere.
  const std::vector<std::int8_t>& vertex_regions() const { return regions_; }

  const ExpressionBlend& expressions() const { return expressions_; }
  const MarkerWeights& skin_weights() const { return weights_; }

  // What the expression shapes are solved against in a frame: the marker offsets less what
  // the frame's eyelid closure does at the markers.
  Eigen::Matrix3Xd offsets_without_lids(const RigFrame& frame) const;

 private:
  struct BlinkDelta {
    std::vector<int> vertices;
    std::vector<Eigen::Vector3f> deltas;
    Eigen::Matrix3Xd at_markers = Eigen::Matrix3Xd::Zero(3, kMarkerCount);
  };
  static BlinkDelta blink_delta(const AvatarMesh& mesh, const std::vector<Eigen::Vector3f>& shut);

  void move_face(const Eigen::Matrix3Xd& offsets, const Eigen::Isometry3f& jaw,
                 std::vector<Eigen::Vector3f>& positions) const;
  void move_jaw(const Eigen::Isometry3f& jaw, std::vector<Eigen::Vector3f>& positions) const;
  static void close_lids(const BlinkDelta& blink, double closure,
                         std::vector<Eigen::Vector3f>& positions);
  void apply_head_pose(const HeadPose& head, std::vector<Eigen::Vector3f>& positions) const;

  AvatarMesh mesh_;
  MarkerWeights weights_;
  ExpressionBlend expressions_;
  std::vector<std::int8_t> regions_;
  std::vector<int> jaw_vertices_;
  BlinkDelta blink_left_, blink_right_;
};

}  // namespace lasyn
