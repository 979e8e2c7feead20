#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "face/marker_set.hpp"
#include "render/avatar/surface_material.hpp"
#include "render/avatar/texture_image.hpp"

namespace lasyn {

// What a surface is made of: the integrator picks its shading model from it.
enum class Material : std::uint8_t {
  Skin,         // diffuse softened by subsurface scattering, dual-lobe specular
  Lips,         // skin with a redder albedo and a glossier specular
  Hair,         // scalp hair and brows: dark, rough
  Eye,          // eyeball: sclera, iris and pupil by albedo, under a glossy cornea
  Teeth,        // enamel: bright, slightly glossy
  Gums,         // wet pink tissue
  Tongue,       // wet, rougher than gums
  MouthCavity,  // the dark inside of the mouth
  Cloth,        // shoulders' garment: matte
};
inline constexpr int kMaterialCount = 9;
std::string_view material_name(Material material);
// The lips and what lies behind them: teeth, gums, tongue and the mouth cavity's wall.
bool is_mouth_material(Material material);

// How the rig moves a vertex.
enum class RigPart : std::uint8_t {
  Face,      // skin driven by the marker displacements (includes the eyelids)
  Skull,     // rigid with the head: scalp, ears, nose bridge, upper teeth, palate
  Jaw,       // rigid with the mandible: lower teeth, lower gums, tongue
  EyeLeft,   // rigid eyeball, subject's left
  EyeRight,  // rigid eyeball, subject's right
  Body,      // neck base and shoulders: no head pose
};

// An expression shape (a blendshape, a glTF morph target) at full weight: how far it moves each
// vertex it moves from the neutral.
struct ExpressionShape {
  std::string name;                     // the rig's name for it (the scene may rename the file's)
  std::vector<int> vertices;            // ascending: the vertices it moves
  std::vector<Eigen::Vector3f> deltas;  // per entry of `vertices`, head frame, cm
};

// An avatar at rest: a triangle mesh in the head frame (marker_set.hpp conventions: cm, origin
// between the ears, x to the subject's left, y up, z forward), with everything the rig and the
// renderer need per vertex and per triangle. The topology never changes; a frame is a new set
// of positions for the same vertices.
struct AvatarMesh {
  std::vector<Eigen::Vector3f> positions;  // per vertex, neutral pose
  std::vector<Eigen::Vector3f> albedo;     // per vertex, linear RGB in [0, 1]
  std::vector<RigPart> parts;              // per vertex
  // Per vertex, the share of the head pose it follows: 1 on the head, 0 on the shoulders,
  // blending along the neck.
  std::vector<float> head_weight;
  // Per vertex, or empty: the share in [0, 1] of the mandible's motion a Face vertex follows
  // before the markers add what it leaves (face_rig.hpp). Empty, the markers alone move the
  // face; the procedural head gives its lower lip and chin to the jaw.
  std::vector<float> jaw_share;
  std::vector<Eigen::Vector3i> triangles;  // counter-clockwise seen from outside
  std::vector<Material> materials;         // per triangle

  // What the file's materials say beyond the vertex albedo (imported heads; all empty for the
  // procedural one): per triangle its file material (an index into `surfaces`) and the texture
  // coordinates of its three corners. Coordinates are kept per corner rather than per vertex
  // because the weld joins corners at one position whatever their coordinates (a UV seam must
  // not open the skin, whose geodesic distances the rig walks), so a vertex can have several.
  std::vector<SurfaceMaterial> surfaces;
  std::vector<TextureImage> textures;  // what the surfaces' texture indices refer to
  std::vector<int> triangle_surfaces;  // per triangle when `surfaces` is not empty
  std::vector<std::array<Eigen::Vector2f, 3>> corner_uvs;  // likewise

  // The closed-eyelid pose of each eye: per vertex the position when that eye's lids are shut
  // (equal to `positions` wherever the lids do not move). Empty when the avatar cannot blink.
  std::vector<Eigen::Vector3f> blink_left, blink_right;

  // The head's expression shapes, empty for a head that has none (the procedural one).
  std::vector<ExpressionShape> expressions;

  // The marker binding: the vertex carrying each marker of marker_set() (same order). Their
  // neutral positions are the avatar's own marker layout, onto which an actor's is retargeted.
  std::array<int, kMarkerCount> marker_vertices{};

  // The mandible's hinge: a point on the axis through both temporomandibular joints; the axis
  // runs along x.
  Eigen::Vector3f jaw_pivot = Eigen::Vector3f::Zero();

  std::size_t vertex_count() const { return positions.size(); }
  std::size_t triangle_count() const { return triangles.size(); }
  Eigen::Vector3f marker_position(int marker) const { return positions[marker_vertices[marker]]; }
};

// Throws Error (naming `source`) unless every per-vertex and per-triangle array has the right
// size, every index is in range, every position and albedo is finite, every jaw share is in
// [0, 1], and no triangle is degenerate in its indices.
void validate_avatar_mesh(const AvatarMesh& mesh, const std::string& source);

// Smooth shading normals of `positions` on the mesh's triangles: per vertex the normalised sum
// of the adjacent triangles' area-weighted normals.
std::vector<Eigen::Vector3f> vertex_normals(const std::vector<Eigen::Vector3f>& positions,
                                            const std::vector<Eigen::Vector3i>& triangles);

}  // namespace lasyn
