#include "pipeline/render_job.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/progress.hpp"
#include "core/stopwatch.hpp"
#include "face/face_bvh.hpp"
#include "film/denoiser.hpp"
#include "film/exr_file.hpp"
#include "film/png_file.hpp"
#include "film/tone_map.hpp"
#include "formats/audio_file.hpp"
#include "formats/scene_file.hpp"
#include "pipeline/avatar_animation.hpp"
#include "raytracer/renderer.hpp"
#include "video/video_writer.hpp"

namespace lasyn {
namespace {

SceneDescription job_scene(const RenderJob& job) {
  SceneDescription scene =
      job.scene.empty() ? parse_scene("{}", "the built-in scene", ".") : read_scene(job.scene);
  SceneRender& render = scene.render;
  render.width = job.width.value_or(render.width);
  render.height = job.height.value_or(render.height);
  render.spp = job.spp.value_or(render.spp);
  render.fps = job.fps.value_or(render.fps);
  if (render.width % 2 != 0 || render.height % 2 != 0 || render.width < 16 || render.height < 16)
    throw Error(fmt::format("--width and --height must be even and at least 16, not {}x{}",
                            render.width, render.height));
  if (render.spp < 1) throw Error("--spp must be at least 1");
  if (!(render.fps > 0 && render.fps <= 240)) throw Error("--fps must be in (0, 240]");
  return scene;
}

VideoSettings video_settings(const SceneRender& render) {
  VideoSettings settings;
  settings.width = render.width;
  settings.height = render.height;
  // Rates such as 29.97 become 30000/1001.
  settings.fps_denominator = render.fps == std::round(render.fps) ? 1 : 1001;
  settings.fps_numerator = static_cast<int>(std::lround(render.fps * settings.fps_denominator));
  settings.crf = render.crf;
  settings.preset = render.preset;
  settings.audio_bitrate = render.audio_bitrate;
  return settings;
}

// The stretch of audio under frames [first, last].
Audio audio_for_frames(const Audio& audio, std::size_t first, std::size_t last, double fps) {
  const auto sample = [&](std::size_t frame) {
    return std::min(audio.samples.size(),
                    static_cast<std::size_t>(std::llround(frame / fps * audio.sample_rate)));
  };
  Audio part;
  part.sample_rate = audio.sample_rate;
  part.samples.assign(audio.samples.begin() + sample(first),
                      audio.samples.begin() + sample(last + 1));
  return part;
}

std::string frame_file(const std::filesystem::path& dir, std::size_t frame, const char* ext) {
  return (dir / fmt::format("frame_{:05d}.{}", frame, ext)).string();
}

}  // namespace

RenderReport render_video(const RenderJob& job) {
  Stopwatch setup_clock;
  const SceneDescription scene = job_scene(job);
  const SceneRender& settings = scene.render;
  const Audio audio = read_audio(job.audio);
  const AvatarAnimation animation(scene,
                                  job.scene.empty() ? "the built-in scene" : job.scene.string(),
                                  read_face_motion(job.motion), job.neutral, audio.duration());
  Renderer renderer(scene, animation.avatar(), animation.rig().vertex_regions());

  const VideoSettings video = video_settings(settings);
  const std::size_t total =
      static_cast<std::size_t>(frames_for(audio.duration(), video));
  const std::size_t first = job.first_frame.value_or(0);
  const std::size_t last = std::min(job.last_frame.value_or(total - 1), total - 1);
  if (first > last) {
    throw Error(fmt::format("--frames {}:{} is outside the video's frames 0:{}", first,
                            job.last_frame.value_or(total - 1), total - 1));
  }
  std::optional<VideoWriter> writer;
  if (!job.out.empty())
    writer.emplace(job.out, video, audio_for_frames(audio, first, last, settings.fps));

  RenderReport report;
  report.width = settings.width;
  report.height = settings.height;
  report.spp = settings.spp;
  report.fps = settings.fps;
  report.triangles = animation.avatar().triangle_count();
  report.seconds_setup = setup_clock.seconds();

  const double fps = static_cast<double>(video.fps_numerator) / video.fps_denominator;
  std::vector<Eigen::Vector3f> positions;
  Progress progress("rendering " + job.motion.filename().string(), last - first + 1);
  for (std::size_t k = first; k <= last; ++k) {
    Stopwatch render_clock;
    const double t = static_cast<double>(k) / fps;
    animation.positions(t, positions);
    renderer.set_positions(positions);
    const FrameBuffers buffers = renderer.render(settings.spp, k);
    report.rays += renderer.last_ray_counts().total();
    report.seconds_render += render_clock.seconds();

    Stopwatch film_clock;
    const Image8 image = tone_map(settings.denoise ? denoise(buffers) : buffers.beauty,
                                  buffers.width, buffers.height, settings.exposure);
    report.seconds_film += film_clock.seconds();

    Stopwatch encode_clock;
    if (writer) writer->write_frame(image);
    if (!job.png_dir.empty()) write_png(frame_file(job.png_dir, k, "png"), image);
    if (!job.exr_dir.empty()) write_exr(frame_file(job.exr_dir, k, "exr"), buffers);
    report.seconds_encode += encode_clock.seconds();
    ++report.frames;
    progress.advance();
  }
  Stopwatch finish_clock;
  if (writer) writer->finish();
  report.seconds_encode += finish_clock.seconds();
  return report;
}

std::string format_render_report(const RenderReport& r) {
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
