#include "render/video/video_reader.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <numbers>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/files.hpp"
#include "render/film/image_quality.hpp"
#include "render/video/video_writer.hpp"
#include "tests/support/ffmpeg_reader.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
using testing_support::ffmpeg_audio;
using testing_support::ffmpeg_pictures;
using testing_support::missing_programs;
using testing_support::oracle_missing;
using testing_support::ScratchDir;

constexpr int kWidth = 96, kHeight = 64;

// Smooth colour gradients that move every frame, and a sharp-edged grey square (luma only:
// 4:2:0 keeps sharp edges in brightness, not in colour) so the codec has detail to code.
Image8 moving_pattern(int k) {
  Image8 image{kWidth, kHeight, std::vector<std::uint8_t>(3u * kWidth * kHeight)};
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      std::uint8_t* p = &image.rgb[3u * (y * kWidth + x)];
      const bool square = x >= 20 + 3 * k && x < 40 + 3 * k && y >= 16 && y < 40;
      const int lift = square ? 60 : 0;
      p[0] = static_cast<std::uint8_t>(30 + x + 2 * k + lift);
      p[1] = static_cast<std::uint8_t>(30 + 2 * y + k + lift);
      p[2] = static_cast<std::uint8_t>(80 + lift);
    }
  return image;
}

Audio two_tones(double seconds) {
  Audio audio;
  audio.sample_rate = 48000;
  audio.samples.resize(static_cast<std::size_t>(std::llround(seconds * 48000)));
  for (std::size_t n = 0; n < audio.samples.size(); ++n) {
    const double t = n / 48000.0;
    audio.samples[n] = static_cast<float>(0.3 * std::sin(2 * std::numbers::pi * 440 * t) +
                                          0.2 * std::sin(2 * std::numbers::pi * 1250 * t));
  }
  return audio;
}

// Writes a video of `frames` moving-pattern frames whose audio lasts exactly as long.
fs::path write_video(const ScratchDir& dir, int frames) {
  const fs::path path = dir / "in.mp4";
  const VideoOptions settings{.width = kWidth, .height = kHeight, .preset = "veryfast"};
  VideoWriter writer(path, settings, two_tones(frames / 25.0));
  for (int k = 0; k < writer.frames_expected(); ++k) writer.write_frame(moving_pattern(k));
  writer.finish();
  return path;
}

TEST(VideoReader, DecodesWhatVideoWriterWrote) {
  if (oracle_missing(missing_programs({"ffmpeg", "ffprobe"}))) return;
  ScratchDir dir("reader_frames");
  const fs::path file = write_video(dir, 20);
  VideoReader reader(file);
  EXPECT_EQ(reader.width(), kWidth);
  EXPECT_EQ(reader.height(), kHeight);
  EXPECT_EQ(reader.fps_numerator(), 25);
  EXPECT_EQ(reader.fps_denominator(), 1);
  EXPECT_EQ(reader.declared_frames(), 20);

  const std::string theirs = ffmpeg_pictures(file, "rgb24");
  const std::size_t frame_bytes = 3u * kWidth * kHeight;
  ASSERT_EQ(theirs.size(), 20 * frame_bytes);
  int count = 0, worst = 0;
  double worst_psnr = 1e9;
  std::size_t off_by_more_than_one = 0;
  while (const std::optional<Image8> frame = reader.next_frame()) {
    ASSERT_LT(count, 20);
    ASSERT_EQ(frame->width, kWidth);
    ASSERT_EQ(frame->rgb.size(), frame_bytes);
    worst_psnr = std::min(worst_psnr, psnr(*frame, moving_pattern(count)));
    for (std::size_t i = 0; i < frame_bytes; ++i) {
      const int d =
          std::abs(frame->rgb[i] - static_cast<unsigned char>(theirs[count * frame_bytes + i]));
      worst = std::max(worst, d);
      off_by_more_than_one += d > 1;
    }
    ++count;
  }
  EXPECT_EQ(count, 20);
  EXPECT_EQ(reader.frames_read(), 20);
  EXPECT_FALSE(reader.next_frame());  // stays at the end
  EXPECT_GT(worst_psnr, 35.0);
  // Same matrix and scaler flags as FFmpeg's programs: the same code values (allowing for
  // rounding should the two take different SIMD paths).
  EXPECT_LE(worst, 2) << off_by_more_than_one << " samples differ by more than 1";
  RecordProperty("worst_psnr_db", std::to_string(worst_psnr));
  RecordProperty("max_difference_from_ffmpeg", std::to_string(worst));
}

