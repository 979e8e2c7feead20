#include "render/video/video_writer.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/files.hpp"
#include "render/video/audio_resample.hpp"
#include "tests/support/ffmpeg_reader.hpp"
#include "tests/support/ffprobe.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
using testing_support::ffmpeg_audio;
using testing_support::ffmpeg_pictures;
using testing_support::ffprobe_json;
using testing_support::missing_programs;
using testing_support::oracle_missing;
using testing_support::ScratchDir;

Audio tone(double seconds, double rate = 16000) {
  Audio audio;
  audio.sample_rate = rate;
  audio.samples.resize(static_cast<std::size_t>(std::llround(seconds * rate)));
  for (std::size_t n = 0; n < audio.samples.size(); ++n)
    audio.samples[n] = static_cast<float>(0.4 * std::sin(2 * std::numbers::pi * 440 * n / rate));
  return audio;
}

Image8 flat(int width, int height, std::array<std::uint8_t, 3> colour) {
  Image8 image{width, height, {}};
  for (int i = 0; i < width * height; ++i)
    image.rgb.insert(image.rgb.end(), colour.begin(), colour.end());
  return image;
}

// A picture that changes every frame, so the encoder has motion to code.
Image8 moving_pattern(int width, int height, int k) {
  Image8 image{width, height, std::vector<std::uint8_t>(3u * width * height)};
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      std::uint8_t* p = &image.rgb[3u * (y * width + x)];
      p[0] = static_cast<std::uint8_t>((x + 3 * k) * 4);
      p[1] = static_cast<std::uint8_t>((y + k) * 5);
      p[2] = static_cast<std::uint8_t>(((x / 8 + y / 8 + k / 5) % 2) * 200 + 20);
    }
  return image;
}

void encode(const fs::path& path, const VideoOptions& settings, const Audio& audio,
            const std::function<Image8(int)>& frame) {
  VideoWriter writer(path, settings, audio);
  for (int k = 0; k < writer.frames_expected(); ++k) writer.write_frame(frame(k));
  writer.finish();
}

// Top-level MP4 box types in file order.
std::vector<std::string> top_level_boxes(const std::string& bytes) {
  std::vector<std::string> boxes;
  std::size_t at = 0;
  while (at + 8 <= bytes.size()) {
    const auto byte = [&](std::size_t i) {
      return static_cast<std::uint64_t>(static_cast<unsigned char>(bytes[i]));
    };
    std::uint64_t size = byte(at) << 24 | byte(at + 1) << 16 | byte(at + 2) << 8 | byte(at + 3);
    boxes.push_back(bytes.substr(at + 4, 4));
    if (size == 1 && at + 16 <= bytes.size()) {
      size = 0;
      for (int i = 0; i < 8; ++i) size = size << 8 | byte(at + 8 + i);
    }
    if (size == 0) break;  // to the end of the file
    if (size < 8) {
      ADD_FAILURE() << "box of size " << size << " at byte " << at;
      break;
    }
    at += size;
  }
  return boxes;
}

TEST(VideoWriter, FramesForCoversTheAudio) {
  const VideoOptions pal{.width = 64, .height = 48};
  EXPECT_EQ(frames_for(3.0, pal), 75);
  EXPECT_EQ(frames_for(3.001, pal), 76);
  EXPECT_EQ(frames_for(2.999, pal), 75);
  EXPECT_EQ(frames_for(0.0, pal), 0);
  const VideoOptions ntsc{
      .width = 64, .height = 48, .fps_numerator = 30000, .fps_denominator = 1001};
  EXPECT_EQ(frames_for(10.01, ntsc), 300);
  EXPECT_EQ(frames_for(10.0, ntsc), 300);  // 299.7 frames
  EXPECT_THROW(frames_for(-1.0, pal), Error);
  EXPECT_THROW(frames_for(1.0, VideoOptions{.width = 64, .height = 48, .fps_numerator = 0}), Error);
}

