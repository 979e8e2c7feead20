#include "render/video/mp4_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/files.hpp"
#include "render/video/audio_encoder.hpp"
#include "render/video/video_encoder.hpp"
#include "tests/support/ffmpeg_reader.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
using testing_support::ffmpeg_packet_hashes;
using testing_support::missing_programs;
using testing_support::oracle_missing;
using testing_support::ScratchDir;

Audio tone(double hz, double seconds) {
  Audio audio;
  audio.sample_rate = 16000;
  audio.samples.resize(static_cast<std::size_t>(seconds * audio.sample_rate));
  for (std::size_t n = 0; n < audio.samples.size(); ++n)
    audio.samples[n] = static_cast<float>(0.3 * std::sin(2 * std::numbers::pi * hz * n / 16000));
  return audio;
}

EncodedTrack moving_picture(int frames) {
  VideoEncoder encoder(VideoOptions{.width = 96, .height = 64}, "picture.mp4");
  for (int k = 0; k < frames; ++k) {
    Image8 image{96, 64, std::vector<std::uint8_t>(3 * 96 * 64)};
    for (std::size_t i = 0; i < image.rgb.size(); ++i)
      image.rgb[i] = static_cast<std::uint8_t>((i / 3 % 96) * 2 + 7 * k + (i % 3) * 60);
    encoder.encode(image);
  }
  return encoder.finish();
}

TEST(Mp4File, OnePictureTrackMuxedWithTwoSoundsIsTheIdenticalStream) {
  if (oracle_missing(missing_programs({"ffmpeg", "ffprobe"}))) return;
  ScratchDir dir("mp4_share");
  const EncodedTrack picture = moving_picture(25);
  const EncodedTrack low = encode_audio(tone(440, 1.0), 96000, "low.mp4");
  const EncodedTrack high = encode_audio(tone(660, 1.0), 96000, "high.mp4");
  write_mp4(dir / "low.mp4", picture, low);
  write_mp4(dir / "high.mp4", picture, high);

  const std::string video = ffmpeg_packet_hashes(dir / "low.mp4", "v");
  EXPECT_EQ(std::count(video.begin(), video.end(), '\n'), 25);
  EXPECT_EQ(video, ffmpeg_packet_hashes(dir / "high.mp4", "v"));
  EXPECT_NE(ffmpeg_packet_hashes(dir / "low.mp4", "a"),
            ffmpeg_packet_hashes(dir / "high.mp4", "a"));
}

TEST(Mp4File, ATrackReadBackMuxesToTheSameBytes) {
  if (oracle_missing(missing_programs({"ffmpeg", "ffprobe"}))) return;
  ScratchDir dir("mp4_reread");
  const EncodedTrack picture = moving_picture(30);
  const EncodedTrack low = encode_audio(tone(440, 1.2), 96000, "low.mp4");
  const EncodedTrack high = encode_audio(tone(660, 1.2), 96000, "high.mp4");
  write_mp4(dir / "low.mp4", picture, low);
  write_mp4(dir / "high.mp4", picture, high);

  const Mp4Tracks read = read_mp4_tracks(dir / "low.mp4");
  EXPECT_EQ(read.video.packets.size(), 30u);
  EXPECT_NEAR(read.video.seconds, 1.2, 1e-9);
  write_mp4(dir / "high-again.mp4", read.video, high);
  EXPECT_EQ(read_file(dir / "high-again.mp4"), read_file(dir / "high.mp4"));
  EXPECT_EQ(ffmpeg_packet_hashes(dir / "high-again.mp4", "v"),
            ffmpeg_packet_hashes(dir / "low.mp4", "v"));
}

TEST(Mp4File, UnreadableFilesAndUnwritablePathsFailNamingTheFile) {
  ScratchDir dir("mp4_bad");
  write_file(dir / "garbage.mp4", "not a video at all");
  EXPECT_THAT([&] { read_mp4_tracks(dir / "garbage.mp4"); },
              ThrowsMessage<Error>(HasSubstr((dir / "garbage.mp4").string())));
  EXPECT_THAT([&] { read_mp4_tracks(dir / "absent.mp4"); },
              ThrowsMessage<Error>(HasSubstr((dir / "absent.mp4").string())));

  const EncodedTrack picture = moving_picture(5);
  const EncodedTrack sound = encode_audio(tone(440, 0.2), 96000, "sound.mp4");
  write_file(dir / "plain", "a file, not a directory");
  EXPECT_THAT([&] { write_mp4(dir / "plain" / "out.mp4", picture, sound); },
              ThrowsMessage<Error>(HasSubstr((dir / "plain").string())));
  EXPECT_EQ(dir.entries(), 2u);  // garbage.mp4 and plain: no temporary left
}

}  // namespace
}  // namespace lasyn
