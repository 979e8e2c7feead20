// `lasyn grid` end to end: four fake stimuli, each a flat colour with a frame-numbered grey
// marker and its own tone, become a grid video and a contact sheet, checked by decoding them with
// FFmpeg's own tools: each quadrant holds its condition's frames in step, the sound is the
// chosen condition's (or each condition's in turn), the sheet's rows are the conditions.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "core/files.hpp"
#include "formats/audio_file.hpp"
#include "render/film/png_file.hpp"
#include "render/video/video_writer.hpp"
#include "tests/support/command.hpp"
#include "tests/support/ffmpeg_reader.hpp"
#include "tests/support/ffprobe.hpp"
#include "tests/support/lasyn_program.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {

using namespace testing_support;

constexpr int kWidth = 96, kHeight = 64, kFrames = 12, kFps = 25;
constexpr int kTurnSamples = kFrames * 48000 / kFps;  // 23040: 0.48 s at 48 kHz
constexpr std::array<std::array<int, 3>, 4> kColours = {
    {{200, 40, 40}, {40, 180, 40}, {40, 60, 200}, {200, 180, 30}}};
constexpr std::array<double, 4> kTones = {300, 500, 700, 900};  // Hz
// Inside a quadrant, clear of the label band along the top (and the caption along the bottom)
// and of the highlight border: the condition's colour, and the frame marker.
constexpr int kColourX = 12, kColourY = 26, kMarkerX = 44, kMarkerY = 24, kPatch = 12;

int marker_level(int frame) { return 20 + 18 * frame; }

Image8 stimulus_frame(int condition, int frame, int width = kWidth, int height = kHeight) {
  Image8 image{width, height, std::vector<std::uint8_t>(3u * width * height)};
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const bool marker = x >= kMarkerX - 2 && x < kMarkerX + kPatch + 2 && y >= kMarkerY - 2 &&
                          y < kMarkerY + kPatch + 2;
      for (int c = 0; c < 3; ++c)
        image.rgb[3u * (y * width + x) + c] =
            static_cast<std::uint8_t>(marker ? marker_level(frame) : kColours[condition][c]);
    }
  return image;
}

Audio tone(double hz, int samples) {
  Audio audio;
  audio.sample_rate = 48000;
  audio.samples.resize(static_cast<std::size_t>(samples));
  for (int n = 0; n < samples; ++n)
    audio.samples[n] = static_cast<float>(0.3 * std::sin(2 * std::numbers::pi * hz * n / 48000));
  return audio;
}

void write_stimulus(const fs::path& file, int condition, int frames = kFrames, int width = kWidth) {
  const VideoOptions settings{.width = width, .height = kHeight, .preset = "veryfast"};
  VideoWriter writer(file, settings, tone(kTones[condition], frames * 48000 / kFps));
  for (int k = 0; k < frames; ++k) writer.write_frame(stimulus_frame(condition, k, width));
  writer.finish();
}

void write_stimuli(const fs::path& stimuli) {
  for (int c = 0; c < 4; ++c) write_stimulus(stimuli / fmt::format("C{}", c + 1) / "laugh.mp4", c);
}

// FFmpeg's decode of every frame, RGB24.
std::vector<Image8> ffmpeg_frames(const fs::path& file, int width, int height) {
  const std::string bytes = ffmpeg_pictures(file, "rgb24");
  std::vector<Image8> frames;
  const std::size_t size = 3u * width * height;
  for (std::size_t at = 0; at + size <= bytes.size(); at += size)
    frames.push_back(Image8{width, height, {bytes.begin() + at, bytes.begin() + at + size}});
  return frames;
}

// Mean colour of a patch.
std::array<double, 3> mean(const Image8& image, int x0, int y0, int size = kPatch) {
  std::array<double, 3> sum{};
  for (int y = y0; y < y0 + size; ++y)
    for (int x = x0; x < x0 + size; ++x)
      for (int c = 0; c < 3; ++c) sum[c] += image.rgb[3u * (y * image.width + x) + c];
  for (double& s : sum) s /= size * size;
  return sum;
}

// The frequency (100 .. 2000 Hz, 5 Hz steps) with the most energy in samples [begin, end).
double dominant_frequency(const std::vector<float>& s, std::size_t begin, std::size_t end) {
  double best = 0, best_power = -1;
  for (double hz = 100; hz <= 2000; hz += 5) {
    double re = 0, im = 0;
    for (std::size_t n = begin; n < end; ++n) {
      const double phase = 2 * std::numbers::pi * hz * n / 48000;
      re += s[n] * std::cos(phase);
      im += s[n] * std::sin(phase);
    }
    if (re * re + im * im > best_power) best_power = re * re + im * im, best = hz;
  }
  return best;
}

