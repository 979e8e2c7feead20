// Light in the open mouth on the default scene, at its default size and samples per pixel, for
// today's integrator (0 bounces: direct light and ambient occlusion), the default (1 diffuse
// bounce on the mouth's materials) and two heavier settings (2 bounces on the mouth, 1 bounce
// everywhere):
//   cost        seconds per frame (render + denoise + tone map at the default spp, the fastest
//               of 3 rounds over the settings) and the rays cast;
//   accuracy    against a many-bounce reference of the same frame by lasyn itself (8 bounces on
//               every material, not denoised): PSNR and SSIM of the whole frame; PSNR and
//               mean luminance (linear Rec. 709) of the mouth region (the pixels the region
//               AOV calls the mouth: the lips, the skin nearest the mouth markers and the
//               inside) and of the inside of the mouth alone (teeth, gums, tongue, cavity);
//   noise       the whole frame's PSNR against the setting's own converged render (the
//               reference's samples, not denoised), as render_bench's quality table measures,
//               and the inside of the mouth's mean luminance in that converged render (the
//               denoised one's differs from it by the denoiser's bias and the noise).
// Two frames: the first demo laugh where the jaw is lowest (render_bench's frame) and the jaw
// opened 1.5 cm through the rig (the chin, jaw and lower-lip markers down, as mouth_light_test
// opens it). LASYN_BENCH_REFERENCE_SPP sets the references' samples (default 256).
#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "bench_markdown.hpp"
#include "core/stopwatch.hpp"
#include "corpus/demo/demo_corpus.hpp"
#include "face/face_bvh.hpp"
#include "formats/audio_file.hpp"
#include "render/film/denoiser.hpp"
#include "render/film/image_quality.hpp"
#include "render/film/tone_map.hpp"
#include "render/raytracer/renderer.hpp"
#include "rendering/avatar_animation.hpp"
#include "rendering/scene_setup.hpp"
#include "tests/bench/bench_corpus.hpp"
#include "tests/integration/open_mouth_frame.hpp"

namespace lasyn {
namespace {

namespace fs = std::filesystem;
using mouth_light::jaw_open_frame;
using mouth_light::masked_psnr;
using mouth_light::mean_luminance;
using mouth_light::mouth_inside_regions;
using mouth_light::mouth_pixels;

const fs::path kDir = "/tmp/lasyn_mouth_light_bench";

struct Setting {
  const char* name;
  IndirectLight indirect;
};
const Setting kSettings[] = {{"0 bounces (before)", {0, IndirectMaterials::Mouth}},
                             {"**1 bounce, mouth** (default)", {1, IndirectMaterials::Mouth}},
                             {"2 bounces, mouth", {2, IndirectMaterials::Mouth}},
                             {"1 bounce, all", {1, IndirectMaterials::All}}};
constexpr IndirectLight kReference{8, IndirectMaterials::All};

struct Frame {
  std::string name;
  std::vector<Eigen::Vector3f> positions;
};

struct Finished {
  FrameBuffers buffers;
  Image8 image;
  RayCounts rays;
};

class FrameRenderer {
 public:
  FrameRenderer(const SceneDescription& scene, const RiggedAvatar& avatar, const Frame& frame)
      : scene_(scene), avatar_(avatar), frame_(frame) {}

  Finished render(IndirectLight indirect, int spp, bool denoised) const {
    RendererOptions options = renderer_options(scene_);
    options.indirect = indirect;
    Renderer renderer(options, avatar_.mesh, avatar_.rig.vertex_regions());
    renderer.set_positions(frame_.positions);
    RenderedFrame rendered = renderer.render(spp, 0);
    Finished out{std::move(rendered.buffers), {}, rendered.rays};
    if (denoised) out.buffers.beauty = denoise(out.buffers);
    out.image =
        tone_map(out.buffers.beauty, out.buffers.width, out.buffers.height, scene_.render.exposure);
    return out;
  }

