#include "pipeline/render_job.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "avatar/scene_avatar.hpp"
#include "core/error.hpp"
#include "core/progress.hpp"
#include "core/stopwatch.hpp"
#include "face/face_bvh.hpp"
#include "face/head_pose_features.hpp"
#include "film/denoiser.hpp"
#include "film/exr_file.hpp"
#include "film/png_file.hpp"
#include "film/tone_map.hpp"
#include "formats/audio_file.hpp"
#include "formats/scene_file.hpp"
#include "formats/visual_model.hpp"
#include "raytracer/renderer.hpp"
#include "rig/blink_model.hpp"
#include "rig/face_rig.hpp"
#include "rig/motion_sampler.hpp"
#include "rig/retargeting.hpp"
#include "video/video_writer.hpp"

namespace lasyn {
namespace {

Eigen::Matrix3Xd as_points(const Eigen::VectorXd& markers) {
  return Eigen::Map<const Eigen::Matrix3Xd>(markers.data(), 3, kMarkerCount);
}

// The actor's rest: the neutral face (3 x 33) and the orientation the head is rendered
// relative to.
struct ActorRest {
  Eigen::Matrix3Xd neutral;
  Eigen::Matrix3d orientation;
};

ActorRest actor_rest(const std::filesystem::path& neutral, const FaceMotion& motion) {
  if (neutral.extension() == ".json") {
    const VisualModel model = read_visual_model(neutral);
    if (model.dimensions() != 3 * kMarkerCount) {
      throw Error(neutral.string(), "the visual model does not hold the 33 markers");
    }
    return {as_points(model.neutral), model.head_reference};
  }
  const Eigen::Matrix3d mean = mean_rotation(motion.head);
  if (neutral.empty()) return {as_points(motion.markers.row(0).transpose()), mean};
  const FaceMotion rest = read_face_motion(neutral);
  return {as_points(rest.markers.row(0).transpose()), mean};
}

Eigen::Vector3d mean_translation(const FaceMotion& motion) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const HeadPose& pose : motion.head) sum += pose.translation;
  return sum / static_cast<double>(motion.frames());
}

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
  const FaceMotion motion = read_face_motion(job.motion);
  const Audio audio = read_audio(job.audio);
  const ActorRest rest = actor_rest(job.neutral, motion);

  const AvatarMesh avatar =
      build_avatar(scene.avatar, job.scene.empty() ? "the built-in scene" : job.scene.string());
  const FaceRig rig(avatar);
  Eigen::Matrix3Xd avatar_neutral(3, kMarkerCount);
  for (int m = 0; m < kMarkerCount; ++m)
    avatar_neutral.col(m) = avatar.marker_position(m).cast<double>();
  const Retargeting retargeting(rest.neutral, avatar_neutral);
  const BlinkModel blinks(scene.blinks, audio.duration());
  Renderer renderer(scene, avatar, rig.vertex_regions());

  const VideoSettings video = video_settings(settings);
  const std::size_t total =
      static_cast<std::size_t>(VideoWriter::frames_for(audio.duration(), video));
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
  report.triangles = avatar.triangle_count();
  report.seconds_setup = setup_clock.seconds();

  const Eigen::Vector3d centre = mean_translation(motion);
  const double fps = static_cast<double>(video.fps_numerator) / video.fps_denominator;
  std::vector<Eigen::Vector3f> positions;
  Progress progress("rendering " + job.motion.filename().string(), last - first + 1);
  for (std::size_t k = first; k <= last; ++k) {
    Stopwatch render_clock;
    const double t = static_cast<double>(k) / fps;
    const FacePose pose = sample_motion(motion, t);
    RigFrame frame;
    frame.marker_offsets = retargeting.offsets(as_points(pose.markers));
    frame.blink_left = frame.blink_right = blinks.closure(t);
    frame.head.translation = pose.head.translation - centre;
    frame.head.rotation_deg =
        zxy_euler_degrees(rest.orientation.transpose() * pose.head.rotation());
    rig.deform(frame, positions);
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
