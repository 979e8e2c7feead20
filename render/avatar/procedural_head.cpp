#include "render/avatar/procedural_head.hpp"

#include "render/avatar/head_eyelids.hpp"
#include "render/avatar/head_markers.hpp"
#include "render/avatar/head_parameters.hpp"
#include "render/avatar/head_parts.hpp"
#include "render/avatar/head_shape_field.hpp"
#include "render/avatar/head_skin.hpp"
#include "render/avatar/head_surface.hpp"

namespace lasyn {
namespace {

void append(AvatarMesh& mesh, const PartMesh& part, float head_weight) {
  const int base = static_cast<int>(mesh.positions.size());
  mesh.positions.insert(mesh.positions.end(), part.positions.begin(), part.positions.end());
  mesh.albedo.insert(mesh.albedo.end(), part.albedo.begin(), part.albedo.end());
  mesh.parts.insert(mesh.parts.end(), part.positions.size(), part.part);
  mesh.head_weight.insert(mesh.head_weight.end(), part.positions.size(), head_weight);
  mesh.jaw_share.insert(mesh.jaw_share.end(), part.positions.size(), 0.0f);
  for (const Eigen::Vector3i& t : part.triangles) {
    mesh.triangles.push_back(t + Eigen::Vector3i::Constant(base));
  }
  mesh.materials.insert(mesh.materials.end(), part.triangles.size(), part.material);
}

}  // namespace

const std::map<std::string, double>& procedural_head_defaults() {
  static const std::map<std::string, double> defaults = [] {
    std::map<std::string, double> d;
    for (const auto& [name, range] : head_parameter_table()) d[name] = range.value;
    return d;
  }();
  return defaults;
}

AvatarMesh build_procedural_head(const std::map<std::string, double>& overrides, std::uint64_t seed,
                                 const std::string& source) {
  const HeadParameters p = make_head_parameters(overrides, source);
  const HeadShapeField field(p);
  TriangleMesh skin = build_skin_surface(field, p);
  AvatarMesh mesh;
  mesh.marker_vertices = bind_markers(skin, field);
  mesh.positions = std::move(skin.positions);
  mesh.triangles = std::move(skin.triangles);
  paint_skin(mesh, field, p, seed);
  const std::size_t skin_vertices = mesh.positions.size();
  append(mesh, make_eyeball(p, 1, seed), 1.0f);
  append(mesh, make_eyeball(p, -1, seed), 1.0f);
  for (const PartMesh& part : make_mouth_parts(seed)) append(mesh, part, 1.0f);
  mesh.blink_left = closed_eyelid_pose(mesh, skin_vertices, p, 1);
  mesh.blink_right = closed_eyelid_pose(mesh, skin_vertices, p, -1);
  // Just below and in front of the ear line, on the temporomandibular joints' axis.
  mesh.jaw_pivot = Eigen::Vector3f(0, -1.0f, 1.0f);
  validate_avatar_mesh(mesh, source);
  return mesh;
}

}  // namespace lasyn
