#include "cli/render_command.hpp"

#include <cstdio>
#include <memory>
#include <regex>

#include "cli/render_flags.hpp"
#include "cli/threads_flag.hpp"
#include "core/parallel.hpp"
#include "rendering/render_video.hpp"

namespace lasyn {
namespace {

struct RenderArguments {
  RenderOptions options;
  std::string frames;
  unsigned threads = 0;
};

// "A:B" (inclusive), "A:" (to the end) or "A" (one frame).
void parse_frames(const std::string& text, RenderOptions& options) {
  static const std::regex pattern(R"((\d+)(:(\d*))?)");
  std::smatch match;
  if (!std::regex_match(text, match, pattern)) {
    throw CLI::ValidationError("--frames",
                               "expected A:B, A: or A (video frame numbers), not " + text);
  }
  options.first_frame = std::stoull(match[1]);
  if (!match[2].matched) {
    options.last_frame = options.first_frame;
  } else if (match[3].length() > 0) {
    options.last_frame = std::stoull(match[3]);
  }
}

void run(RenderArguments& a) {
  const RenderOptions& o = a.options;
  if (o.out.empty() && o.png_dir.empty() && o.exr_dir.empty() && o.weights_csv.empty() &&
      o.gltf.empty()) {
    throw CLI::ValidationError(
        "render", "give --out V.mp4, --png DIR, --exr DIR, --weights-csv F.csv or --gltf F.glb");
  }
  if (!a.frames.empty()) parse_frames(a.frames, a.options);
  const ThreadLimit limit(a.threads);
  const RenderResult result = render_video(a.options);
  std::fputs(format_render_summary(result).c_str(), stdout);
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto args = std::make_shared<RenderArguments>();
  RenderOptions& options = args->options;
  CLI::App* render = app.add_subcommand(
      "render", "Render the avatar performing a facial motion, with its audio, into an MP4 video");
  render->add_option("--motion", options.motion, "Facial motion capture (corpus BVH layout)")
      ->required();
  render->add_option("--audio", options.audio, "Audio track (WAV or any format libsndfile reads)")
      ->required();
  render->add_option("--scene", options.scene,
                     "Scene file (default: the built-in scene, as scenes/default.json)");
  render->add_option("--out", options.out, "MP4 file to write (H.264 + AAC)");
  render->add_option("--png", options.png_dir, "Also write every frame as DIR/frame_NNNNN.png");
  render->add_option("--exr", options.exr_dir,
                     "Also write every frame's AOVs (beauty, albedo, normal, depth, region) as "
                     "DIR/frame_NNNNN.exr");
  render->add_option("--neutral", options.neutral,
                     "The actor's neutral face: WORK/visual/model.json or a BVH (first frame); "
                     "default: the motion's first frame");
  render->add_option("--weights-csv", options.weights_csv,
                     "Also write every video frame's expression weights and head angles as a Live "
                     "Link Face CSV (a head with expression shapes)");
  render->add_option("--gltf", options.gltf,
                     "Also write the head and its performance as an animated glTF binary (.glb: "
                     "morph weights over time, the head's rotation on its node)");
  add_render_overrides(*render, options.overrides);
  render->add_option("--frames", args->frames,
                     "Only video frames A to B (inclusive), e.g. 0:24, 100: or 50");
  add_threads_option(*render, args->threads);
  render->callback([args] { run(*args); });
}

}  // namespace lasyn
