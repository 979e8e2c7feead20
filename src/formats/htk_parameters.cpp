#include "formats/htk_parameters.hpp"

#include <fmt/format.h>

#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "core/error.hpp"
#include "core/files.hpp"

namespace lasyn {
namespace {

constexpr std::size_t kHeaderBytes = 12;
constexpr std::uint64_t kPeriodOffset = 4;
constexpr std::uint64_t kSizeOffset = 8;
constexpr std::uint64_t kKindOffset = 10;
constexpr int kMaxDimension = std::numeric_limits<std::int16_t>::max() / 4;
constexpr std::int16_t kBaseKindMask = 0x3f;
constexpr std::int16_t kWaveform = 0, kIrefc = 5, kDiscrete = 10;

struct Header {
  std::int32_t samples = 0;
  std::int32_t period = 0;
  std::int16_t sample_size = 0;
  std::int16_t kind = 0;
};

struct Problem {
  std::uint64_t offset = 0;
  std::string message;
};

const char* order_name(ByteOrder order) {
  return order == ByteOrder::Little ? "little-endian" : "big-endian";
}

template <std::size_t N>
std::uint64_t load(const char* bytes, ByteOrder order) {
  std::array<unsigned char, N> b;
  std::memcpy(b.data(), bytes, N);
  std::uint64_t value = 0;
  for (std::size_t i = 0; i < N; ++i) {
    const std::size_t index = order == ByteOrder::Little ? N - 1 - i : i;
    value = value << 8 | b[index];
  }
  return value;
}

template <std::size_t N>
void store(std::string& out, std::uint64_t value, ByteOrder order) {
  std::array<char, N> b;
  for (std::size_t i = 0; i < N; ++i) {
    const std::size_t index = order == ByteOrder::Little ? i : N - 1 - i;
    b[index] = static_cast<char>(value >> (8 * i) & 0xff);
  }
  out.append(b.data(), N);
}

Header read_header(std::string_view bytes, ByteOrder order) {
  Header h;
  h.samples = static_cast<std::int32_t>(load<4>(bytes.data(), order));
  h.period = static_cast<std::int32_t>(load<4>(bytes.data() + kPeriodOffset, order));
  h.sample_size = static_cast<std::int16_t>(load<2>(bytes.data() + kSizeOffset, order));
  h.kind = static_cast<std::int16_t>(load<2>(bytes.data() + kKindOffset, order));
  return h;
}

std::int64_t declared_data_bytes(const Header& h) {
  return static_cast<std::int64_t>(h.samples) * h.sample_size;
}

bool size_consistent(const Header& h, std::size_t byte_count) {
  const std::int64_t data = declared_data_bytes(h);
  return data >= 0 && static_cast<std::uint64_t>(data) + kHeaderBytes == byte_count;
}

std::string describe_size(const Header& h, ByteOrder order) {
  return fmt::format("{}: {} frames of {} bytes", order_name(order), h.samples, h.sample_size);
}

std::optional<Problem> kind_problem(std::int16_t kind) {
  if (kind & kHtkCompressed) {
    return Problem{kKindOffset, "compressed parameters (_C qualifier) are not supported"};
  }
  if (kind & kHtkCrc) {
    return Problem{kKindOffset, "CRC-checked parameters (_K qualifier) are not supported"};
  }
  const auto base = static_cast<std::int16_t>(kind & kBaseKindMask);
  if (base == kWaveform || base == kIrefc || base == kDiscrete) {
    return Problem{kKindOffset,
                   fmt::format("parameter kind {} holds 16-bit integers, not float vectors; "
                               "not supported",
                               kind)};
  }
  return std::nullopt;
}

// Why a header cannot describe a useful file of float frames; nullopt when it can.
std::optional<Problem> header_problem(const Header& h) {
  if (h.period <= 0) {
    return Problem{kPeriodOffset, fmt::format("sample period {} is not positive", h.period)};
  }
  if (h.sample_size <= 0 || h.sample_size % 4 != 0) {
    return Problem{
        kSizeOffset,
        fmt::format("sample size {} is not a positive multiple of 4 bytes (float32 values)",
                    h.sample_size)};
  }
  if (auto problem = kind_problem(h.kind)) return problem;
  if (h.samples == 0)
    return Problem{0, "no frames: an empty parameter file is useless for training"};
  return std::nullopt;
}

ByteOrder detect_order(std::string_view bytes, const std::string& file) {
  const Header little = read_header(bytes, ByteOrder::Little);
  const Header big = read_header(bytes, ByteOrder::Big);
  const bool little_fits = size_consistent(little, bytes.size());
  const bool big_fits = size_consistent(big, bytes.size());
  // A header can fit in both orders only by coincidence; then trust the one that is valid.
  if (little_fits && big_fits) {
    return header_problem(little) && !header_problem(big) ? ByteOrder::Big : ByteOrder::Little;
  }
  if (little_fits) return ByteOrder::Little;
  if (big_fits) return ByteOrder::Big;
  throw Error::at_byte(
      file, 0,
      fmt::format("the header matches the file's {} data bytes in neither byte order ({}; {})",
                  bytes.size() - kHeaderBytes, describe_size(little, ByteOrder::Little),
                  describe_size(big, ByteOrder::Big)));
}

ByteOrder choose_order(std::string_view bytes, const std::string& file,
                       std::optional<ByteOrder> order) {
  if (!order) return detect_order(bytes, file);
  const Header h = read_header(bytes, *order);
  if (!size_consistent(h, bytes.size())) {
    throw Error::at_byte(file, 0,
                         fmt::format("the header ({}) does not match the file's {} data bytes",
                                     describe_size(h, *order), bytes.size() - kHeaderBytes));
  }
  return *order;
}

std::string encode(const HtkParameters& p, ByteOrder order, const std::string& where) {
  if (p.dimension <= 0 || p.dimension > kMaxDimension) {
    throw Error(where, fmt::format("dimension {} is not in 1..{}", p.dimension, kMaxDimension));
  }
  const auto dimension = static_cast<std::size_t>(p.dimension);
  if (p.data.size() % dimension != 0) {
    throw Error(where,
                fmt::format("{} values do not make whole frames of {}", p.data.size(), dimension));
  }
  if (p.frames() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
    throw Error(where, fmt::format("{} frames do not fit in the header", p.frames()));
  }
  const Header h{static_cast<std::int32_t>(p.frames()), p.sample_period,
                 static_cast<std::int16_t>(p.dimension * 4), p.parm_kind};
  if (const auto problem = header_problem(h)) throw Error(where, problem->message);
  std::string out;
  out.reserve(kHeaderBytes + 4 * p.data.size());
  store<4>(out, static_cast<std::uint32_t>(h.samples), order);
  store<4>(out, static_cast<std::uint32_t>(h.period), order);
  store<2>(out, static_cast<std::uint16_t>(h.sample_size), order);
  store<2>(out, static_cast<std::uint16_t>(h.kind), order);
  for (std::size_t i = 0; i < p.data.size(); ++i) {
    if (!std::isfinite(p.data[i])) {
      throw Error(where, fmt::format("value {} is not finite", i));
    }
    store<4>(out, std::bit_cast<std::uint32_t>(p.data[i]), order);
  }
  return out;
}

}  // namespace

std::size_t HtkParameters::frames() const {
  return dimension > 0 ? data.size() / static_cast<std::size_t>(dimension) : 0;
}

HtkParameters parse_htk_parameters(std::string_view bytes, const std::string& file,
                                   std::optional<ByteOrder> order) {
  if (bytes.size() < kHeaderBytes) {
    throw Error::at_byte(
        file, bytes.size(),
        fmt::format("file ends inside the 12-byte HTK header ({} bytes)", bytes.size()));
  }
  const ByteOrder chosen = choose_order(bytes, file, order);
  const Header h = read_header(bytes, chosen);
  if (const auto problem = header_problem(h)) {
    throw Error::at_byte(file, problem->offset, problem->message);
  }
  HtkParameters p;
  p.sample_period = h.period;
  p.parm_kind = h.kind;
  p.dimension = h.sample_size / 4;
  // The size was checked against the byte count, so this allocation is bounded by the input.
  p.data.resize((bytes.size() - kHeaderBytes) / 4);
  for (std::size_t i = 0; i < p.data.size(); ++i) {
    const std::size_t offset = kHeaderBytes + 4 * i;
    const float value =
        std::bit_cast<float>(static_cast<std::uint32_t>(load<4>(bytes.data() + offset, chosen)));
    if (!std::isfinite(value)) {
      const auto dimension = static_cast<std::size_t>(p.dimension);
      throw Error::at_byte(file, offset,
                           fmt::format("frame {}, value {} is {}", i / dimension, i % dimension,
                                       std::isnan(value) ? "NaN" : "infinite"));
    }
    p.data[i] = value;
  }
  return p;
}

HtkParameters read_htk_parameters(const std::filesystem::path& path,
                                  std::optional<ByteOrder> order) {
  return parse_htk_parameters(read_file(path), path.string(), order);
}

std::string format_htk_parameters(const HtkParameters& p, ByteOrder order) {
  return encode(p, order, "HTK parameters");
}

void write_htk_parameters(const std::filesystem::path& path, const HtkParameters& p,
                          ByteOrder order) {
  write_file(path, encode(p, order, path.string()));
}

}  // namespace lasyn
