// Speed and quality of the renderer on the default head, at the default scene's 640 x 480:
//   geometry update  Embree refit against a fast rebuild per frame (set_positions: deformed
//                    vertices, normals, BVH), and the render time that follows each;
//   ray throughput   Embree's raw throughput on the same BVH (raw_embree_rays.hpp) for each
//                    kind of ray the renderer casts: coherent camera rays (nearest hit), and
//                    incoherent rays leaving the skin in random outward directions as shadow
//                    rays (occlusion up to the lights, 100 cm), ambient rays (occlusion up to
//                    kAmbientDistance) and specular and indirect rays (nearest hit); against
//                    the renderer's effective rays per second. The time the renderer spends outside
//                    ray casting is its render time minus its rays costed at those raw rates;
//   quality          per samples-per-pixel setting, the time per frame (render + denoise + tone
//                    map) and PSNR / SSIM against a 1024-spp reference of the same frame;
//   a laugh          `render_video` of the first two seconds of a demo laugh (H.264 + AAC),
//                    at the scene's size and at half of it (the preview `lasyn run` renders),
//                    extrapolated to 10 s.
// It prints as it goes and writes the figures for tests/bench/RESULTS.md (bench_markdown.hpp).
// Setup, once into /tmp/lasyn_render_bench: a one-laugh demo corpus. LASYN_BENCH_REFERENCE_SPP
// lowers the reference (e.g. 256) for a quick look.
#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "bench_markdown.hpp"
#include "core/rng.hpp"
#include "core/stopwatch.hpp"
#include "corpus/demo/demo_corpus.hpp"
#include "face/face_bvh.hpp"
#include "formats/audio_file.hpp"
#include "render/film/denoiser.hpp"
#include "render/film/image_quality.hpp"
#include "render/film/tone_map.hpp"
#include "render/raytracer/camera.hpp"
#include "render/raytracer/integrator.hpp"
#include "render/raytracer/renderer.hpp"
#include "rendering/avatar_animation.hpp"
#include "rendering/render_video.hpp"
#include "rendering/scene_setup.hpp"
#include "tests/bench/raw_embree_rays.hpp"

