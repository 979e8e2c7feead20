#include "formats/audio_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sndfile.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>

#include "core/error.hpp"
#include "core/files.hpp"
#include "tests/support/command.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {
using testing_support::missing_programs;
using testing_support::oracle_missing;
using testing_support::run_checked;
using testing_support::ScratchDir;
using testing_support::shell_quoted;

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::StartsWith;
namespace fs = std::filesystem;

class AudioFile : public ::testing::Test {
 protected:
  std::string read_error(const fs::path& path, std::optional<double> rate = std::nullopt) {
    try {
      read_audio(path, rate);
    } catch (const Error& e) {
      return e.what();
    }
    ADD_FAILURE() << "no error reading " << path;
    return {};
  }

  ScratchDir dir_{"audio_file"};
};

// Files made directly with libsndfile, independently of write_wav16.
template <typename Sample>
void write_with_libsndfile(const fs::path& path, int format, int channels, int rate,
                           const std::vector<Sample>& interleaved) {
  SF_INFO info{};
  info.samplerate = rate;
  info.channels = channels;
  info.format = format;
  SNDFILE* file = sf_open(path.c_str(), SFM_WRITE, &info);
  ASSERT_NE(file, nullptr) << sf_strerror(nullptr);
  const sf_count_t frames = static_cast<sf_count_t>(interleaved.size()) / channels;
  if constexpr (std::is_same_v<Sample, short>) {
    EXPECT_EQ(sf_writef_short(file, interleaved.data(), frames), frames);
  } else if constexpr (std::is_same_v<Sample, int>) {
    EXPECT_EQ(sf_writef_int(file, interleaved.data(), frames), frames);
  } else {
    EXPECT_EQ(sf_writef_float(file, interleaved.data(), frames), frames);
  }
  EXPECT_EQ(sf_close(file), 0);
}

// What write_wav16 should store for x, and libsndfile give back: round(32768 x) / 32768,
// with +1 limited to 32767 / 32768.
float quantized(float x) {
  const double code = std::min(std::round(std::clamp(double{x}, -1.0, 1.0) * 32768.0), 32767.0);
  return static_cast<float>(code / 32768.0);
}

std::vector<float> test_signal() {
  std::vector<float> samples;
  for (int i = 0; i < 1000; ++i) {
    samples.push_back(static_cast<float>(0.9 * std::sin(0.01 * i * i) + 0.05 * std::cos(0.3 * i)));
  }
  samples.insert(samples.end(), {1.0f, -1.0f, 0.0f, 1.0f / 65536, -1.0f / 65536, 0.99999f});
  return samples;
}

TEST_F(AudioFile, WriteThenReadIsWithinOneStep) {
  const Audio audio{22050, test_signal()};
  const fs::path path = dir_ / "out" / "a.wav";
  EXPECT_EQ(write_wav16(path, audio), 0u);
  AudioReadResult result;
  const Audio back = read_audio(path, 22050.0, &result);
  EXPECT_EQ(back.sample_rate, 22050);
  ASSERT_EQ(back.samples.size(), audio.samples.size());
  for (std::size_t i = 0; i < audio.samples.size(); ++i) {
    EXPECT_LE(std::fabs(back.samples[i] - audio.samples[i]), 1.0 / 32768) << i;
    EXPECT_EQ(back.samples[i], quantized(audio.samples[i])) << i;
  }
  EXPECT_DOUBLE_EQ(back.duration(), 1006.0 / 22050);
  EXPECT_EQ(result.channels, 1);
  EXPECT_EQ(result.format, "WAV 16-bit PCM");
  EXPECT_FALSE(result.mixed_down);
  EXPECT_EQ(result.describe(), "mono");
}

TEST_F(AudioFile, WriteIsDeterministic) {
  const Audio audio{16000, test_signal()};
  write_wav16(dir_ / "a.wav", audio);
  write_wav16(dir_ / "b.wav", audio);
  EXPECT_EQ(read_file(dir_ / "a.wav"), read_file(dir_ / "b.wav"));
  EXPECT_EQ(read_file(dir_ / "a.wav").size(), 44 + 2 * audio.samples.size());
}

TEST_F(AudioFile, WriteClipsAndCountsClippedSamples) {
  const Audio audio{16000, {1.5f, -1.0f, 1.0f, -2.0f, 0.5f, 1.0000001f, -0.25f}};
  EXPECT_EQ(write_wav16(dir_ / "a.wav", audio), 3u);
  EXPECT_THAT(read_audio(dir_ / "a.wav").samples,
              ElementsAre(32767.0f / 32768, -1.0f, 32767.0f / 32768, -1.0f, 0.5f, 32767.0f / 32768,
                          -0.25f));
}

