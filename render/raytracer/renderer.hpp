#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "render/avatar/avatar_mesh.hpp"
#include "render/film/frame_buffers.hpp"
#include "render/raytracer/area_light.hpp"
#include "render/raytracer/camera.hpp"
#include "render/raytracer/embree_scene.hpp"
#include "render/raytracer/integrator.hpp"
#include "render/raytracer/ray_counts.hpp"

namespace lasyn {

class PinholeCamera;
class TileFilm;

// What the renderer is given besides the mesh: the image, the camera, the lights, the sky and
// the background, the bounced light, and the sampling seed. The renderer knows no file format; a
// scene file becomes these options in src/rendering (scene_setup.hpp).
struct RendererOptions {
  int width = 0, height = 0;
  std::uint64_t seed = 1;  // of pixel sampling
  PinholeCameraOptions camera;
  std::vector<AreaLightOptions> lights;
  Eigen::Vector3d background = Eigen::Vector3d::Zero();   // linear RGB seen behind the avatar
  Eigen::Vector3d environment = Eigen::Vector3d::Zero();  // uniform sky radiance, occluded (AO)
  IndirectLight indirect;                                 // diffuse bounces, and on which surfaces
  GeometryUpdate update = GeometryUpdate::Refit;
};

// A rendered frame and the rays it took.
struct RenderedFrame {
  FrameBuffers buffers;
  RayCounts rays;
};

// The avatar renderer: an Embree scene of the mesh, updated per frame, seen by a pinhole camera
// under area lights and a uniform sky (integrator.hpp for the light transport). The image is
// cut into 16 x 16 tiles rendered in parallel on the thread pool (core/parallel.hpp); each
// pixel's samples are a pure function of (seed, frame, pixel), and tiles are merged in a fixed
// order, so the same inputs give bit-identical pixels for any thread count.
//
// The beauty pass is reconstructed with a Blackman-Harris filter of radius 1.5 px
// (reconstruction_filter.hpp). The AOVs come from the pixel's own samples, not filtered
// across pixels: albedo and normal are their average (background samples count as zero, so
// silhouettes are antialiased; the normal is renormalised), while depth and region, which do
// not average, come from the sample nearest the pixel centre.
class Renderer {
 public:
  // vertex_regions: per vertex, the marker region id for the region AOV (-1: none).
  // Throws Error on an invalid mesh, camera or light, a bounce count outside
  // [0, kMaxIndirectBounces], or a region list of the wrong size.
  Renderer(const RendererOptions& options, const AvatarMesh& mesh,
           std::vector<std::int8_t> vertex_regions);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // A new frame's vertices (same count as the mesh, finite); recomputes the smooth normals.
  void set_positions(const std::vector<Eigen::Vector3f>& positions);

  // Renders the current frame at width x height with `spp` samples per pixel; `frame`
  // decorrelates the sampling of successive frames (with the seed).
  RenderedFrame render(int spp, std::uint64_t frame) const;

 private:
  struct Tile;
  void render_tile(const Tile& tile, int spp, std::uint64_t frame, FrameBuffers& buffers,
                   TileFilm& film, RayCounts& counts) const;

  int width_, height_;
  std::uint64_t seed_;
  Eigen::Vector3f background_, environment_;
  IndirectLight indirect_;
  std::unique_ptr<PinholeCamera> camera_;
  std::vector<AreaLight> lights_;
  SurfaceShading surface_;
  std::unique_ptr<EmbreeScene> geometry_;
};

}  // namespace lasyn
