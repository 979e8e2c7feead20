// `lasyn render` end to end: a motion and an audio track become a playable MP4 whose picture is
// in sync with its sound, checked from the decoded file with FFmpeg's own tools.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/files.hpp"
#include "face/face_bvh.hpp"
#include "face/marker_set.hpp"
#include "formats/audio_file.hpp"
#include "render/film/png_file.hpp"
#include "tests/support/command.hpp"
#include "tests/support/ffmpeg_reader.hpp"
#include "tests/support/ffprobe.hpp"
#include "tests/support/ict_facekit_scene.hpp"
#include "tests/support/jaw_drop.hpp"
#include "tests/support/lasyn_program.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {

using namespace testing_support;

constexpr int kWidth = 96, kHeight = 72;
constexpr double kEventSeconds = 1.0;

// Two seconds at rest, except that the jaw drops 2 cm at exactly kEventSeconds, while a click
// sounds at the same instant: the picture and the sound each have one known event.
FaceMotion jaw_drop_motion() { return testing_support::jaw_drop_motion(2.0, kEventSeconds); }

Audio click_audio() {
  Audio audio;
  audio.sample_rate = 16000;
  audio.samples.assign(32000, 0.0f);
  for (int n = 0; n < 80; ++n) audio.samples[16000 + n] = n % 2 ? -0.8f : 0.8f;
  return audio;
}

// The decoded pictures as 8-bit grey frames.
std::vector<std::vector<std::uint8_t>> decoded_frames(const fs::path& file, int w, int h) {
  const std::string bytes = ffmpeg_pictures(file, "gray");
  std::vector<std::vector<std::uint8_t>> frames;
  const std::size_t size = static_cast<std::size_t>(w) * h;
  for (std::size_t at = 0; at + size <= bytes.size(); at += size)
    frames.emplace_back(bytes.begin() + at, bytes.begin() + at + size);
  return frames;
}

double mean_difference(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  double sum = 0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += std::abs(int(a[i]) - int(b[i]));
  return sum / a.size();
}

class Render : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir("render");
    write_face_motion(*dir_ / "jaw.bvh", jaw_drop_motion());
    write_wav16(*dir_ / "click.wav", click_audio());
    // No blinks: the only change in the picture must be the jaw's.
    write_file(*dir_ / "scene.json", R"({"blinks": {"enabled": false}})");
  }
  static void TearDownTestSuite() { delete dir_; }

  static std::string render_args(const std::string& extra,
                                 const std::string& scene = "scene.json") {
    return "render --motion " + (*dir_ / "jaw.bvh").string() + " --audio " +
           (*dir_ / "click.wav").string() + " --scene " + (*dir_ / scene).string() + " --width " +
           std::to_string(kWidth) + " --height " + std::to_string(kHeight) + " --spp 16 " + extra;
  }

  static ScratchDir* dir_;
};
ScratchDir* Render::dir_ = nullptr;

