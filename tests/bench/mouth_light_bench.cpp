// Light in the open mouth on the default scene, at its default size and samples per pixel, for
// today's integrator (0 bounces: direct light and ambient occlusion), the default (1 diffuse
// bounce on the mouth's materials) and two heavier settings (2 bounces on the mouth, 1 bounce
// everywhere):
//   cost        seconds per frame (render + denoise + tone map at the default spp, the mean of
//               3 renders) and the rays cast;
//   accuracy    against a many-bounce reference of the same frame by lasyn itself (8 bounces on
//               every material, not denoised): PSNR and SSIM of the whole frame, PSNR of the
//               mouth region (the pixels the region AOV calls the mouth: lips, teeth, gums,
//               tongue, cavity) and its mean luminance (linear Rec. 709);
//   noise       for 0 and 1 bounce, the whole frame's PSNR against its own converged render
//               (same setting, reference samples), as render_bench's quality table measures.
// Two frames: the first demo laugh where the jaw is lowest (render_bench's frame) and the jaw
// opened 1.5 cm through the rig (the chin, jaw and lower-lip markers down, as mouth_light_test
// opens it). LASYN_BENCH_REFERENCE_SPP sets the references' samples (default 256).
#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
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
#include "tests/support/open_mouth_frame.hpp"

namespace lasyn {
namespace {

namespace fs = std::filesystem;
using testing_support::jaw_open_frame;
using testing_support::masked_psnr;
using testing_support::mean_luminance;
using testing_support::mouth_pixels;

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

  // Render, denoise and tone map at the scene's samples, as a video frame costs.
  double seconds_per_frame(IndirectLight indirect) const {
    RendererOptions options = renderer_options(scene_);
    options.indirect = indirect;
    Renderer renderer(options, avatar_.mesh, avatar_.rig.vertex_regions());
    renderer.set_positions(frame_.positions);
    Stopwatch clock;
    for (int k = 1; k <= 3; ++k) {
      const FrameBuffers buffers = renderer.render(scene_.render.spp, k).buffers;
      tone_map(denoise(buffers), buffers.width, buffers.height, scene_.render.exposure);
    }
    return clock.seconds() / 3;
  }

 private:
  const SceneDescription& scene_;
  const RiggedAvatar& avatar_;
  const Frame& frame_;
};

Frame widest_laugh_frame(const SceneDescription& scene,
                         const std::shared_ptr<const RiggedAvatar>& avatar) {
  const fs::path corpus = kDir / "corpus";
  if (!fs::exists(corpus / "corpus.json")) {
    DemoCorpusOptions options;
    options.utterances = 1;
    write_demo_corpus(corpus, options);
  }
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
  const std::vector<bool> mouth = mouth_pixels(reference.buffers);
  const std::size_t pixels = std::count(mouth.begin(), mouth.end(), true);
  const double reference_luminance = mean_luminance(reference.buffers, mouth);
  std::printf(
      "\n== %s: reference (%d bounces, all materials, %d spp) in %.0f s; %zu mouth pixels\n",
      frame.name.c_str(), kReference.bounces, reference_spp, reference_seconds, pixels);
  std::printf("  %-30s %9s %8s %8s %8s %9s %9s %9s\n", "integrator", "s/frame", "Mrays", "PSNR dB",
              "SSIM", "mouth dB", "mouth L", "own dB");
  bench::MarkdownTable table({"integrator", "s per frame", "Mrays", "whole frame PSNR dB",
                              "whole frame SSIM", "mouth PSNR dB", "mouth mean luminance",
                              "PSNR against its own reference dB"});
  for (const Setting& setting : kSettings) {
    const Finished image = renderer.render(setting.indirect, scene.render.spp, true);
    const double seconds = renderer.seconds_per_frame(setting.indirect);
    const double whole = psnr(image.image, reference.image);
    const double structure = ssim(image.image, reference.image);
    const double mouth_psnr = masked_psnr(image.image, reference.image, mouth);
    const double luminance = mean_luminance(image.buffers, mouth);
    std::string own = "";
    if (setting.indirect.bounces <= 1 && setting.indirect.materials == IndirectMaterials::Mouth) {
      own = fmt::format(
          "{:.2f}",
          psnr(image.image, renderer.render(setting.indirect, reference_spp, false).image));
    }
    std::printf("  %-30s %9.3f %8.2f %8.2f %8.4f %9.2f %9.4f %9s\n", setting.name, seconds,
                image.rays.total() / 1e6, whole, structure, mouth_psnr, luminance, own.c_str());
    table.row({setting.name, fmt::format("{:.3f}", seconds),
               fmt::format("{:.2f}", image.rays.total() / 1e6), fmt::format("{:.2f}", whole),
               fmt::format("{:.4f}", structure), fmt::format("{:.2f}", mouth_psnr),
               fmt::format("{:.4f}", luminance), own});
  }
  std::printf("  %-30s %9s %8.2f %8s %8s %9s %9.4f\n", "reference", "",
              reference.rays.total() / 1e6, "", "", "", reference_luminance);
  return fmt::format(
      "\n### {}\n\n{} mouth pixels; the reference's mouth mean luminance is {:.4f} ({:.0f} s to "
      "render, {:.0f} Mrays).\n\n{}",
      frame.name, pixels, reference_luminance, reference_seconds, reference.rays.total() / 1e6,
      table.str());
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
      "map, the mean of 3.\n",
      scene.render.width, scene.render.height, scene.render.spp, kReference.bounces, reference_spp);
  results += measure(scene, *avatar, widest_laugh_frame(scene, avatar), reference_spp);
  results += measure(scene, *avatar, jaw_open(*avatar), reference_spp);
  bench::write_markdown_section(results);
  return 0;
}
