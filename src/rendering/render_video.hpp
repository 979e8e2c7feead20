#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>

#include "rendering/avatar_frames.hpp"
#include "rendering/scene_setup.hpp"

namespace lasyn {

// `lasyn render`: a facial motion (corpus BVH, original or synthesized) and an audio track
// become a video of the scene's avatar laughing, with sound (avatar_frames.hpp renders the
// frames). The video lasts as long as the audio.
struct RenderOptions {
  std::filesystem::path motion, audio;
  std::filesystem::path scene;             // empty: the built-in defaults (scenes/default.json)
  std::filesystem::path out;               // MP4; empty: no video (PNG/EXR frames only)
  std::filesystem::path png_dir, exr_dir;  // empty: none
  std::filesystem::path neutral;           // the actor's neutral face (avatar_animation.hpp)
  // The expression weights and head pose of every video frame as a Live Link Face CSV, and
  // the head and its performance as an animated glTF (performance_export.hpp); empty: none.
  std::filesystem::path weights_csv, gltf;
  RenderOverrides overrides;  // of the scene's render settings
  // Only frames first..last (inclusive, video frame numbers); the video then holds those
  // frames and the matching stretch of audio.
  std::optional<std::size_t> first_frame, last_frame;
};

RenderResult render_video(const RenderOptions& options);

}  // namespace lasyn