TEST(VideoWriter, ResamplingKeepsTimingAndLevel) {
  Audio click;
  click.sample_rate = 16000;
  click.samples.assign(16000, 0.0f);
  click.samples[1000] = 1.0f;
  const std::vector<float> up = resample_mono(click, 48000);
  ASSERT_EQ(up.size(), 48000u);
  const auto peak = std::max_element(up.begin(), up.end(),
                                     [](float a, float b) { return std::abs(a) < std::abs(b); });
  EXPECT_EQ(peak - up.begin(), 3000);  // 62.5 ms at either rate

  const std::vector<float> sine = resample_mono(tone(1.0, 22050), 48000);
  ASSERT_EQ(sine.size(), 48000u);
  double worst = 0;
  for (std::size_t n = 1000; n < 47000; ++n)
    worst = std::max(worst,
                     std::abs(sine[n] - 0.4 * std::sin(2 * std::numbers::pi * 440 * n / 48000.0)));
  EXPECT_LT(worst, 2e-3);
  Audio odd = click;
  odd.sample_rate = 16000.5;
  EXPECT_THAT([&] { resample_mono(odd, 48000); }, ThrowsMessage<Error>(HasSubstr("whole number")));
}

TEST(VideoWriter, WritesTaggedFaststartMp4OfTheAudiosLengthReproducibly) {
  if (oracle_missing(missing_programs({"ffmpeg", "ffprobe"}))) return;
  ScratchDir dir("format");
  const VideoOptions settings{.width = 160, .height = 120};
  const Audio audio = tone(3.01);
  const auto frame = [&](int k) { return moving_pattern(160, 120, k); };
  encode(dir / "a.mp4", settings, audio, frame);
  encode(dir / "b.mp4", settings, audio, frame);

  const nlohmann::json info = ffprobe_json(dir / "a.mp4", "-show_streams -show_format");
  ASSERT_EQ(info["streams"].size(), 2u) << info.dump(1);
  const nlohmann::json& video = info["streams"][0];
  const nlohmann::json& sound = info["streams"][1];
  EXPECT_EQ(video["codec_name"], "h264");
  EXPECT_EQ(video["pix_fmt"], "yuv420p");
  EXPECT_EQ(video["color_primaries"], "bt709");
  EXPECT_EQ(video["color_transfer"], "bt709");
  EXPECT_EQ(video["color_space"], "bt709");
  EXPECT_EQ(video["color_range"], "tv");
  EXPECT_EQ(video["width"], 160);
  EXPECT_EQ(video["r_frame_rate"], "25/1");
  EXPECT_EQ(video["nb_frames"], "76");
  EXPECT_EQ(sound["codec_name"], "aac");
  EXPECT_EQ(sound["sample_rate"], "48000");
  EXPECT_EQ(sound["channels"], 1);
  const double video_seconds = std::stod(video["duration"].get<std::string>());
  const double sound_seconds = std::stod(sound["duration"].get<std::string>());
  const double file_seconds = std::stod(info["format"]["duration"].get<std::string>());
  EXPECT_NEAR(video_seconds, 76 / 25.0, 1e-3);
  EXPECT_NEAR(sound_seconds, 3.01, 1e-3);
  EXPECT_GE(file_seconds, 3.01 - 1e-3);
  EXPECT_LE(file_seconds, 3.01 + 1 / 25.0);
  EXPECT_NEAR(std::stod(video["start_time"].get<std::string>()), 0, 1e-6);
  EXPECT_NEAR(std::stod(sound["start_time"].get<std::string>()), 0, 1e-6);
  // The edit list ends the track at the audio's last sample (the duration above); FFmpeg's
  // decoder honours its start but not its end, so it hands back the final AAC frame whole.
  const std::size_t decoded = ffmpeg_audio(dir / "a.mp4").size();
  EXPECT_GE(decoded, 144480u);
  EXPECT_LT(decoded, 144480u + 1024);

  const std::string bytes = read_file(dir / "a.mp4");
  const std::vector<std::string> boxes = top_level_boxes(bytes);
  const auto moov = std::find(boxes.begin(), boxes.end(), "moov");
  const auto mdat = std::find(boxes.begin(), boxes.end(), "mdat");
  ASSERT_NE(moov, boxes.end());
  ASSERT_NE(mdat, boxes.end());
  EXPECT_LT(moov - boxes.begin(), mdat - boxes.begin()) << ::testing::PrintToString(boxes);
  EXPECT_EQ(bytes.find("Lavf"), std::string::npos) << "library version in the file";
  EXPECT_TRUE(bytes == read_file(dir / "b.mp4")) << "second encode differs";
  // Only the two videos: no temporary left beside them.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 2);
}

