#include "rendering/scene_setup.hpp"

#include <fmt/format.h>

#include "core/error.hpp"

namespace lasyn {

SceneDescription load_scene(const std::filesystem::path& path, const RenderOverrides& overrides) {
  SceneDescription scene =
      path.empty() ? parse_scene("{}", scene_name(path), ".") : read_scene(path);
  SceneRender& render = scene.render;
  render.width = overrides.width.value_or(render.width);
  render.height = overrides.height.value_or(render.height);
  render.spp = overrides.spp.value_or(render.spp);
  render.fps = overrides.fps.value_or(render.fps);
  if (render.width % 2 != 0 || render.height % 2 != 0 || render.width < 16 || render.height < 16)
    throw Error(fmt::format("--width and --height must be even and at least 16, not {}x{}",
                            render.width, render.height));
  if (render.spp < 1) throw Error("--spp must be at least 1");
  if (!(render.fps > 0 && render.fps <= 240)) throw Error("--fps must be in (0, 240]");
  return scene;
}

std::string scene_name(const std::filesystem::path& scene) {
  return scene.empty() ? "the built-in scene" : scene.string();
}

VideoOptions video_options(const SceneRender& render) {
  VideoOptions video;
  video.width = render.width;
  video.height = render.height;
  set_frame_rate(video, render.fps);
  video.crf = render.crf;
  video.preset = render.preset;
  video.audio_bitrate = render.audio_bitrate;
  return video;
}

RendererOptions renderer_options(const SceneDescription& scene) {
  RendererOptions r;
  r.width = scene.render.width;
  r.height = scene.render.height;
  r.seed = scene.render.seed;
  r.camera = {scene.camera.position, scene.camera.look_at, scene.camera.up,
              scene.camera.vertical_fov_deg};
  for (const SceneLight& l : scene.lights)
    r.lights.push_back({l.name, l.position, l.look_at, l.width, l.height, l.color, l.intensity});
  r.background = scene.background;
  r.environment = scene.environment;
  r.indirect.bounces = scene.render.indirect_bounces;
  r.indirect.materials = scene.render.indirect_materials == SceneRender::IndirectMaterials::All
                             ? IndirectMaterials::All
                             : IndirectMaterials::Mouth;
  return r;
}

}  // namespace lasyn
