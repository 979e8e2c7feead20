// Scene files: whatever parse_scene accepts must satisfy the invariants the renderer relies on.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "core/error.hpp"
#include "formats/scene_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  lasyn::SceneDescription scene;
  try {
    scene = lasyn::parse_scene(text, "scene.json", "scenes");
  } catch (const lasyn::Error&) {
    return 0;
  }
  const lasyn::SceneRender& render = scene.render;
  if (render.width % 2 != 0 || render.height % 2 != 0 || render.spp < 1 || !(render.fps > 0)) {
    std::abort();
  }
  if ((scene.camera.look_at - scene.camera.position).norm() == 0) std::abort();
  for (const lasyn::SceneLight& light : scene.lights) {
    if (!(light.width > 0) || !(light.height > 0) || light.intensity < 0) std::abort();
  }
  if (scene.avatar.kind == lasyn::SceneAvatar::Kind::Mesh && scene.avatar.mesh.empty())
    std::abort();
  return 0;
}