TEST(VideoWriter, FlashAndClickAreDecodedAtTheSameTime) {
  if (oracle_missing(missing_programs({"ffmpeg", "ffprobe"}))) return;
  ScratchDir dir("sync");
  constexpr int kFlash = 23;  // 0.92 s
  const VideoOptions settings{.width = 64, .height = 48, .preset = "veryfast"};
  Audio audio;
  audio.sample_rate = 16000;
  audio.samples.assign(32000, 0.0f);
  audio.samples[kFlash * 16000 / 25] = 0.9f;
  encode(dir / "sync.mp4", settings, audio, [&](int k) {
    const std::uint8_t v = k == kFlash ? 255 : 0;
    return flat(64, 48, {v, v, v});
  });

  const std::string gray = ffmpeg_pictures(dir / "sync.mp4", "gray");
  const std::size_t frame_bytes = 64 * 48;
  ASSERT_EQ(gray.size(), 50 * frame_bytes);
  int brightest = -1;
  double best = -1;
  for (int k = 0; k < 50; ++k) {
    double sum = 0;
    for (std::size_t i = 0; i < frame_bytes; ++i)
      sum += static_cast<unsigned char>(gray[k * frame_bytes + i]);
    if (sum > best) best = sum, brightest = k;
  }
  EXPECT_EQ(brightest, kFlash);
  const nlohmann::json frames =
      ffprobe_json(dir / "sync.mp4", "-select_streams v -show_entries frame=pts_time")["frames"];
  ASSERT_EQ(frames.size(), 50u);
  const double flash_time = std::stod(frames[kFlash]["pts_time"].get<std::string>());
  EXPECT_NEAR(flash_time, 0.92, 1e-6);

  const std::vector<float> sound = ffmpeg_audio(dir / "sync.mp4");
  ASSERT_GE(sound.size(), 96000u);
  ASSERT_LT(sound.size(), 96000u + 1024);
  const auto peak = std::max_element(sound.begin(), sound.end(),
                                     [](float a, float b) { return std::abs(a) < std::abs(b); });
  const double click_time = static_cast<double>(peak - sound.begin()) / 48000;
  // One AAC frame of priming left in would put the click 21 ms late.
  EXPECT_NEAR(click_time, flash_time, 0.5e-3);
  EXPECT_GT(std::abs(*peak), 0.3f);
}

// BT.709 limited range from sRGB code values: what the decoder must hand back.
std::array<double, 3> bt709_ycbcr(const std::array<std::uint8_t, 3>& rgb) {
  const double r = rgb[0] / 255.0, g = rgb[1] / 255.0, b = rgb[2] / 255.0;
  const double y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
  return {16 + 219 * y, 128 + 224 * (b - y) / 1.8556, 128 + 224 * (r - y) / 1.5748};
}

