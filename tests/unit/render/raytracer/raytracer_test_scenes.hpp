#pragma once

// Small meshes and scenes for the ray tracer's tests: a plane, a UV sphere and an open box,
// all of one material and albedo, and the analytic form factor they are checked against.

#include <Eigen/Core>
#include <cmath>
#include <numbers>
#include <vector>

#include "formats/scene_file.hpp"
#include "render/avatar/avatar_mesh.hpp"
#include "render/raytracer/renderer.hpp"

namespace lasyn::test {

// Fills the per-vertex and per-triangle arrays the renderer validates.
inline void finish_mesh(AvatarMesh& mesh, Material material, const Eigen::Vector3f& albedo) {
  mesh.albedo.assign(mesh.positions.size(), albedo);
  mesh.parts.assign(mesh.positions.size(), RigPart::Face);
  mesh.head_weight.assign(mesh.positions.size(), 1.0f);
  mesh.materials.assign(mesh.triangles.size(), material);
}

// The square [-half, half]^2 in the plane z = height, facing +z, split into n x n cells.
inline AvatarMesh plane_mesh(float half, float height, int n, Material material,
                             const Eigen::Vector3f& albedo) {
  AvatarMesh mesh;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      mesh.positions.emplace_back(-half + 2 * half * i / n, -half + 2 * half * j / n, height);
    }
  }
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i;
      mesh.triangles.emplace_back(a, a + 1, a + n + 2);
      mesh.triangles.emplace_back(a, a + n + 2, a + n + 1);
    }
  }
  finish_mesh(mesh, material, albedo);
  return mesh;
}

inline AvatarMesh sphere_mesh(const Eigen::Vector3f& centre, float radius, int rings, int segments,
                              Material material, const Eigen::Vector3f& albedo) {
  AvatarMesh mesh;
  for (int r = 0; r <= rings; ++r) {
    const double theta = std::numbers::pi * r / rings;
    for (int s = 0; s < segments; ++s) {
      const double phi = 2 * std::numbers::pi * s / segments;
      const Eigen::Vector3d p(std::sin(theta) * std::cos(phi), std::cos(theta),
                              std::sin(theta) * std::sin(phi));
      mesh.positions.push_back(centre + radius * p.cast<float>());
    }
  }
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      const int a = r * segments + s, b = r * segments + (s + 1) % segments;
      const int c = a + segments, d = b + segments;
      // Outward winding; the pole rows' degenerate halves are left out.
      if (r > 0) mesh.triangles.emplace_back(a, b, c);
      if (r < rings - 1) mesh.triangles.emplace_back(b, d, c);
    }
  }
  finish_mesh(mesh, material, albedo);
  return mesh;
}

// A box [-half, half]^2 x [0, depth] without its top face: floor at z = 0, open toward +z.
inline AvatarMesh open_box_mesh(float half, float depth, Material material,
                                const Eigen::Vector3f& albedo) {
  AvatarMesh mesh;
  auto quad = [&](Eigen::Vector3f a, Eigen::Vector3f b, Eigen::Vector3f c, Eigen::Vector3f d) {
    const int base = static_cast<int>(mesh.positions.size());
    for (const auto& p : {a, b, c, d}) mesh.positions.push_back(p);
    mesh.triangles.emplace_back(base, base + 1, base + 2);
    mesh.triangles.emplace_back(base, base + 2, base + 3);
  };
  const float h = half, z = depth;
  quad({-h, -h, 0}, {h, -h, 0}, {h, h, 0}, {-h, h, 0});    // floor, facing +z
  quad({-h, -h, 0}, {-h, h, 0}, {-h, h, z}, {-h, -h, z});  // x = -h, facing +x
  quad({h, -h, 0}, {h, -h, z}, {h, h, z}, {h, h, 0});      // x = +h, facing -x
  quad({-h, -h, 0}, {-h, -h, z}, {h, -h, z}, {h, -h, 0});  // y = -h, facing +y
  quad({-h, h, 0}, {h, h, 0}, {h, h, z}, {-h, h, z});      // y = +h, facing -y
  finish_mesh(mesh, material, albedo);
  return mesh;
}

// A scene with no lights, no environment and a black background, looking down -z from
// `height` at the origin.
inline RendererOptions empty_scene(int width, int height, double camera_height, double fov) {
  RendererOptions scene;
  scene.camera.position = {0.0, 0.0, camera_height};
  scene.camera.look_at = {0.0, 0.0, 0.0};
  scene.camera.up = {0.0, 1.0, 0.0};
  scene.camera.vertical_fov_deg = fov;
  scene.width = width;
  scene.height = height;
  return scene;
}

// The default scene's three-point rig (formats/scene_file.hpp), as the renderer takes lights.
inline std::vector<AreaLightOptions> default_rig() {
  std::vector<AreaLightOptions> lights;
  for (const SceneLight& l : default_lights())
    lights.push_back({l.name, l.position, l.look_at, l.width, l.height, l.color, l.intensity});
  return lights;
}

// The form factor from a point to a parallel rectangle of half-sides (a, b) centred straight
// above it at distance h, i.e. the cosine-weighted share of the hemisphere it covers
// (Howell's catalogue, "differential planar element to a parallel rectangle", by quarters).
inline double parallel_rectangle_form_factor(double a, double b, double h) {
  const double x = a / h, y = b / h;
  const double sx = std::sqrt(1 + x * x), sy = std::sqrt(1 + y * y);
  const double quarter =
      (x / sx * std::atan(y / sx) + y / sy * std::atan(x / sy)) / (2 * std::numbers::pi);
  return 4 * quarter;
}

}  // namespace lasyn::test
