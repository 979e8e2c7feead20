#include "rendering/avatar_frames.hpp"

#include <fmt/format.h>

#include <vector>

#include "core/progress.hpp"
#include "core/stopwatch.hpp"
#include "render/film/denoiser.hpp"
#include "render/film/tone_map.hpp"
#include "render/raytracer/renderer.hpp"
#include "rendering/scene_setup.hpp"

namespace lasyn {

RenderResult& RenderResult::operator+=(const RenderResult& o) {
  frames += o.frames;
  width = o.width;
  height = o.height;
  spp = o.spp;
  fps = o.fps;
  triangles = o.triangles;
  seconds_setup += o.seconds_setup;
  seconds_render += o.seconds_render;
  seconds_film += o.seconds_film;
  seconds_encode += o.seconds_encode;
  rays += o.rays;
  return *this;
}

void render_frames(const SceneDescription& scene, const AvatarAnimation& animation,
                   std::size_t first, std::size_t last, double fps, const std::string& label,
                   const FrameSink& sink, RenderResult& result) {
  Stopwatch setup_clock;
  Renderer renderer(renderer_options(scene), animation.avatar(), animation.rig().vertex_regions());
  const SceneRender& settings = scene.render;
  result.width = settings.width;
  result.height = settings.height;
  result.spp = settings.spp;
  result.fps = settings.fps;
  result.triangles = animation.avatar().triangle_count();
  result.seconds_setup += setup_clock.seconds();

  std::vector<Eigen::Vector3f> positions;
  Progress progress(label, last - first + 1);
  for (std::size_t k = first; k <= last; ++k) {
    Stopwatch render_clock;
    animation.positions(static_cast<double>(k) / fps, positions);
    renderer.set_positions(positions);
    const RenderedFrame frame = renderer.render(settings.spp, k);
    const FrameBuffers& buffers = frame.buffers;
    result.rays += frame.rays.total();
    result.seconds_render += render_clock.seconds();

    Stopwatch film_clock;
    const Image8 image = tone_map(settings.denoise ? denoise(buffers) : buffers.beauty,
                                  buffers.width, buffers.height, settings.exposure);
    result.seconds_film += film_clock.seconds();

    Stopwatch encode_clock;
    sink(k, buffers, image);
    result.seconds_encode += encode_clock.seconds();
    ++result.frames;
    progress.advance();
  }
}

std::string format_render_summary(const RenderResult& r) {
  const double total = r.seconds_setup + r.seconds_render + r.seconds_film + r.seconds_encode;
  const double per_frame =
      r.frames ? (r.seconds_render + r.seconds_film + r.seconds_encode) / r.frames : 0;
  return fmt::format(
      "rendered {} frames at {}x{}, {} spp, {} fps ({} triangles) in {:.1f} s: {:.2f} s per frame\n"
      "  setup {:.1f} s, ray tracing {:.1f} s ({:.2f} Mrays/s), denoise + tone map {:.1f} s, "
      "encoding {:.1f} s\n",
      r.frames, r.width, r.height, r.spp, r.fps, r.triangles, total, per_frame, r.seconds_setup,
      r.seconds_render, r.seconds_render > 0 ? r.rays / r.seconds_render / 1e6 : 0.0,
      r.seconds_film, r.seconds_encode);
}

}  // namespace lasyn