TEST_F(Render, WritesAPlayableH264AacMp4AsLongAsTheAudioInSync) {
  if (oracle_missing(missing_programs({"ffmpeg", "ffprobe"}))) return;
  const fs::path video = *dir_ / "jaw.mp4";
  const CommandResult r = run_command(lasyn_command(render_args("--out " + video.string())));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, ::testing::HasSubstr("rendered 50 frames"));

  const MediaProbe p = probe_media(video);
  EXPECT_EQ(p.video["codec_name"], "h264");
  EXPECT_EQ(p.video["pix_fmt"], "yuv420p");
  EXPECT_EQ(p.video["color_space"], "bt709");
  EXPECT_EQ(p.video["color_primaries"], "bt709");
  EXPECT_EQ(p.video["color_transfer"], "bt709");
  EXPECT_EQ(p.video["width"], kWidth);
  EXPECT_EQ(p.video["r_frame_rate"], "25/1");
  EXPECT_EQ(p.audio["codec_name"], "aac");
  // The picture lasts as long as the sound, to within a frame.
  const double video_seconds = std::stod(p.video["duration"].get<std::string>());
  EXPECT_NEAR(video_seconds, 2.0, 1.0 / 25);
  EXPECT_NEAR(std::stod(p.audio["duration"].get<std::string>()), 2.0, 1.0 / 25);

  // Sync, from the decoded file: the biggest change from one frame to the next (the rest is
  // sampling noise) is the jaw drop, and it is the frame shown at the click.
  const auto frames = decoded_frames(video, kWidth, kHeight);
  ASSERT_EQ(frames.size(), 50u);
  std::vector<double> change(frames.size(), 0.0);
  for (std::size_t k = 1; k < frames.size(); ++k)
    change[k] = mean_difference(frames[k], frames[k - 1]);
  const std::size_t changed = std::max_element(change.begin(), change.end()) - change.begin();
  EXPECT_EQ(changed, 25u) << "the jaw drop should first show at t = 1.00 s";
  std::sort(change.begin(), change.end());
  EXPECT_GT(change.back(), 3 * change[change.size() - 2]) << "the jaw drop should stand out";
  const std::vector<float> sound = ffmpeg_audio(video);
  std::size_t click = 0;
  while (click < sound.size() && std::abs(sound[click]) < 0.2f) ++click;
  const double click_seconds = click / 48000.0;
  EXPECT_NEAR(click_seconds, kEventSeconds, 0.005);
  EXPECT_LT(std::abs(changed / 25.0 - click_seconds), 1.0 / 25);
}

TEST_F(Render, FramesAndAovsGoToPngAndExrFiles) {
  if (oracle_missing(missing_programs({"ffmpeg", "ffprobe"}))) return;
  const fs::path png = *dir_ / "png", exr = *dir_ / "exr";
  const CommandResult r = run_command(lasyn_command(
      render_args("--frames 24:25 --png " + png.string() + " --exr " + exr.string())));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(png / "frame_00024.png"));
  EXPECT_TRUE(fs::exists(png / "frame_00025.png"));
  EXPECT_FALSE(fs::exists(png / "frame_00026.png"));
  EXPECT_EQ(ffprobe_json(exr / "frame_00025.exr", "-show_streams")["streams"].size(), 1u);
  // The same frame rendered twice is the same picture.
  const fs::path again = *dir_ / "again";
  ASSERT_EQ(
      run_command(lasyn_command(render_args("--frames 25 --png " + again.string()))).exit_code, 0);
  EXPECT_EQ(read_file(png / "frame_00025.png"), read_file(again / "frame_00025.png"));
}

TEST_F(Render, TheSameBytesOnOneThreadAsOnTwo) {
  std::string videos[2];
  for (const unsigned threads : {1u, 2u}) {
    const fs::path video = *dir_ / ("threads" + std::to_string(threads) + ".mp4");
    const CommandResult r = run_command(lasyn_command(render_args(
        "--frames 20:30 --threads " + std::to_string(threads) + " --out " + video.string())));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    videos[threads - 1] = read_file(video);
  }
  EXPECT_FALSE(videos[0].empty());
  EXPECT_TRUE(videos[0] == videos[1]);
}

