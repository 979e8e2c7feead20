#include "render/rig/face_rig.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "render/rig/jaw_motion.hpp"

namespace lasyn {
namespace {

// Vertices per parallel task: large enough that scheduling costs nothing next to the work.
constexpr std::size_t kChunk = 4096;

void check_frame(const RigFrame& frame) {
  if (frame.marker_offsets.cols() != kMarkerCount || !frame.marker_offsets.allFinite()) {
    throw Error(fmt::format("face rig: marker offsets must be 3 x {} finite values, got 3 x {}",
                            kMarkerCount, frame.marker_offsets.cols()));
  }
  for (const double closure : {frame.blink_left, frame.blink_right}) {
    if (!(closure >= 0.0 && closure <= 1.0)) {
      throw Error(fmt::format("face rig: eyelid closure {} is outside [0, 1]", closure));
    }
  }
  if (!frame.head.translation.allFinite() || !frame.head.rotation_deg.allFinite()) {
    throw Error("face rig: the head pose is not finite");
  }
}

// The blend and the weights index the mesh by its own numbers: they must be in range first.
const AvatarMesh& validated(const AvatarMesh& mesh) {
  validate_avatar_mesh(mesh, "face rig");
  return mesh;
}

// The markers' regions, with the whole mouth as its region: the teeth, gums, tongue and
// cavity carry no marker and are mostly no face skin, yet they are what an open mouth shows.
std::vector<std::int8_t> regions_with_mouth(const AvatarMesh& mesh,
                                            std::vector<std::int8_t> regions) {
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    if (!is_mouth_material(mesh.materials[t])) continue;
    for (int k = 0; k < 3; ++k) {
      regions[mesh.triangles[t][k]] = static_cast<std::int8_t>(FaceRegion::Mouth);
    }
  }
  return regions;
}

}  // namespace

FaceRig::FaceRig(const AvatarMesh& mesh) : mesh_(validated(mesh)), expressions_(mesh_) {
  weights_ = marker_weights(mesh_);
  regions_ = regions_with_mouth(mesh_, weights_.regions);
  for (std::size_t v = 0; v < mesh_.vertex_count(); ++v) {
    if (mesh_.parts[v] == RigPart::Jaw) jaw_vertices_.push_back(static_cast<int>(v));
  }
  blink_left_ = blink_delta(mesh_, mesh_.blink_left);
  blink_right_ = blink_delta(mesh_, mesh_.blink_right);
}

FaceRig::BlinkDelta FaceRig::blink_delta(const AvatarMesh& mesh,
                                         const std::vector<Eigen::Vector3f>& shut) {
  BlinkDelta blink;
  for (std::size_t v = 0; v < shut.size(); ++v) {
    const Eigen::Vector3f delta = shut[v] - mesh.positions[v];
    if (delta.squaredNorm() > 0) {
      blink.vertices.push_back(static_cast<int>(v));
      blink.deltas.push_back(delta);
    }
  }
  if (!shut.empty()) {
    for (int m = 0; m < kMarkerCount; ++m) {
      const int v = mesh.marker_vertices[m];
      blink.at_markers.col(m) = (shut[v] - mesh.positions[v]).cast<double>();
    }
  }
  return blink;
}

void FaceRig::deform(const RigFrame& frame, std::vector<Eigen::Vector3f>& positions) const {
  check_frame(frame);
  positions = mesh_.positions;
  Eigen::Matrix3Xd offsets = offsets_without_lids(frame);
  if (frame.expression_weights.size() > 0) {
    expressions_.apply(frame.expression_weights, positions);
    offsets -= expressions_.marker_displacement(frame.expression_weights);
  }
  const Eigen::Isometry3f jaw = jaw_motion(mesh_, offsets).cast<float>();
  move_face(offsets, jaw, positions);
  move_jaw(jaw, positions);
  close_lids(blink_left_, frame.blink_left, positions);
  close_lids(blink_right_, frame.blink_right, positions);
  apply_head_pose(frame.head, positions);
}

Eigen::Matrix3Xd FaceRig::offsets_without_lids(const RigFrame& frame) const {
  return frame.marker_offsets - frame.blink_left * blink_left_.at_markers -
         frame.blink_right * blink_right_.at_markers;
}

void FaceRig::move_face(const Eigen::Matrix3Xd& offsets, const Eigen::Isometry3f& jaw,
                        std::vector<Eigen::Vector3f>& positions) const {
  const std::vector<float>& share = mesh_.jaw_share;
  // What the jaw leaves of each marker's offset is what the interpolant spreads.
  Eigen::Matrix3Xf residual = offsets.cast<float>();
  if (!share.empty()) {
    for (int m = 0; m < kMarkerCount; ++m) {
      const Eigen::Vector3f& p = positions[mesh_.marker_vertices[m]];
      residual.col(m) -= share[mesh_.marker_vertices[m]] * (jaw * p - p);
    }
  }
  parallel_for_chunks(weights_.vertices.size(), kChunk, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      Eigen::Vector3f& p = positions[weights_.vertices[i]];
      const float s = share.empty() ? 0.0f : share[weights_.vertices[i]];
      p += s * (jaw * p - p) + residual * weights_.weights.row(i).transpose();
    }
  });
}

void FaceRig::move_jaw(const Eigen::Isometry3f& jaw,
                       std::vector<Eigen::Vector3f>& positions) const {
  for (const int v : jaw_vertices_) positions[v] = jaw * positions[v];
}

void FaceRig::close_lids(const BlinkDelta& blink, double closure,
                         std::vector<Eigen::Vector3f>& positions) {
  if (closure == 0) return;
  const float c = static_cast<float>(closure);
  for (std::size_t k = 0; k < blink.vertices.size(); ++k) {
    positions[blink.vertices[k]] += c * blink.deltas[k];
  }
}

void FaceRig::apply_head_pose(const HeadPose& head, std::vector<Eigen::Vector3f>& positions) const {
  const Eigen::Matrix3f rotation = head.rotation().cast<float>();
  const Eigen::Vector3f translation = head.translation.cast<float>();
  parallel_for_chunks(positions.size(), kChunk, [&](std::size_t begin, std::size_t end) {
    for (std::size_t v = begin; v < end; ++v) {
      const Eigen::Vector3f p = positions[v];
      const float w = mesh_.head_weight[v];
      positions[v] = p + w * (rotation * p + translation - p);
    }
  });
}

}  // namespace lasyn
