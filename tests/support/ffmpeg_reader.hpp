#pragma once

// FFmpeg as the independent decoder of the media files lasyn writes.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace lasyn::testing_support {

// The file's sound as ffmpeg decodes it: mono float samples, resampled to `rate` (by default
// 48 kHz), or at the stream's own rate when `rate` is empty.
std::vector<float> ffmpeg_audio(const std::filesystem::path& file, std::optional<int> rate = 48000);

// Every coded picture, decoded to raw `pix_fmt` bytes (rgb24, gray, gbrpf32le, ...) one after
// the other, with no frame-rate conversion.
std::string ffmpeg_pictures(const std::filesystem::path& file, const std::string& pix_fmt);

// ffmpeg's framemd5 of one stream ("a", "v") copied without decoding: per packet the
// timestamps, size and an MD5 of its bytes, without the header comments that name the input.
std::string ffmpeg_packet_hashes(const std::filesystem::path& file, const std::string& stream);

}  // namespace lasyn::testing_support