TEST_F(Render, TheNeutralFaceComesFromTheMotionOrFromAnotherFile) {
  // The motion's first frame is its rest pose, so naming the motion itself as the neutral
  // changes nothing; a rest pose 1 cm lower makes the whole face read as raised.
  const fs::path a = *dir_ / "neutral_default", b = *dir_ / "neutral_self", c = *dir_ / "low";
  ASSERT_EQ(run_command(lasyn_command(render_args("--frames 10 --png " + a.string()))).exit_code,
            0);
  ASSERT_EQ(run_command(lasyn_command(render_args("--frames 10 --png " + b.string() +
                                                  " --neutral " + (*dir_ / "jaw.bvh").string())))
                .exit_code,
            0);
  EXPECT_EQ(read_file(a / "frame_00010.png"), read_file(b / "frame_00010.png"));
  FaceMotion low = jaw_drop_motion();
  for (int m = 0; m < kMarkerCount; ++m) {
    if (!marker_set()[m].stable) low.markers(0, 3 * m + 1) -= 1.0;
  }
  write_face_motion(*dir_ / "low.bvh", low);
  ASSERT_EQ(run_command(lasyn_command(render_args("--frames 10 --png " + c.string() +
                                                  " --neutral " + (*dir_ / "low.bvh").string())))
                .exit_code,
            0);
  EXPECT_NE(read_file(a / "frame_00010.png"), read_file(c / "frame_00010.png"));
  write_file(*dir_ / "model.json", "{}");
  expect_one_line_error(
      run_command(lasyn_command(render_args("--frames 10 --png " + c.string() + " --neutral " +
                                            (*dir_ / "model.json").string()))),
      "model.json");
}

TEST_F(Render, TheIctFaceKitHeadPerformsThroughItsSceneFile) {
  if (shared_assets_missing({ict_facekit_assets() / "generic_neutral_mesh.obj"})) return;
  const std::optional<fs::path> scene = write_ict_facekit_scene(dir_->path());
  ASSERT_TRUE(scene);
  const fs::path png = *dir_ / "ict";
  const CommandResult r = run_command(
      lasyn_command("render --motion " + (*dir_ / "jaw.bvh").string() + " --audio " +
                    (*dir_ / "click.wav").string() + " --scene " + scene->string() +
                    " --width 96 --height 72 " + "--spp 4 --frames 24:25 --png " + png.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Image8 before = read_png(png / "frame_00024.png"),
               after = read_png(png / "frame_00025.png");
  // The head fills a good part of the picture, and the jaw drop shows on it.
  const Eigen::Vector3i background(before.rgb[0], before.rgb[1], before.rgb[2]);
  std::size_t head = 0, changed = 0;
  for (std::size_t i = 0; i < before.rgb.size(); i += 3) {
    const Eigen::Vector3i p(before.rgb[i], before.rgb[i + 1], before.rgb[i + 2]);
    head += (p - background).cwiseAbs().maxCoeff() > 8;
    changed += std::abs(int(before.rgb[i]) - int(after.rgb[i])) > 24;
  }
  EXPECT_GT(head, before.rgb.size() / 3 / 6);
  EXPECT_GT(changed, 10u);
}

TEST_F(Render, BadInputGivesOneLineErrorAndNoVideo) {
  const fs::path video = *dir_ / "bad.mp4";
  expect_one_line_error(
      run_command(lasyn_command("render --motion /nonexistent.bvh --audio " +
                                (*dir_ / "click.wav").string() + " --out " + video.string())),
      "/nonexistent.bvh");
  write_file(*dir_ / "odd.json", R"({"render": {"width": 95}})");
  expect_one_line_error(
      run_command(lasyn_command("render --motion " + (*dir_ / "jaw.bvh").string() + " --audio " +
                                (*dir_ / "click.wav").string() + " --scene " +
                                (*dir_ / "odd.json").string() + " --out " + video.string())),
      "odd.json: /render/width: must be even");
  expect_one_line_error(
      run_command(lasyn_command("render --motion " + (*dir_ / "jaw.bvh").string() + " --audio " +
                                (*dir_ / "click.wav").string() + " --width 95 --out " +
                                video.string())),
      "--width and --height must be even");
  write_file(*dir_ / "broken.json", R"({"render": {"spp": "many"}})");
  expect_one_line_error(
      run_command(lasyn_command(render_args("--out " + video.string(), "broken.json"))),
      "broken.json: /render/spp: must be a finite number");
  expect_one_line_error(
      run_command(lasyn_command(render_args("--frames 60:70 --out " + video.string()))),
      "--frames 60:70 is outside the video's frames 0:49");
  EXPECT_FALSE(fs::exists(video));
}

}  // namespace
}  // namespace lasyn