TEST_F(AudioFile, WriteRejectsWhatItCannotStore) {
  auto message = [&](const Audio& audio) {
    try {
      write_wav16(dir_ / "bad.wav", audio);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string file = (dir_ / "bad.wav").string();
  EXPECT_EQ(message({16000, {0.0f, std::nanf("")}}), file + ": sample 1 is NaN");
  EXPECT_EQ(message({16000, {-std::numeric_limits<float>::infinity()}}),
            file + ": sample 0 is infinite");
  EXPECT_EQ(message({16000, {}}), file + ": no samples to write");
  EXPECT_EQ(message({16000.5, {0.0f}}),
            file + ": sample rate 16000.5 Hz is not a positive whole number");
  EXPECT_EQ(message({0, {0.0f}}), file + ": sample rate 0 Hz is not a positive whole number");
  EXPECT_EQ(dir_.entries(), 0u);
}

TEST_F(AudioFile, MixesStereoDownByAveraging) {
  const fs::path path = dir_ / "stereo.wav";
  // Left, right: 0.5 and -0.5; 0.25 and 0.75; -1 and -1; 100 and 301 steps.
  write_with_libsndfile<short>(path, SF_FORMAT_WAV | SF_FORMAT_PCM_16, 2, 16000,
                               {16384, -16384, 8192, 24576, -32768, -32768, 100, 301});
  AudioReadResult result;
  const Audio audio = read_audio(path, 16000.0, &result);
  EXPECT_THAT(audio.samples, ElementsAre(0.0f, 0.5f, -1.0f, 200.5f / 32768));
  EXPECT_EQ(result.channels, 2);
  EXPECT_TRUE(result.mixed_down);
  EXPECT_EQ(result.describe(), "2 channels mixed down to mono");
}

TEST_F(AudioFile, DurationFromTheHeaderMatchesTheDecodedSamples) {
  const fs::path path = dir_ / "stereo.wav";
  write_with_libsndfile<short>(path, SF_FORMAT_WAV | SF_FORMAT_PCM_16, 2, 22050,
                               std::vector<short>(2 * 33075, 100));
  EXPECT_DOUBLE_EQ(read_audio_duration(path), 1.5);
  EXPECT_DOUBLE_EQ(read_audio_duration(path), read_audio(path).duration());
  EXPECT_THROW(read_audio_duration(dir_ / "missing.wav"), Error);
}

TEST_F(AudioFile, ReadsTwentyFourBitPcm) {
  const fs::path path = dir_ / "a24.wav";
  // libsndfile passes 24-bit samples left-justified in 32-bit ints.
  write_with_libsndfile<int>(path, SF_FORMAT_WAV | SF_FORMAT_PCM_24, 1, 48000,
                             {0x123456 << 8, -(0x400000 << 8), 1 << 8, 0x7FFFFF << 8});
  AudioReadResult result;
  const Audio audio = read_audio(path, std::nullopt, &result);
  EXPECT_EQ(audio.sample_rate, 48000);
  EXPECT_THAT(audio.samples,
              ElementsAre(0x123456 / 8388608.0f, -0.5f, 1 / 8388608.0f, 0x7FFFFF / 8388608.0f));
  EXPECT_EQ(result.format, "WAV 24-bit PCM");
}

TEST_F(AudioFile, ReadsFloatFilesKeepingTheirValues) {
  const fs::path path = dir_ / "f.aiff";
  write_with_libsndfile<float>(path, SF_FORMAT_AIFF | SF_FORMAT_FLOAT, 1, 8000,
                               {0.1f, -1.5f, 2.0f, 1e-30f});
  AudioReadResult result;
  EXPECT_THAT(read_audio(path, 8000.0, &result).samples, ElementsAre(0.1f, -1.5f, 2.0f, 1e-30f));
  EXPECT_EQ(result.format, "AIFF 32-bit float");
}

TEST_F(AudioFile, ReadsFlac) {
  const fs::path path = dir_ / "a.flac";
  write_with_libsndfile<short>(path, SF_FORMAT_FLAC | SF_FORMAT_PCM_16, 1, 16000,
                               {0, 1, -1, 16384, -32768});
  AudioReadResult result;
  EXPECT_THAT(read_audio(path, 16000.0, &result).samples,
              ElementsAre(0.0f, 1.0f / 32768, -1.0f / 32768, 0.5f, -1.0f));
  EXPECT_EQ(result.format, "FLAC 16-bit PCM");
}

TEST_F(AudioFile, RejectsNanAndInfinityInFloatFiles) {
  const fs::path path = dir_ / "nan.wav";
  write_with_libsndfile<float>(path, SF_FORMAT_WAV | SF_FORMAT_FLOAT, 2, 16000,
                               {0.0f, 0.0f, 0.5f, std::nanf("")});
  EXPECT_EQ(read_error(path), path.string() + ": frame 1, channel 1 is NaN");
  write_with_libsndfile<float>(path, SF_FORMAT_WAV | SF_FORMAT_FLOAT, 1, 16000,
                               {std::numeric_limits<float>::infinity()});
  EXPECT_EQ(read_error(path), path.string() + ": frame 0, channel 0 is infinite");
}

TEST_F(AudioFile, RejectsAnUnexpectedRate) {
  const fs::path path = dir_ / "a.wav";
  write_wav16(path, {44100, {0.0f, 0.5f}});
  EXPECT_EQ(read_error(path, 16000.0), path.string() + ": sample rate 44100 Hz, expected 16000 Hz");
  EXPECT_EQ(read_audio(path, 44100.0).samples.size(), 2u);
}

TEST_F(AudioFile, RejectsFilesWithoutFrames) {
  const fs::path path = dir_ / "empty.wav";
  write_with_libsndfile<short>(path, SF_FORMAT_WAV | SF_FORMAT_PCM_16, 1, 16000, {});
  EXPECT_EQ(read_error(path), path.string() + ": no audio samples (0 frames)");
}

TEST_F(AudioFile, RejectsWhatIsNotAudio) {
  const fs::path path = dir_ / "labels.wav";
  write_file(path, "0 50000 sil\n");
  EXPECT_THAT(read_error(path), StartsWith(path.string() + ": Format not recognised"));
  EXPECT_THAT(read_error(dir_ / "missing.wav"),
              StartsWith((dir_ / "missing.wav").string() + ": System error"));
  EXPECT_THAT(read_error(dir_ / "missing.wav"), HasSubstr("No such file or directory"));
}

TEST_F(AudioFile, TruncatedHeaderIsAnError) {
  const fs::path path = dir_ / "a.wav";
  write_wav16(path, {16000, test_signal()});
  const std::string bytes = read_file(path);
  write_file(path, bytes.substr(0, 30));
  EXPECT_THAT(read_error(path), StartsWith(path.string() + ": "));
  EXPECT_THROW(parse_audio(bytes.substr(0, 30), "cut.wav"), Error);
}

TEST_F(AudioFile, TruncatedDataReadsTheCompleteFrames) {
  const fs::path path = dir_ / "a.wav";
  const std::vector<float> signal = test_signal();
  write_wav16(path, {16000, signal});
  const std::string bytes = read_file(path);
  // Cut inside frame 700: frames 0..699 remain whole.
  const std::string cut = bytes.substr(0, 44 + 2 * 700 + 1);
  const Audio audio = parse_audio(cut, "cut.wav");
  ASSERT_EQ(audio.samples.size(), 700u);
  for (std::size_t i = 0; i < 700; ++i) EXPECT_EQ(audio.samples[i], quantized(signal[i])) << i;
}

TEST_F(AudioFile, ParseFromMemoryMatchesReadingTheFile) {
  const fs::path path = dir_ / "stereo.aiff";
  write_with_libsndfile<short>(path, SF_FORMAT_AIFF | SF_FORMAT_PCM_16, 3, 11025,
                               {3, 6, 9, -300, 0, 0, 32767, 32767, 32767});
  AudioReadResult from_file, from_memory;
  const Audio a = read_audio(path, std::nullopt, &from_file);
  const Audio b = parse_audio(read_file(path), "stereo.aiff", std::nullopt, &from_memory);
  EXPECT_EQ(a.samples, b.samples);
  EXPECT_THAT(a.samples, ElementsAre(6.0f / 32768, -100.0f / 32768, 32767.0f / 32768));
  EXPECT_EQ(a.sample_rate, b.sample_rate);
  EXPECT_EQ(from_memory.format, "AIFF 16-bit PCM");
  EXPECT_EQ(from_memory.describe(), "3 channels mixed down to mono");
}

// SoX has its own WAV reader, so it checks write_wav16's header and samples independently of
// libsndfile.
TEST_F(AudioFile, SoxReadsWhatWeWrite) {
  if (oracle_missing(missing_programs({"sox"}))) return;
  const std::vector<float> signal = test_signal();
  const fs::path wav = dir_ / "a.wav";
  const fs::path raw = dir_ / "a.f32";
  write_wav16(wav, {22050, signal});
  const std::string quoted = shell_quoted(wav.string());
  EXPECT_EQ(run_checked("sox --i -r " + quoted), "22050\n");
  EXPECT_EQ(run_checked("sox --i -c " + quoted), "1\n");
  EXPECT_EQ(run_checked("sox --i -b " + quoted), "16\n");
  EXPECT_EQ(run_checked("sox --i -s " + quoted), std::to_string(signal.size()) + "\n");
  run_checked("sox -D " + quoted + " -t raw -e floating-point -b 32 -L " +
              shell_quoted(raw.string()));
  const std::string bytes = read_file(raw);
  ASSERT_EQ(bytes.size(), 4 * signal.size());
  for (std::size_t i = 0; i < signal.size(); ++i) {
    float value = 0;
    std::memcpy(&value, bytes.data() + 4 * i, 4);
    EXPECT_EQ(value, quantized(signal[i])) << i;
  }
}

}  // namespace
}  // namespace lasyn