TEST(VideoWriter, ColoursDecodeToTheirBt709Values) {
  if (oracle_missing(missing_programs({"ffmpeg", "ffprobe"}))) return;
  ScratchDir dir("colour");
  const std::array<std::array<std::uint8_t, 3>, 4> colours = {
      {{200, 60, 120}, {30, 180, 90}, {240, 230, 20}, {70, 70, 220}}};
  // Four 32x32 quadrants, each its own colour.
  Image8 image = flat(64, 64, {0, 0, 0});
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x)
      std::copy_n(colours[(y / 32) * 2 + x / 32].begin(), 3, &image.rgb[3u * (y * 64 + x)]);
  const VideoOptions settings{.width = 64, .height = 64};
  encode(dir / "colour.mp4", settings, tone(0.2), [&](int) { return image; });

  const std::string yuv = ffmpeg_pictures(dir / "colour.mp4", "yuv420p");
  ASSERT_EQ(yuv.size(), 5u * (64 * 64 * 3 / 2));
  const std::string rgb = ffmpeg_pictures(dir / "colour.mp4", "rgb24");
  ASSERT_EQ(rgb.size(), 5u * 64 * 64 * 3);
  const auto at = [](const std::string& s, std::size_t i) {
    return static_cast<unsigned char>(s[i]);
  };
  for (int q = 0; q < 4; ++q) {
    const int cx = (q % 2) * 32 + 16, cy = (q / 2) * 32 + 16;  // quadrant centre
    const std::array<double, 3> expected = bt709_ycbcr(colours[q]);
    EXPECT_NEAR(at(yuv, cy * 64 + cx), expected[0], 1.0) << "Y of colour " << q;
    EXPECT_NEAR(at(yuv, 64 * 64 + (cy / 2) * 32 + cx / 2), expected[1], 1.0)
        << "Cb of colour " << q;
    EXPECT_NEAR(at(yuv, 64 * 64 * 5 / 4 + (cy / 2) * 32 + cx / 2), expected[2], 1.0)
        << "Cr of colour " << q;
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(at(rgb, 3u * (cy * 64 + cx) + c), colours[q][c], 3.0)
          << "channel " << c << " of colour " << q;
  }
}

TEST(VideoWriter, BadSettingsFailAndLeaveNothingBehind) {
  ScratchDir dir("bad");
  const Audio audio = tone(0.2);
  const fs::path out = dir / "out.mp4";
  EXPECT_THAT([&] { VideoWriter(out, VideoOptions{.width = 63, .height = 48}, audio); },
              ThrowsMessage<Error>(HasSubstr("must be even")));
  EXPECT_THAT(
      [&] { VideoWriter(out, VideoOptions{.width = 64, .height = 48, .fps_numerator = 0}, audio); },
      ThrowsMessage<Error>(HasSubstr("frame rate 0/1")));
  EXPECT_THAT(
      [&] {
        VideoWriter(out, VideoOptions{.width = 64, .height = 48, .preset = "fastest"}, audio);
      },
      ThrowsMessage<Error>(HasSubstr("preset 'fastest'")));
  EXPECT_THAT([&] { VideoWriter(out, VideoOptions{.width = 64, .height = 48}, Audio{}); },
              ThrowsMessage<Error>(HasSubstr("no samples")));
  write_file(dir / "plain", "a file, not a directory");
  EXPECT_THAT(
      [&] {
        VideoWriter(dir / "plain" / "out.mp4", VideoOptions{.width = 64, .height = 48}, audio);
      },
      ThrowsMessage<Error>(HasSubstr((dir / "plain" / "out.mp4").string())));
  {
    VideoWriter abandoned(out, VideoOptions{.width = 64, .height = 48}, audio);
    abandoned.write_frame(flat(64, 48, {1, 2, 3}));
    EXPECT_THAT(
        [&] {
          abandoned.write_frame(flat(32, 48, {1, 2, 3}));
        },
        ThrowsMessage<Error>(HasSubstr("expected 64x48")));
    EXPECT_THAT([&] { abandoned.finish(); }, ThrowsMessage<Error>(HasSubstr("1 frames written")));
  }
  std::vector<std::string> left;
  for (const auto& entry : fs::directory_iterator(dir.path()))
    left.push_back(entry.path().filename());
  EXPECT_THAT(left, ::testing::ElementsAre("plain"));
}

}  // namespace
}  // namespace lasyn
