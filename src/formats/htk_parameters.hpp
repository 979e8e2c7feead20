#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace lasyn {

// HTK parameter files (HTS's .cmp training vectors, and any other float feature file): a 12-byte
// header, nSamples (int32), sampPeriod (int32, 100 ns units), sampSize (int16, bytes per frame)
// and parmKind (int16), followed by nSamples frames of sampSize / 4 float32 values.
//
// Byte order: the HTS demo scripts set NATURALREADORDER = T and NATURALWRITEORDER = T in their
// HTK configuration, so HTS reads and writes these files in the machine's natural byte order,
// little-endian on x86, rather than HTK's default big-endian. lasyn writes little-endian by
// default to match, and detects the order when reading.
enum class ByteOrder { Little, Big };
inline constexpr ByteOrder kHtsDemoByteOrder = ByteOrder::Little;
inline constexpr std::int16_t kHtkUser = 9;  // base kind USER: arbitrary float vectors

// parmKind qualifiers whose files are laid out differently; lasyn rejects both.
inline constexpr std::int16_t kHtkCompressed = 0x400;  // _C: 16-bit compressed values
inline constexpr std::int16_t kHtkCrc = 0x1000;        // _K: trailing CRC checksum

struct HtkParameters {
  std::int32_t sample_period = 50000;  // 100 ns units (50000 = 5 ms)
  std::int16_t parm_kind = kHtkUser;
  int dimension = 0;        // floats per frame
  std::vector<float> data;  // frames x dimension, row-major

  std::size_t frames() const;
  friend bool operator==(const HtkParameters&, const HtkParameters&) = default;
};

// Byte order: detected from the header when `order` is nullopt (the order in which
// nSamples*sampSize+12 equals the byte count; when both are, the one whose header is valid,
// little-endian first); error when neither order is consistent. Errors name the byte offset
// ("FILE: byte N: ..."). Rejects empty files (zero frames: useless for training), compressed
// and CRC files, integer base kinds (WAVEFORM, IREFC, DISCRETE) and NaN or infinite values.
// HTS's -1e10 marker for unvoiced log F0 is finite and accepted.
HtkParameters parse_htk_parameters(std::string_view bytes, const std::string& file,
                                   std::optional<ByteOrder> order = std::nullopt);
HtkParameters read_htk_parameters(const std::filesystem::path& path,
                                  std::optional<ByteOrder> order = std::nullopt);

// Bytes that parse_htk_parameters reads back to equal parameters. Throws Error for parameters
// that it would reject, or that do not fit the header's fields.
std::string format_htk_parameters(const HtkParameters& p, ByteOrder order = kHtsDemoByteOrder);
void write_htk_parameters(const std::filesystem::path& path, const HtkParameters& p,
                          ByteOrder order = kHtsDemoByteOrder);  // atomic

}  // namespace lasyn
