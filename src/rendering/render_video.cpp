#include "rendering/render_video.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/stopwatch.hpp"
#include "face/face_bvh.hpp"
#include "formats/audio_file.hpp"
#include "render/film/exr_file.hpp"
#include "render/film/png_file.hpp"
#include "render/video/video_writer.hpp"
#include "rendering/performance_export.hpp"

namespace lasyn {
namespace {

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

RenderResult render_video(const RenderOptions& options) {
  Stopwatch setup_clock;
  const SceneDescription scene = load_scene(options.scene, options.overrides);
  const Audio audio = read_audio(options.audio);
  const AvatarAnimation animation(rig_scene_avatar(scene, scene_name(options.scene)), scene.blinks,
                                  read_face_motion(options.motion), options.neutral,
                                  audio.duration());

  const VideoOptions video = video_options(scene.render);
  const std::size_t total = static_cast<std::size_t>(frames_for(audio.duration(), video));
  const std::size_t first = options.first_frame.value_or(0);
  const std::size_t last = std::min(options.last_frame.value_or(total - 1), total - 1);
  if (first > last) {
    throw Error(fmt::format("--frames {}:{} is outside the video's frames 0:{}", first,
                            options.last_frame.value_or(total - 1), total - 1));
  }
  if (!options.weights_csv.empty()) write_weights_csv(options.weights_csv, animation, video, total);
  if (!options.gltf.empty()) write_performance_gltf(options.gltf, animation, video, total);
  RenderResult result;
  if (options.out.empty() && options.png_dir.empty() && options.exr_dir.empty()) return result;
  std::optional<VideoWriter> writer;
  if (!options.out.empty())
    writer.emplace(options.out, video, audio_for_frames(audio, first, last, scene.render.fps));
  result.seconds_setup = setup_clock.seconds();

  const double fps = static_cast<double>(video.fps_numerator) / video.fps_denominator;
  const auto sink = [&](std::size_t k, const FrameBuffers& buffers, const Image8& image) {
    if (writer) writer->write_frame(image);
    if (!options.png_dir.empty()) write_png(frame_file(options.png_dir, k, "png"), image);
    if (!options.exr_dir.empty()) write_exr(frame_file(options.exr_dir, k, "exr"), buffers);
  };
  render_frames(scene, animation, first, last, fps,
                "rendering " + options.motion.filename().string(), sink, result);
  Stopwatch finish_clock;
  if (writer) writer->finish();
  result.seconds_encode += finish_clock.seconds();
  return result;
}

}  // namespace lasyn
