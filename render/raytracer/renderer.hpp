#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "render/avatar/avatar_mesh.hpp"
#include "render/film/frame_buffers.hpp"
#include "formats/scene_file.hpp"
#include "render/raytracer/embree_scene.hpp"
#include "render/raytracer/ray_counts.hpp"

namespace lasyn {

class AreaLight;
class PinholeCamera;
class TileFilm;

// The avatar renderer: an Embree scene of the mesh, updated per frame, seen by the scene's
// pinhole camera under its area lights and uniform sky (integrator.hpp for the light
// transport). The image is cut into 16 x 16 tiles rendered in parallel with TBB on all cores
// (or as many as a tbb::global_control allows); each pixel's samples are a pure function of
// (scene.render.seed, frame, pixel), and tiles are merged in a fixed order, so the same inputs
// give bit-identical pixels for any thread count.
//
// The beauty pass is reconstructed with a Blackman-Harris filter of radius 1.5 px
// (reconstruction_filter.hpp). The AOVs come from the pixel's own samples, not filtered
// across pixels: albedo and normal are their average (background samples count as zero, so
// silhouettes are antialiased; the normal is renormalised), while depth and region, which do
// not average, come from the sample nearest the pixel centre.
class Renderer {
 public:
  // vertex_regions: per vertex, the marker region id for the region AOV (-1: none).
  // Throws Error on an invalid mesh, camera or light, or a region list of the wrong size.
  Renderer(const SceneDescription& scene, const AvatarMesh& mesh,
           std::vector<std::int8_t> vertex_regions, GeometryUpdate update = GeometryUpdate::Refit);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // A new frame's vertices (same count as the mesh, finite); recomputes the smooth normals.
  void set_positions(const std::vector<Eigen::Vector3f>& positions);

  // Renders the current frame at the scene's width x height with `spp` samples per pixel;
  // `frame` decorrelates the sampling of successive frames (seed = scene.render.seed, frame).
  FrameBuffers render(int spp, std::uint64_t frame) const;
  // The rays cast by the last render().
  RayCounts last_ray_counts() const;

  // For the benchmark: casts every (origin, direction) ray through the same Embree scene with
  // Embree's nearest-hit query alone, or with its occlusion query up to `occlusion_length` (as
  // shadow and ambient rays are cast) when given, and returns how many hit, so that raw
  // throughput is measured on the renderer's own BVH.
  std::uint64_t cast_rays(const std::vector<Eigen::Vector3f>& origins,
                          const std::vector<Eigen::Vector3f>& directions,
                          std::optional<float> occlusion_length = std::nullopt) const;

 private:
  struct Tile;
  void render_tile(const Tile& tile, int spp, std::uint64_t frame, FrameBuffers& buffers,
                   TileFilm& film, RayCounts& counts) const;

  int width_, height_;
  std::uint64_t seed_;
  Eigen::Vector3f background_, environment_;
  std::unique_ptr<PinholeCamera> camera_;
  std::vector<AreaLight> lights_;
  std::vector<Eigen::Vector3i> triangles_;
  std::vector<Eigen::Vector3f> albedo_;
  std::vector<Material> materials_;
  std::vector<std::int8_t> regions_;
  std::vector<Eigen::Vector3f> normals_;
  std::unique_ptr<EmbreeScene> geometry_;
  mutable std::mutex counts_mutex_;
  mutable RayCounts last_counts_;
};

}  // namespace lasyn
