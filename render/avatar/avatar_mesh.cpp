#include "render/avatar/avatar_mesh.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>

#include "core/error.hpp"

namespace lasyn {

std::string_view material_name(Material material) {
  switch (material) {
    case Material::Skin: return "skin";
    case Material::Lips: return "lips";
    case Material::Hair: return "hair";
    case Material::Eye: return "eye";
    case Material::Teeth: return "teeth";
    case Material::Gums: return "gums";
    case Material::Tongue: return "tongue";
    case Material::MouthCavity: return "mouth_cavity";
    case Material::Cloth: return "cloth";
  }
  return "?";
}

bool is_mouth_material(Material material) {
  return material == Material::Lips || material == Material::Teeth || material == Material::Gums ||
         material == Material::Tongue || material == Material::MouthCavity;
}

namespace {

void check_size(std::size_t size, std::size_t expected, const char* what,
                const std::string& source) {
  if (size != expected) {
    throw Error(source, fmt::format("{} has {} entries, expected {}", what, size, expected));
  }
}

void check_expression(const ExpressionShape& shape, std::size_t vertices,
                      const std::string& source) {
  if (shape.deltas.size() != shape.vertices.size()) {
    throw Error(source, fmt::format("expression {}: {} deltas for {} vertices", shape.name,
                                    shape.deltas.size(), shape.vertices.size()));
  }
  for (std::size_t k = 0; k < shape.vertices.size(); ++k) {
    const int v = shape.vertices[k];
    if (v < 0 || static_cast<std::size_t>(v) >= vertices || (k > 0 && v <= shape.vertices[k - 1]))
      throw Error(source,
                  fmt::format("expression {}: vertex {} is out of order or range", shape.name, v));
    if (!shape.deltas[k].allFinite())
      throw Error(source, fmt::format("expression {}: vertex {} is not finite", shape.name, v));
  }
}

void check_surfaces(const AvatarMesh& mesh, const std::string& source) {
  if (mesh.surfaces.empty()) return;
  check_size(mesh.triangle_surfaces.size(), mesh.triangle_count(), "triangle_surfaces", source);
  check_size(mesh.corner_uvs.size(), mesh.triangle_count(), "corner_uvs", source);
  const auto in_range = [](int index, std::size_t size, bool optional) {
    return (optional && index == -1) || (index >= 0 && static_cast<std::size_t>(index) < size);
  };
  for (const SurfaceMaterial& surface : mesh.surfaces) {
    if (!in_range(surface.colour_texture, mesh.textures.size(), true) ||
        !in_range(surface.normal_texture, mesh.textures.size(), true)) {
      throw Error(source, "a material refers to a texture that is not there");
    }
  }
  for (const int surface : mesh.triangle_surfaces) {
    if (!in_range(surface, mesh.surfaces.size(), false)) {
      throw Error(source, fmt::format("a triangle refers to material {} of {}", surface,
                                      mesh.surfaces.size()));
    }
  }
}

}  // namespace

void validate_avatar_mesh(const AvatarMesh& mesh, const std::string& source) {
  const std::size_t vertices = mesh.vertex_count();
  if (vertices == 0 || mesh.triangle_count() == 0) throw Error(source, "the mesh is empty");
  check_size(mesh.albedo.size(), vertices, "albedo", source);
  check_size(mesh.parts.size(), vertices, "parts", source);
  check_size(mesh.head_weight.size(), vertices, "head_weight", source);
  if (!mesh.jaw_share.empty()) check_size(mesh.jaw_share.size(), vertices, "jaw_share", source);
  check_size(mesh.materials.size(), mesh.triangle_count(), "materials", source);
  for (const auto* blink : {&mesh.blink_left, &mesh.blink_right}) {
    if (!blink->empty()) check_size(blink->size(), vertices, "a blink pose", source);
  }
  for (std::size_t v = 0; v < vertices; ++v) {
    if (!mesh.positions[v].allFinite() || !mesh.albedo[v].allFinite()) {
      throw Error(source, fmt::format("vertex {} is not finite", v));
    }
    if (!mesh.jaw_share.empty() && !(mesh.jaw_share[v] >= 0 && mesh.jaw_share[v] <= 1)) {
      throw Error(source,
                  fmt::format("vertex {}: jaw share {} is outside [0, 1]", v, mesh.jaw_share[v]));
    }
  }
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      if (tri[k] < 0 || static_cast<std::size_t>(tri[k]) >= vertices) {
        throw Error(source,
                    fmt::format("triangle {} refers to vertex {} of {}", t, tri[k], vertices));
      }
    }
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) {
      throw Error(source, fmt::format("triangle {} repeats a vertex", t));
    }
  }
  check_surfaces(mesh, source);
  for (const ExpressionShape& shape : mesh.expressions) check_expression(shape, vertices, source);
  for (int m = 0; m < kMarkerCount; ++m) {
    const int v = mesh.marker_vertices[m];
    if (v < 0 || static_cast<std::size_t>(v) >= vertices) {
      throw Error(source, fmt::format("marker {} is bound to vertex {} of {}", marker_set()[m].name,
                                      v, vertices));
    }
  }
}

std::vector<Eigen::Vector3f> vertex_normals(const std::vector<Eigen::Vector3f>& positions,
                                            const std::vector<Eigen::Vector3i>& triangles) {
  std::vector<Eigen::Vector3f> normals(positions.size(), Eigen::Vector3f::Zero());
  for (const Eigen::Vector3i& tri : triangles) {
    // The cross product's length is twice the area: the sum weights triangles by area.
    const Eigen::Vector3f n =
        (positions[tri[1]] - positions[tri[0]]).cross(positions[tri[2]] - positions[tri[0]]);
    for (int k = 0; k < 3; ++k) normals[tri[k]] += n;
  }
  for (Eigen::Vector3f& n : normals) {
    const float length = n.norm();
    n = length > 0 ? Eigen::Vector3f(n / length) : Eigen::Vector3f::UnitZ();
  }
  return normals;
}

}  // namespace lasyn
