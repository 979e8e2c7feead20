#include "rendering/performance_export.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <optional>

#include "core/error.hpp"
#include "face/arkit_shapes.hpp"
#include "formats/gltf_animation.hpp"
#include "formats/live_link_face_csv.hpp"

namespace lasyn {
namespace {

void check_shapes(const std::filesystem::path& path, const AvatarAnimation& animation) {
  if (animation.expression_weights(0).size() == 0) {
    throw Error(path.string(),
                "the head has no expression shapes to weigh: the rig is the marker interpolant");
  }
}

double frame_time(const VideoOptions& video, std::size_t k) {
  return static_cast<double>(k) * video.fps_denominator / video.fps_numerator;
}

// The frame's weights by canonical ARKit shape, the lids from the blink model.
std::array<double, kArkitShapeCount> canonical_weights(const AvatarMesh& mesh,
                                                       const RigFrame& frame) {
  std::array<double, kArkitShapeCount> weights{};
  for (std::size_t k = 0; k < mesh.expressions.size(); ++k) {
    if (const auto shape = canonical_shape(mesh.expressions[k].name)) {
      weights[index_of(*shape)] = frame.expression_weights[static_cast<Eigen::Index>(k)];
    }
  }
  weights[index_of(ArkitShape::eyeBlinkLeft)] = frame.blink_left;
  weights[index_of(ArkitShape::eyeBlinkRight)] = frame.blink_right;
  return weights;
}

LiveLinkFaceFrame live_link_frame(const AvatarMesh& mesh, const RigFrame& frame) {
  LiveLinkFaceFrame out;
  out.shapes = live_link_coefficients(canonical_weights(mesh, frame));
  const Eigen::Vector3d& angles = frame.head.rotation_deg;  // x pitch, y yaw, z roll
  out.angles[0] = live_link_angle(angles.y());
  out.angles[1] = live_link_angle(angles.x());
  out.angles[2] = live_link_angle(angles.z());
  return out;
}

// The head's shapes as targets; a closed-eye pose that no shape gives becomes a target too,
// so that the blink model's closures have something to weigh.
struct Targets {
  std::vector<GltfMorphTarget> targets;
  std::vector<std::optional<ArkitShape>> shapes;  // per target
};

GltfMorphTarget dense(const std::string& name, std::size_t vertices) {
  return {name, std::vector<Eigen::Vector3f>(vertices, Eigen::Vector3f::Zero())};
}

Targets morph_targets(const AvatarMesh& mesh) {
  Targets t;
  for (const ExpressionShape& shape : mesh.expressions) {
    t.targets.push_back(dense(shape.name, mesh.vertex_count()));
    for (std::size_t k = 0; k < shape.vertices.size(); ++k)
      t.targets.back().position_deltas[shape.vertices[k]] = shape.deltas[k];
    t.shapes.push_back(canonical_shape(shape.name));
  }
  for (const auto& [pose, shape] : {std::pair{&mesh.blink_left, ArkitShape::eyeBlinkLeft},
                                    std::pair{&mesh.blink_right, ArkitShape::eyeBlinkRight}}) {
    if (pose->empty() || std::find(t.shapes.begin(), t.shapes.end(), shape) != t.shapes.end())
      continue;
    t.targets.push_back(dense(std::string(shape_name(shape)), mesh.vertex_count()));
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
      t.targets.back().position_deltas[v] = (*pose)[v] - mesh.positions[v];
    t.shapes.push_back(shape);
  }
  return t;
}

GltfMesh gltf_mesh(const AvatarMesh& mesh) {
  GltfMesh out;
  out.positions = mesh.positions;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    out.triangles.push_back({static_cast<std::uint32_t>(t[0]), static_cast<std::uint32_t>(t[1]),
                             static_cast<std::uint32_t>(t[2])});
  }
  out.normals = vertex_normals(mesh.positions, mesh.triangles);
  for (Eigen::Vector3f& n : out.normals) {
    if (n.squaredNorm() == 0) n = Eigen::Vector3f::UnitZ();  // a vertex no triangle uses
  }
  out.colours = mesh.albedo;
  return out;
}

}  // namespace

void write_weights_csv(const std::filesystem::path& path, const AvatarAnimation& animation,
                       const VideoOptions& video, std::size_t frames) {
  check_shapes(path, animation);
  std::vector<LiveLinkFaceFrame> rows;
  for (std::size_t k = 0; k < frames; ++k) {
    rows.push_back(live_link_frame(animation.avatar(), animation.rig_frame(frame_time(video, k))));
  }
  write_live_link_face_csv(path, rows, {video.fps_numerator, video.fps_denominator});
}

void write_performance_gltf(const std::filesystem::path& path, const AvatarAnimation& animation,
                            const VideoOptions& video, std::size_t frames) {
  check_shapes(path, animation);
  const AvatarMesh& mesh = animation.avatar();
  GltfAnimation gltf;
  gltf.mesh_name = "head";
  gltf.mesh = gltf_mesh(mesh);
  Targets targets = morph_targets(mesh);
  gltf.targets = std::move(targets.targets);
  gltf.scale = 0.01;  // the head frame's centimetres
  gltf.frame_rate = static_cast<double>(video.fps_numerator) / video.fps_denominator;
  for (std::size_t k = 0; k < frames; ++k) {
    const RigFrame frame = animation.rig_frame(frame_time(video, k));
    const std::array<double, kArkitShapeCount> by_name = canonical_weights(mesh, frame);
    GltfPoseFrame pose;
    // A target without an ARKit name is one of the head's own shapes (the closed-eye poses
    // added after them are eyeBlink*).
    for (std::size_t t = 0; t < gltf.targets.size(); ++t) {
      const auto& shape = targets.shapes[t];
      pose.weights.push_back(
          static_cast<float>(shape ? by_name[index_of(*shape)]
                                   : frame.expression_weights[static_cast<Eigen::Index>(t)]));
    }
    pose.rotation = Eigen::Quaterniond(frame.head.rotation());
    pose.translation = frame.head.translation;
    gltf.frames.push_back(std::move(pose));
  }
  write_gltf_animation(path, gltf);
}

}  // namespace lasyn
