#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace lasyn {

// Audio files through libsndfile: any format it reads (WAV, AIFF, FLAC, Ogg, ...), delivered as
// mono float samples at the file's own rate.
struct Audio {
  double sample_rate = 16000;
  // Mono. Integer formats map to [-1, 1) (libsndfile's 1/2^(bits-1) scaling); float files keep
  // their stored values, which may exceed 1.
  std::vector<float> samples;

  double duration() const;  // seconds
};

// What a file held before it became mono floats, for progress and log lines.
struct AudioReadResult {
  int channels = 1;
  std::string format;  // e.g. "WAV 16-bit PCM"
  bool mixed_down = false;
  std::string describe() const;  // e.g. "2 channels mixed down to mono" or "mono"
};

// Reads any format libsndfile reads, to float mono at its own rate (channels averaged). When
// `expected_rate` is given, a different rate is an error naming the file and both rates. Errors
// name the file: libsndfile's message when it cannot open or recognise it, no frames, NaN or
// infinite samples. A file cut short inside its data reads as the frames that are complete
// (libsndfile's behaviour); check_labels_within catches the labels that then overrun it.
Audio read_audio(const std::filesystem::path& path,
                 std::optional<double> expected_rate = std::nullopt,
                 AudioReadResult* result = nullptr);
// Same from bytes in memory (libsndfile virtual I/O); used by the fuzz target and tests.
Audio parse_audio(std::string_view bytes, const std::string& file,
                  std::optional<double> expected_rate = std::nullopt,
                  AudioReadResult* result = nullptr);

// Duration in seconds from the file's header alone (frames / rate), without decoding the
// samples: enough to check that audio and motion are synchronous. Errors as read_audio.
double read_audio_duration(const std::filesystem::path& path);

// 16-bit PCM WAV, atomic. Samples are clipped to [-1, 1] and rounded (no dither; deterministic);
// returns the number of samples that were clipped. A sample x becomes round(32768 x), limited to
// 32767, the inverse of libsndfile's read scaling, so write -> read is within 1/32768. Throws Error
// for NaN or infinite samples, no samples, or a rate that is not a positive whole number of Hz.
std::size_t write_wav16(const std::filesystem::path& path, const Audio& audio);

}  // namespace lasyn