  // The pixels that look into the mouth (teeth, gums, tongue, cavity).
  std::vector<bool> inside() const {
    RendererOptions options = renderer_options(scene_);
    options.indirect.bounces = 0;
    Renderer renderer(options, avatar_.mesh, mouth_inside_regions(avatar_.mesh));
    renderer.set_positions(frame_.positions);
    return mouth_pixels(renderer.render(16, 0).buffers);
  }

  // Render, denoise and tone map at the scene's samples, as a video frame costs: per setting
  // the fastest of 3 rounds, each round rendering every setting once, so that what else runs
  // on the machine weighs on all settings alike.
  std::vector<double> seconds_per_frame() const {
    std::vector<std::unique_ptr<Renderer>> renderers;
    for (const Setting& setting : kSettings) {
      RendererOptions options = renderer_options(scene_);
      options.indirect = setting.indirect;
      renderers.push_back(
          std::make_unique<Renderer>(options, avatar_.mesh, avatar_.rig.vertex_regions()));
      renderers.back()->set_positions(frame_.positions);
    }
    std::vector<double> fastest(renderers.size(), 1e30);
    for (int round = 1; round <= 3; ++round) {
      for (std::size_t k = 0; k < renderers.size(); ++k) {
        Stopwatch clock;
        const FrameBuffers buffers = renderers[k]->render(scene_.render.spp, round).buffers;
        tone_map(denoise(buffers), buffers.width, buffers.height, scene_.render.exposure);
        fastest[k] = std::min(fastest[k], clock.seconds());
      }
    }
    return fastest;
  }