TEST(VideoReader, ReadsTheAudioTrackAsFfmpegDoesButWithoutTheCodecTail) {
  if (oracle_missing(missing_programs({"ffmpeg", "ffprobe"}))) return;
  ScratchDir dir("reader_audio");
  const fs::path file = write_video(dir, 20);  // 0.8 s, 38400 samples
  const Audio ours = read_video_audio(file);
  EXPECT_EQ(ours.sample_rate, 48000);
  EXPECT_EQ(ours.samples.size(), 38400u);
  const std::vector<float> theirs = ffmpeg_audio(file, std::nullopt);
  ASSERT_GE(theirs.size(), ours.samples.size());
  EXPECT_LT(theirs.size(), ours.samples.size() + 1024);
  double worst = 0;
  for (std::size_t n = 0; n < ours.samples.size(); ++n)
    worst = std::max(worst, static_cast<double>(std::abs(ours.samples[n] - theirs[n])));
  EXPECT_LT(worst, 1e-6);
  // And it is the tone that went in (AAC's loss aside), in time.
  const Audio in = two_tones(0.8);
  double error = 0, energy = 0;
  for (std::size_t n = 2000; n < 36000; ++n) {
    error += (ours.samples[n] - in.samples[n]) * (ours.samples[n] - in.samples[n]);
    energy += in.samples[n] * in.samples[n];
  }
  EXPECT_LT(std::sqrt(error / energy), 0.1);
}

TEST(VideoReader, MissingOrGarbageFilesNameTheFile) {
  ScratchDir dir("reader_bad");
  const fs::path missing = dir / "missing.mp4";
  EXPECT_THAT([&] { VideoReader reader(missing); },
              ThrowsMessage<Error>(HasSubstr(missing.string() + ": no such file")));
  EXPECT_THAT([&] { read_video_audio(missing); },
              ThrowsMessage<Error>(HasSubstr(missing.string())));
  const fs::path garbage = dir / "garbage.mp4";
  std::string noise(5000, '\0');
  for (std::size_t i = 0; i < noise.size(); ++i) noise[i] = static_cast<char>(i * 7919 % 251);
  write_file(garbage, noise);
  EXPECT_THAT([&] { VideoReader reader(garbage); },
              ThrowsMessage<Error>(HasSubstr(garbage.string())));
  EXPECT_THAT([&] { read_video_audio(garbage); },
              ThrowsMessage<Error>(HasSubstr(garbage.string())));
  // A video cut in half: opening or decoding fails, naming it, but nothing crashes.
  const fs::path whole = write_video(dir, 20);
  const std::string bytes = read_file(whole);
  const fs::path cut = dir / "cut.mp4";
  write_file(cut, bytes.substr(0, bytes.size() / 2));
  try {
    VideoReader reader(cut);
    while (reader.next_frame()) {
    }
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(cut.string()));
  }
  // A WAV file has sound but no picture.
  const fs::path wav = dir / "sound.wav";
  write_wav16(wav, two_tones(0.1));
  EXPECT_THAT([&] { VideoReader reader(wav); },
              ThrowsMessage<Error>(HasSubstr(wav.string() + ": holds no video stream")));
  EXPECT_EQ(read_video_audio(wav).samples.size(), 4800u);
}

}  // namespace
}  // namespace lasyn
