#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

namespace lasyn {

// How the BVH follows the mesh from frame to frame (Embree's dynamic_scene tutorial): Refit
// keeps the tree built for the first frame and recomputes its bounds, Rebuild builds a new
// tree at Embree's fast (low) build quality. Both give the same hits; they trade update time
// against traversal speed as the mesh deforms away from the first frame.
enum class GeometryUpdate { Refit, Rebuild };

// The nearest hit of a ray: the triangle and its barycentric coordinates (the point is
// (1 - u - v) p0 + u p1 + v p2) at distance t along the unit direction.
struct RayHit {
  int triangle = -1;  // -1: no hit
  float t = 0.0f, u = 0.0f, v = 0.0f;
  Eigen::Vector3f geometric_normal = Eigen::Vector3f::Zero();  // unit, (p1 - p0) x (p2 - p0)
  bool hit() const { return triangle >= 0; }
};

// One triangle mesh in an Embree 3 scene (robust, dynamic), with Embree's types kept inside.
// Embree decides which triangle a ray hits; the distance and barycentrics are then recomputed
// here from that triangle's vertices alone, so that they do not depend on how the BVH packed
// the triangles — Refit and Rebuild, or any thread count, give bit-identical hits. Thread-safe
// for concurrent queries; update() must not run concurrently with them.
class EmbreeScene {
 public:
  // Throws Error if Embree cannot create the device or the scene.
  EmbreeScene(const std::vector<Eigen::Vector3f>& positions,
              const std::vector<Eigen::Vector3i>& triangles, GeometryUpdate update);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  // New vertex positions for the same topology (same count).
  void update(const std::vector<Eigen::Vector3f>& positions);

  // The mesh as it stands: the one copy the renderer shades from.
  const std::vector<Eigen::Vector3f>& positions() const;
  const std::vector<Eigen::Vector3i>& triangles() const;

  RayHit intersect(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir, float t_near,
                   float t_far) const;
  // True when something lies between t_near and t_far along the ray.
  bool occluded(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir, float t_near,
                float t_far) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lasyn
