#pragma once

// The frame loop of every render: per video frame k (shown from t = k / fps) the avatar takes
// the motion's pose at t (avatar_animation.hpp), the ray tracer renders it, and the denoiser
// and the filmic tone map make an sRGB picture.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

#include "formats/scene_file.hpp"
#include "render/film/frame_buffers.hpp"
#include "rendering/avatar_animation.hpp"

namespace lasyn {

struct RenderResult {
  std::size_t frames = 0;
  int width = 0, height = 0, spp = 0;
  double fps = 0;
  std::size_t triangles = 0;
  double seconds_setup = 0;   // avatar, rig weights, scene
  double seconds_render = 0;  // deformation and ray tracing
  double seconds_film = 0;    // denoising and tone mapping
  double seconds_encode = 0;  // video encoding and image files
  std::uint64_t rays = 0;

  RenderResult& operator+=(const RenderResult& other);
};

// What becomes of each finished frame: its number, the raw buffers (AOVs) and the picture.
using FrameSink = std::function<void(std::size_t k, const FrameBuffers&, const Image8&)>;

// Renders frames first..last (inclusive) at `fps`, showing progress under `label`; the time
// `sink` takes counts as encoding. Adds the frames and timings (not the setup) to `result`.
void render_frames(const SceneDescription& scene, const AvatarAnimation& animation,
                   std::size_t first, std::size_t last, double fps, const std::string& label,
                   const FrameSink& sink, RenderResult& result);

std::string format_render_summary(const RenderResult& result);

}  // namespace lasyn