namespace lasyn {
namespace {

namespace fs = std::filesystem;

const fs::path kDir = "/tmp/lasyn_render_bench";

struct Laugh {
  fs::path bvh, wav;
  double seconds;
};

Laugh demo_laugh() {
  const fs::path corpus = kDir / "corpus";
  if (!fs::exists(corpus / "corpus.json")) {
    DemoCorpusOptions options;
    options.utterances = 1;
    write_demo_corpus(corpus, options);
  }
  const std::string name = demo_utterance_name(0, 1);
  Laugh laugh{corpus / "bvh" / (name + ".bvh"), corpus / "wav" / (name + ".wav"), 0};
  laugh.seconds = read_audio_duration(laugh.wav);
  return laugh;
}

// The time the jaw is lowest: the frame where a laugh looks most unlike the rest pose.
double widest_mouth_seconds(const FaceMotion& motion) {
  const int chin = 3 * *marker_index("CHIN_C") + 1;
  Eigen::Index lowest = 0;
  motion.markers.col(chin).minCoeff(&lowest);
  return static_cast<double>(lowest) / motion.frame_rate;
}

Image8 finished(const FrameBuffers& frame, bool denoised) {
  return tone_map(denoised ? denoise(frame) : frame.beauty, frame.width, frame.height, 0.0);
}

// The markdown section, filled as the measurements go.
std::string& results() {
  static std::string text;
  return text;
}

void geometry_update(const SceneDescription& scene, const AvatarAnimation& animation,
                     double seconds) {
  std::printf("\n== geometry update per frame (%zu triangles), 25 frames of the laugh\n",
              animation.avatar().triangle_count());
  bench::MarkdownTable table({"update", "geometry update ms", "then render at 4 spp ms"});
  std::vector<Eigen::Vector3f> positions;
  for (const GeometryUpdate update : {GeometryUpdate::Refit, GeometryUpdate::Rebuild}) {
    RendererOptions options = renderer_options(scene);
    options.update = update;
    Renderer renderer(options, animation.avatar(), animation.rig().vertex_regions());
    double update_seconds = 0, render_seconds = 0;
    for (int k = 0; k < 25; ++k) {
      animation.positions(seconds * k / 25, positions);
      Stopwatch clock;
      renderer.set_positions(positions);
      update_seconds += clock.seconds();
      clock.restart();
      renderer.render(4, k);
      render_seconds += clock.seconds();
    }
    const char* name = update == GeometryUpdate::Refit ? "refit" : "rebuild";
    std::printf("  %-8s update %6.1f ms   then render at 4 spp %6.0f ms\n", name,
                update_seconds / 25 * 1e3, render_seconds / 25 * 1e3);
    table.row({name, fmt::format("{:.1f}", update_seconds / 25 * 1e3),
               fmt::format("{:.0f}", render_seconds / 25 * 1e3)});
  }
  results() += fmt::format(
      "\n### Geometry update per frame\n\n{} triangles, 25 frames of the laugh; the mean per "
      "frame.\n\n{}",
      animation.avatar().triangle_count(), table.str());
}

struct Rays {
  std::vector<Eigen::Vector3f> origins, directions;
};

Rays camera_rays(const SceneDescription& scene) {
  const PinholeCamera camera(renderer_options(scene).camera, scene.render.width,
                             scene.render.height);
  Rays rays;
  for (int y = 0; y < scene.render.height; ++y) {
    for (int x = 0; x < scene.render.width; ++x) {
      rays.origins.push_back(camera.origin());
      rays.directions.push_back(camera.direction(x + 0.5f, y + 0.5f));
    }
  }
  return rays;
}

// Rays leaving random skin points in random directions of the outer hemisphere, the way shadow
// and ambient rays leave a shaded point.
Rays incoherent_rays(const std::vector<Eigen::Vector3f>& positions, const AvatarMesh& mesh,
                     std::size_t count) {
  const std::vector<Eigen::Vector3f> normals = vertex_normals(positions, mesh.triangles);
  Rng rng(7);
  Rays rays;
  while (rays.origins.size() < count) {
    const std::size_t v = rng.integer(0, static_cast<int>(positions.size()) - 1);
    Eigen::Vector3f d(rng.normal(), rng.normal(), rng.normal());
    d.normalize();
    if (d.dot(normals[v]) < 0) d = -d;
    rays.origins.push_back(positions[v] + 1e-3f * normals[v]);
    rays.directions.push_back(d);
  }
  return rays;
}

double rays_per_second(const RawEmbreeRays& embree, const Rays& rays,
                       std::optional<float> occlusion_length = std::nullopt) {
  Stopwatch clock;
  embree.cast(rays.origins, rays.directions, occlusion_length);
  return rays.origins.size() / clock.seconds();
}

void ray_throughput(const SceneDescription& scene, const AvatarAnimation& animation,
                    const std::vector<Eigen::Vector3f>& positions) {
  Renderer renderer(renderer_options(scene), animation.avatar(), animation.rig().vertex_regions());
  renderer.set_positions(positions);
  const RawEmbreeRays embree(positions, animation.avatar().triangles);
  const double coherent = rays_per_second(embree, camera_rays(scene));
  const Rays scattered = incoherent_rays(positions, animation.avatar(), 2'000'000);
  const double incoherent = rays_per_second(embree, scattered);
  const double shadow = rays_per_second(embree, scattered, 100.0f);
  const double ambient = rays_per_second(embree, scattered, kAmbientDistance);
  Stopwatch clock;
  const RayCounts counts = renderer.render(scene.render.spp, 0).rays;
  const double seconds = clock.seconds();
  const double casting = counts.primary / coherent + counts.shadow / shadow +
                         counts.ambient / ambient +
                         (counts.specular + counts.indirect) / incoherent;
  std::printf("\n== ray throughput (Mrays/s, all cores)\n");
  std::printf(
      "  Embree raw: camera rays %.2f, incoherent nearest-hit %.2f, occlusion to 100 cm %.2f, "
      "occlusion to %.0f cm %.2f\n",
      coherent / 1e6, incoherent / 1e6, shadow / 1e6, kAmbientDistance, ambient / 1e6);
  std::printf(
      "  renderer at %d spp: %.3f s, %.2f Mrays cast (primary %.2f, shadow %.2f, "
      "ambient %.2f, specular %.2f, indirect %.2f): %.2f Mrays/s effective\n",
      scene.render.spp, seconds, counts.total() / 1e6, counts.primary / 1e6, counts.shadow / 1e6,
      counts.ambient / 1e6, counts.specular / 1e6, counts.indirect / 1e6,
      counts.total() / seconds / 1e6);
  std::printf(
      "  those rays cost %.3f s at the raw rates: %.0f %% of the time is outside ray "
      "casting\n",
      casting, 100 * std::max(0.0, 1 - casting / seconds));
  bench::MarkdownTable raw({"rays (Embree alone, same BVH, all cores)", "Mrays/s"});
  raw.row({"camera rays, nearest hit", fmt::format("{:.2f}", coherent / 1e6)});
  raw.row(
      {"incoherent rays leaving the skin, nearest hit", fmt::format("{:.2f}", incoherent / 1e6)});
  raw.row({"incoherent, occlusion to 100 cm (shadow)", fmt::format("{:.2f}", shadow / 1e6)});
  raw.row({fmt::format("incoherent, occlusion to {:.0f} cm (ambient)", kAmbientDistance),
           fmt::format("{:.2f}", ambient / 1e6)});
  results() += fmt::format(
      "\n### Ray throughput\n\n{}\nThe renderer at {} spp: {:.3f} s for {:.2f} Mrays (primary "
      "{:.2f}, shadow {:.2f}, ambient {:.2f}, specular {:.2f}, indirect {:.2f}), {:.2f} Mrays/s "
      "effective; those rays cost {:.3f} s at the raw rates, so {:.0f} % of its time is spent "
      "outside ray casting.\n",
      raw.str(), scene.render.spp, seconds, counts.total() / 1e6, counts.primary / 1e6,
      counts.shadow / 1e6, counts.ambient / 1e6, counts.specular / 1e6, counts.indirect / 1e6,
      counts.total() / seconds / 1e6, casting, 100 * std::max(0.0, 1 - casting / seconds));
}

void quality(const SceneDescription& scene, const AvatarAnimation& animation,
             const std::vector<Eigen::Vector3f>& positions) {
  Renderer renderer(renderer_options(scene), animation.avatar(), animation.rig().vertex_regions());
  renderer.set_positions(positions);
  const char* env = std::getenv("LASYN_BENCH_REFERENCE_SPP");
  const int reference_spp = env ? std::atoi(env) : 1024;
  Stopwatch clock;
  const Image8 reference = finished(renderer.render(reference_spp, 0).buffers, false);
  const double reference_seconds = clock.seconds();
  std::printf("\n== quality against %d spp (%.0f s to render) at %dx%d\n", reference_spp,
              reference_seconds, scene.render.width, scene.render.height);
  bench::MarkdownTable table({"spp", "denoised", "s per frame", "PSNR dB", "SSIM"});
  std::printf("  %5s %9s %10s %8s %7s\n", "spp", "denoised", "s/frame", "PSNR dB", "SSIM");
  for (const int spp : {1, 2, 4, 8, 16, 32}) {
    for (const bool denoised : {true, false}) {
      if (!denoised && spp != 16) continue;
      clock.restart();
      const Image8 image = finished(renderer.render(spp, 1).buffers, denoised);
      const double seconds = clock.seconds();
      const double p = psnr(image, reference), q = ssim(image, reference);
      std::printf("  %5d %9s %10.3f %8.2f %7.4f\n", spp, denoised ? "yes" : "no", seconds, p, q);
      table.row(
          {spp == scene.render.spp ? fmt::format("**{}** (default)", spp) : fmt::format("{}", spp),
           denoised ? "yes" : "no", fmt::format("{:.3f}", seconds), fmt::format("{:.2f}", p),
           fmt::format("{:.4f}", q)});
    }
  }
  results() += fmt::format(
      "\n### Quality against samples per pixel\n\nAgainst a {}-spp reference of the same frame "
      "({:.0f} s to render) at {} x {}; the time per frame includes the denoiser and the tone "
      "map.\n\n{}",
      reference_spp, reference_seconds, scene.render.width, scene.render.height, table.str());
}

// The first 2 s of the laugh through render_video at `scale` of the scene's size; adds a row
// to `table`.
void laugh_video(const Laugh& laugh, const SceneDescription& scene, int scale,
                 bench::MarkdownTable& table) {
  RenderOptions render;
  render.motion = laugh.bvh;
  render.audio = laugh.wav;
  render.out = kDir / "laugh.mp4";
  render.first_frame = 0;
  render.last_frame = 49;
  render.overrides.width = scene.render.width / scale;
  render.overrides.height = scene.render.height / scale;
  const RenderResult result = render_video(render);
  std::printf("\n== render_video, first 2 s of %s (%.1f s long), default scene at %dx%d\n%s",
              laugh.bvh.filename().c_str(), laugh.seconds, result.width, result.height,
              format_render_summary(result).c_str());
  const double per_frame =
      (result.seconds_render + result.seconds_film + result.seconds_encode) / result.frames;
  const double ten_seconds = (result.seconds_setup + 250 * per_frame) / 60;
  std::printf("  a 10 s laugh (250 frames): %.1f min\n", ten_seconds);
  const double frames = static_cast<double>(result.frames);
  table.row({fmt::format("{} x {}, {} spp", result.width, result.height, result.spp),
             fmt::format("{:.3f}", per_frame),
             fmt::format("{:.3f}", result.seconds_render / frames),
             fmt::format("{:.3f}", result.seconds_film / frames),
             fmt::format("{:.4f}", result.seconds_encode / frames),
             fmt::format("{:.1f}", result.seconds_setup), fmt::format("{:.1f}", ten_seconds)});
}

void laugh_videos(const Laugh& laugh, const SceneDescription& scene) {
  bench::MarkdownTable table({"size", "s per frame", "ray tracing", "denoise + tone map",
                              "encoding", "setup s", "a 10 s laugh, min"});
  laugh_video(laugh, scene, 1, table);
  laugh_video(laugh, scene, 2, table);
  results() += fmt::format(
      "\n### A laugh through `render_video`\n\nThe first 2 s (50 frames at 25 fps) of `{}` "
      "({:.1f} s long), default scene, H.264 + AAC; seconds per frame, and the setup (avatar, "
      "rig weights, scene) once per render; a 10 s laugh is the setup plus 250 frames.\n\n{}",
      laugh.bvh.filename().string(), laugh.seconds, table.str());
}

}  // namespace
}  // namespace lasyn