bool is_highlight(const std::array<double, 3>& rgb) {
  return rgb[0] > 200 && rgb[1] > 130 && rgb[1] < 220 && rgb[2] < 60;
}

// Every grid frame holds the four conditions' frame k (k = grid frame mod kFrames).
void expect_quadrants_in_step(const std::vector<Image8>& frames) {
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const int k = static_cast<int>(f) % kFrames;
    for (int c = 0; c < 4; ++c) {
      const int qx = (c % 2) * kWidth, qy = (c / 2) * kHeight;
      const std::array<double, 3> colour = mean(frames[f], qx + kColourX, qy + kColourY);
      for (int ch = 0; ch < 3; ++ch)
        EXPECT_NEAR(colour[ch], kColours[c][ch], 6.0) << "frame " << f << " C" << c + 1;
      const std::array<double, 3> marker = mean(frames[f], qx + kMarkerX, qy + kMarkerY);
      EXPECT_NEAR(marker[1], marker_level(k), 5.0) << "frame " << f << " C" << c + 1;
    }
  }
}

TEST(GridCli, QuadrantsHoldTheirConditionsAndTheChosenSound) {
  if (oracle_missing(missing_programs({"ffmpeg", "ffprobe"}))) return;
  ScratchDir dir("grid");
  write_stimuli(dir / "stim");
  const fs::path out = dir / "out" / "grid.mp4";
  const CommandResult r =
      run_command(lasyn_command("grid --stimuli " + (dir / "stim").string() +
                                " --utterance laugh --audio C3 --out " + out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, ::testing::HasSubstr("192x128, 12 frames"));

  const MediaProbe p = probe_media(out);
  EXPECT_EQ(p.video["width"], 2 * kWidth);
  EXPECT_EQ(p.video["height"], 2 * kHeight);
  EXPECT_EQ(p.video["nb_frames"], std::to_string(kFrames));
  EXPECT_EQ(p.video["r_frame_rate"], "25/1");
  EXPECT_EQ(p.audio_streams, 1);
  EXPECT_NEAR(std::stod(p.audio["duration"].get<std::string>()), 0.48, 1e-3);
  EXPECT_NEAR(std::stod(p.format["duration"].get<std::string>()), 0.48, 1e-3);

  const std::vector<Image8> frames = ffmpeg_frames(out, 2 * kWidth, 2 * kHeight);
  ASSERT_EQ(frames.size(), static_cast<std::size_t>(kFrames));
  expect_quadrants_in_step(frames);
  // No quadrant is highlighted when one sound plays throughout.
  for (int c = 0; c < 4; ++c)
    EXPECT_FALSE(is_highlight(mean(frames[5], (c % 2) * kWidth, (c / 2) * kHeight + 30, 2)));

  const std::vector<float> sound = ffmpeg_audio(out);
  ASSERT_GE(sound.size(), static_cast<std::size_t>(kTurnSamples));
  EXPECT_EQ(dominant_frequency(sound, 1000, kTurnSamples - 1000), kTones[2]);

  // The contact sheet, beside the video: rows C1..C4, six columns of 96 x 64 thumbnails (the
  // stimuli are narrower than 240 px, so not scaled), showing frames 0, 2, 4, 7, 9, 11.
  const Image8 sheet = read_png(dir / "out" / "grid.png");
  EXPECT_EQ(sheet.width, 200 + 8 + 6 * (kWidth + 8));
  EXPECT_EQ(sheet.height, 32 + 4 * (kHeight + 8));
  const std::array<int, 6> shown = {0, 2, 4, 7, 9, 11};
  for (int c = 0; c < 4; ++c)
    for (int j = 0; j < 6; ++j) {
      const int x = 208 + j * (kWidth + 8), y = 32 + c * (kHeight + 8);
      const std::array<double, 3> colour = mean(sheet, x + kColourX, y + kColourY);
      for (int ch = 0; ch < 3; ++ch)
        EXPECT_NEAR(colour[ch], kColours[c][ch], 6.0) << "sheet row C" << c + 1;
      EXPECT_NEAR(mean(sheet, x + kMarkerX, y + kMarkerY)[1], marker_level(shown[j]), 5.0)
          << "sheet row C" << c + 1 << " column " << j;
    }
}

TEST(GridCli, TheSameBytesOnOneThreadAsOnTwo) {
  ScratchDir dir("grid_threads");
  write_stimuli(dir / "stim");
  std::string grids[2], sheets[2];
  for (const unsigned threads : {1u, 2u}) {
    const fs::path out = dir / ("grid" + std::to_string(threads) + ".mp4");
    const CommandResult r =
        run_command(lasyn_command("grid --stimuli " + (dir / "stim").string() +
                                  " --utterance laugh --audio turns --threads " +
                                  std::to_string(threads) + " --out " + out.string()));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    grids[threads - 1] = read_file(out);
    sheets[threads - 1] = read_file(fs::path(out).replace_extension(".png"));
  }
  EXPECT_TRUE(grids[0] == grids[1]);
  EXPECT_TRUE(sheets[0] == sheets[1]);
}

TEST(GridCli, TurnsPlayEachConditionsSoundWithItsQuadrantHighlighted) {
  if (oracle_missing(missing_programs({"ffmpeg", "ffprobe"}))) return;
  ScratchDir dir("grid_turns");
  write_stimuli(dir / "stim");
  const fs::path out = dir / "turns.mp4";
  const CommandResult r = run_command(lasyn_command(
      "grid --stimuli " + (dir / "stim").string() + " --utterance laugh" + " --audio turns --out " +
      out.string() + " --sheet " + (dir / "sheet.png").string() + " --sheet-frames 3"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const MediaProbe p = probe_media(out);
  EXPECT_EQ(p.video["nb_frames"], std::to_string(4 * kFrames));
  EXPECT_EQ(p.audio_streams, 1);
  EXPECT_NEAR(std::stod(p.audio["duration"].get<std::string>()), 4 * 0.48, 1e-3);

  const std::vector<Image8> frames = ffmpeg_frames(out, 2 * kWidth, 2 * kHeight);
  ASSERT_EQ(frames.size(), static_cast<std::size_t>(4 * kFrames));
  expect_quadrants_in_step(frames);
  for (int turn = 0; turn < 4; ++turn)
    for (int c = 0; c < 4; ++c) {
      // The left edge of each quadrant, half-way down: amber border for the one being heard.
      const std::array<double, 3> edge =
          mean(frames[turn * kFrames + 6], (c % 2) * kWidth, (c / 2) * kHeight + 30, 2);
      EXPECT_EQ(is_highlight(edge), c == turn) << "turn " << turn << " quadrant C" << c + 1;
    }

  const std::vector<float> sound = ffmpeg_audio(out);
  ASSERT_GE(sound.size(), static_cast<std::size_t>(4 * kTurnSamples));
  for (int turn = 0; turn < 4; ++turn)
    EXPECT_EQ(
        dominant_frequency(sound, turn * kTurnSamples + 1500, (turn + 1) * kTurnSamples - 1500),
        kTones[turn])
        << "turn " << turn;

  const Image8 sheet = read_png(dir / "sheet.png");
  EXPECT_EQ(sheet.width, 200 + 8 + 3 * (kWidth + 8));
  EXPECT_EQ(sheet.height, 32 + 4 * (kHeight + 8));
}

TEST(GridCli, MissingOrMismatchedStimuliAreNamed) {
  ScratchDir dir("grid_bad");
  write_stimuli(dir / "stim");
  const std::string base = lasyn_command("grid --stimuli " + (dir / "stim").string() +
                                         " --utterance laugh --out " + (dir / "g.mp4").string());
  const fs::path c3 = dir / "stim" / "C3" / "laugh.mp4";
  fs::rename(c3, dir / "aside.mp4");
  expect_one_line_error(run_command(base), c3.string() + ": no such file");
  fs::rename(dir / "aside.mp4", c3);

  const fs::path c4 = dir / "stim" / "C4" / "laugh.mp4";
  write_stimulus(c4, 3, kFrames, 2 * kWidth);
  expect_one_line_error(run_command(base), c4.string() + ": picture is 192x64");
  write_stimulus(c4, 3, kFrames + 3);
  expect_one_line_error(run_command(base), c4.string() + ": has 15 frames");
  write_file(c4, "not a video");
  expect_one_line_error(run_command(base), c4.string());
  EXPECT_FALSE(fs::exists(dir / "g.mp4"));
  EXPECT_FALSE(fs::exists(dir / "g.png"));

  EXPECT_EQ(run_command(base + " --audio C5").exit_code, 2);  // a usage error
}

}  // namespace
}  // namespace lasyn
