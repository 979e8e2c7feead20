#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>

namespace lasyn {

// `lasyn render`: a facial motion (corpus BVH, original or synthesized) and an audio track
// become a video of the scene's avatar laughing, with sound.
//
// Per video frame k (shown from t = k / fps): the avatar takes the motion's pose at t
// (avatar_animation.hpp), the ray tracer renders it, the denoiser and the filmic tone map make
// an sRGB picture, and the encoder muxes it with the audio. The video lasts as long as the audio.
struct RenderJob {
  std::filesystem::path motion, audio;
  std::filesystem::path scene;             // empty: the built-in defaults (scenes/default.json)
  std::filesystem::path out;               // MP4; empty: no video (PNG/EXR frames only)
  std::filesystem::path png_dir, exr_dir;  // empty: none
  std::filesystem::path neutral;           // the actor's neutral face (avatar_animation.hpp)
  // Overrides of the scene's render settings.
  std::optional<int> width, height, spp;
  std::optional<double> fps;
  // Only frames first..last (inclusive, video frame numbers); the video then holds those
  // frames and the matching stretch of audio.
  std::optional<std::size_t> first_frame, last_frame;
};

struct RenderReport {
  std::size_t frames = 0;
  int width = 0, height = 0, spp = 0;
  double fps = 0;
  std::size_t triangles = 0;
  double seconds_setup = 0;   // avatar, rig weights, scene
  double seconds_render = 0;  // deformation and ray tracing
  double seconds_film = 0;    // denoising and tone mapping
  double seconds_encode = 0;  // video encoding and image files
  std::uint64_t rays = 0;
};

RenderReport render_video(const RenderJob& job);
std::string format_render_report(const RenderReport& report);

}  // namespace lasyn
