#pragma once

// The scene a render uses, with the command line's overrides of its render settings, and what
// follows from it for the parts that render (pbrt's Create pattern: the scene file is read in
// formats/, each part gets its own options here, and no part knows the file format); shared by
// `lasyn render` and `lasyn stimuli`.
#include <filesystem>
#include <optional>
#include <string>

#include "formats/scene_file.hpp"
#include "render/raytracer/renderer.hpp"
#include "render/video/video_options.hpp"

namespace lasyn {

struct RenderOverrides {
  std::optional<int> width, height, spp;
  std::optional<double> fps;
};

// `scene` empty: the built-in defaults (scenes/default.json). Throws Error for a bad scene
// file or an override out of range (odd or tiny size, spp < 1, fps outside (0, 240]).
SceneDescription load_scene(const std::filesystem::path& scene, const RenderOverrides& overrides);
std::string scene_name(const std::filesystem::path& scene);  // for messages

// The encoder's options; rates such as 29.97 become 30000/1001.
VideoOptions video_options(const SceneRender& render);
// The ray tracer's options: image, camera, lights, sky, background, bounced light, seed.
RendererOptions renderer_options(const SceneDescription& scene);

}  // namespace lasyn