int main() {
  using namespace lasyn;
  const Laugh laugh = demo_laugh();
  const SceneDescription scene = parse_scene("{}", "the built-in scene", ".");
  const FaceMotion motion = read_face_motion(laugh.bvh);
  const double widest = widest_mouth_seconds(motion);
  Stopwatch setup;
  const AvatarAnimation animation(rig_scene_avatar(scene, "the built-in scene"), scene.blinks,
                                  motion, "", laugh.seconds);
  const double setup_seconds = setup.seconds();
  std::printf("avatar and rig built in %.2f s; the frame measured is t = %.2f s (jaw lowest)\n",
              setup_seconds, widest);
  std::vector<Eigen::Vector3f> positions;
  animation.positions(widest, positions);
  results() = fmt::format(
      "## render_bench: the renderer on the default head\n\nThe default scene ({} x {}, {} "
      "spp, the default head), the frame of the first demo laugh where the jaw is lowest (t = "
      "{:.2f} s); avatar and rig built in {:.2f} s.\n",
      scene.render.width, scene.render.height, scene.render.spp, widest, setup_seconds);
  geometry_update(scene, animation, laugh.seconds);
  ray_throughput(scene, animation, positions);
  quality(scene, animation, positions);
  laugh_videos(laugh, scene);
  bench::write_markdown_section(results());
  return 0;
}