 private:
  const SceneDescription& scene_;
  const RiggedAvatar& avatar_;
  const Frame& frame_;
};

Frame widest_laugh_frame(const SceneDescription& scene,
                         const std::shared_ptr<const RiggedAvatar>& avatar) {
  const fs::path corpus = kDir / "corpus";
  DemoCorpusOptions options;
  options.utterances = 1;
  ensure_demo_corpus(corpus, options);
  const std::string name = demo_utterance_name(0, 1);
  const fs::path bvh = corpus / "bvh" / (name + ".bvh"), wav = corpus / "wav" / (name + ".wav");
  const FaceMotion motion = read_face_motion(bvh);
  Eigen::Index lowest = 0;
  motion.markers.col(3 * *marker_index("CHIN_C") + 1).minCoeff(&lowest);
  const double t = static_cast<double>(lowest) / motion.frame_rate;
  const AvatarAnimation animation(avatar, scene.blinks, motion, "", read_audio_duration(wav));
  Frame frame{fmt::format("`{}` at t = {:.2f} s, the jaw lowest", bvh.filename().string(), t), {}};
  animation.positions(t, frame.positions);
  return frame;
}

Frame jaw_open(const RiggedAvatar& avatar) {
  Frame frame{"the jaw opened 1.5 cm through the rig", {}};
  avatar.rig.deform(jaw_open_frame(1.5), frame.positions);
  return frame;
}

std::string measure(const SceneDescription& scene, const RiggedAvatar& avatar, const Frame& frame,
                    int reference_spp) {
  const FrameRenderer renderer(scene, avatar, frame);
  Stopwatch clock;
  const Finished reference = renderer.render(kReference, reference_spp, false);
  const double reference_seconds = clock.seconds();
  const std::vector<bool> region = mouth_pixels(reference.buffers), inside = renderer.inside();
  const std::size_t region_pixels = std::count(region.begin(), region.end(), true);
  const std::size_t inside_pixels = std::count(inside.begin(), inside.end(), true);
  std::printf(
      "\n== %s: reference (%d bounces, all materials, %d spp) in %.0f s; mouth region %zu "
      "pixels, inside the mouth %zu\n",
      frame.name.c_str(), kReference.bounces, reference_spp, reference_seconds, region_pixels,
      inside_pixels);
  std::printf("  %-30s %8s %7s %8s %7s %9s %8s %9s %8s %8s %7s\n", "integrator", "s/frame", "Mrays",
              "PSNR dB", "SSIM", "mouth dB", "mouth L", "inside dB", "inside L", "conv. L",
              "own dB");
  bench::MarkdownTable table({"integrator", "s per frame", "Mrays", "whole frame PSNR dB",
                              "whole frame SSIM", "mouth region PSNR dB", "mouth region luminance",
                              "inside PSNR dB", "inside luminance", "inside luminance, converged",
                              "whole frame PSNR against its own "
                              "converged render dB"});
  const std::vector<double> seconds = renderer.seconds_per_frame();
  for (std::size_t k = 0; k < std::size(kSettings); ++k) {
    const Setting& setting = kSettings[k];
    const Finished image = renderer.render(setting.indirect, scene.render.spp, true);
    const Finished converged = renderer.render(setting.indirect, reference_spp, false);
    const double whole = psnr(image.image, reference.image);
    const double structure = ssim(image.image, reference.image);
    const double region_psnr = masked_psnr(image.image, reference.image, region);
    const double region_luminance = mean_luminance(image.buffers, region);
    const double inside_psnr = masked_psnr(image.image, reference.image, inside);
    const double inside_luminance = mean_luminance(image.buffers, inside);
    const double inside_converged = mean_luminance(converged.buffers, inside);
    const double own = psnr(image.image, converged.image);
    std::printf("  %-30s %8.3f %7.2f %8.2f %7.4f %9.2f %8.4f %9.2f %8.4f %8.4f %7.2f\n",
                setting.name, seconds[k], image.rays.total() / 1e6, whole, structure, region_psnr,
                region_luminance, inside_psnr, inside_luminance, inside_converged, own);
    table.row({setting.name, fmt::format("{:.3f}", seconds[k]),
               fmt::format("{:.2f}", image.rays.total() / 1e6), fmt::format("{:.2f}", whole),
               fmt::format("{:.4f}", structure), fmt::format("{:.2f}", region_psnr),
               fmt::format("{:.4f}", region_luminance), fmt::format("{:.2f}", inside_psnr),
               fmt::format("{:.4f}", inside_luminance), fmt::format("{:.4f}", inside_converged),
               fmt::format("{:.2f}", own)});
  }
  const double reference_region = mean_luminance(reference.buffers, region);
  const double reference_inside = mean_luminance(reference.buffers, inside);
  std::printf("  %-30s %8s %7.2f %8s %7s %9s %8.4f %9s %8.4f %8.4f\n", "reference", "",
              reference.rays.total() / 1e6, "", "", "", reference_region, "", reference_inside,
              reference_inside);
  return fmt::format(
      "\n### {}\n\nThe mouth region (the region AOV's mouth: lips, the skin nearest the mouth "
      "markers, and the inside) is {} pixels, the inside of the mouth (teeth, gums, tongue, "
      "cavity) {}; in the reference their mean luminance is {:.4f} and {:.4f} ({:.0f} s to "
      "render, {:.0f} Mrays).\n\n{}",
      frame.name, region_pixels, inside_pixels, reference_region, reference_inside,
      reference_seconds, reference.rays.total() / 1e6, table.str());
}

}  // namespace
}  // namespace lasyn

int main() {
  using namespace lasyn;
  const char* env = std::getenv("LASYN_BENCH_REFERENCE_SPP");
  const int reference_spp = env ? std::atoi(env) : 256;
  const SceneDescription scene = parse_scene("{}", "the built-in scene", ".");
  const auto avatar = rig_scene_avatar(scene, "the built-in scene");
  std::string results = fmt::format(
      "## mouth_light_bench: light in the open mouth\n\nThe default scene ({} x {}, {} spp, "
      "denoised); each integrator against a reference of the same frame with {} bounces on "
      "every material at {} spp, not denoised; seconds per frame are render + denoise + tone "
      "map, the fastest of 3 rounds over the settings; luminance is linear Rec. 709.\n",
      scene.render.width, scene.render.height, scene.render.spp, kReference.bounces, reference_spp);
  results += measure(scene, *avatar, widest_laugh_frame(scene, avatar), reference_spp);
  results += measure(scene, *avatar, jaw_open(*avatar), reference_spp);
  bench::write_markdown_section(results);
  return 0;
}
