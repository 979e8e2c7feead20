#include "formats/npy.hpp"

#include <fmt/format.h>

#include <bit>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "core/files.hpp"

// Values are copied bit for bit in both directions, NaN and infinities included: an .npy file
// may hold any double, and a reader that needs finite values checks them itself.
namespace lasyn {
namespace {

constexpr std::string_view kMagic{"\x93NUMPY", 6};
constexpr std::size_t kVersionOffset = 6;
constexpr std::size_t kLengthOffset = 8;
constexpr std::size_t kAlignment = 64;
constexpr std::size_t kValueBytes = 8;
constexpr auto kMaxDimension = static_cast<std::uint64_t>(std::numeric_limits<Eigen::Index>::max());

enum class Order { Little, Big };

std::uint64_t load_le(const char* bytes, std::size_t n) {
  std::uint64_t value = 0;
  for (std::size_t i = n; i-- > 0;) value = value << 8 | static_cast<unsigned char>(bytes[i]);
  return value;
}

double load_double(const char* bytes, Order order) {
  std::uint64_t bits = 0;
  for (std::size_t i = 0; i < kValueBytes; ++i) {
    const std::size_t index = order == Order::Little ? kValueBytes - 1 - i : i;
    bits = bits << 8 | static_cast<unsigned char>(bytes[index]);
  }
  return std::bit_cast<double>(bits);
}

void append_le(std::string& out, std::uint64_t value, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) out.push_back(static_cast<char>(value >> (8 * i) & 0xff));
}

struct Header {
  Order order = Order::Little;
  bool fortran_order = false;
  std::vector<std::uint64_t> shape;
};

// The header is a Python dict literal, e.g. {'descr': '<f8', 'fortran_order': False,
// 'shape': (3, 4), }. This reads exactly the subset NumPy writes (any key order, any
// whitespace, optional trailing commas) and reports the byte of anything else.
class HeaderParser {
 public:
  HeaderParser(std::string_view text, std::size_t offset, const std::string& file)
      : text_(text), offset_(offset), file_(file) {}

  Header parse() {
    skip_space();
    expect('{', "the header must be a Python dict literal");
    skip_space();
    while (!consume('}')) {
      const int index = key();
      skip_space();
      expect(':', "expected ':' after a key");
      skip_space();
      value(index);
      skip_space();
      if (!consume(',')) {
        expect('}', "expected ',' or '}'");
        break;
      }
      skip_space();
    }
    for (int i = 0; i < kKeyCount; ++i) {
      if (!seen_[i]) fail(std::string("the header has no '") + kKeys[i] + "' key");
    }
    skip_space();
    if (pos_ != text_.size()) fail("unexpected text after the header dict");
    return header_;
  }

 private:
  static constexpr int kKeyCount = 3;
  static constexpr const char* kKeys[kKeyCount] = {"descr", "fortran_order", "shape"};

  // The index in kKeys of the next key, which must not repeat.
  int key() {
    const std::size_t at = pos_;
    const std::string name = string_literal();
    int index = 0;
    while (index < kKeyCount && name != kKeys[index]) ++index;
    if (index == kKeyCount) {
      fail_at(at, "unexpected key '" + name + "' (expected descr, fortran_order, shape)");
    }
    if (seen_[index]) fail_at(at, "key '" + name + "' repeats");
    seen_[index] = true;
    return index;
  }

  void value(int key_index) {
    if (key_index == 0) {
      descr();
    } else if (key_index == 1) {
      header_.fortran_order = boolean();
    } else {
      header_.shape = shape();
    }
  }

  void descr() {
    const std::size_t at = pos_;
    const std::string d = string_literal();
    if (d == "<f8") {
      header_.order = Order::Little;
    } else if (d == ">f8") {
      header_.order = Order::Big;
    } else if (d == "=f8") {
      // '=' means the writer's native order, which the file does not record.
      fail_at(at, "dtype '=f8' does not say its byte order; expected '<f8' or '>f8'");
    } else {
      fail_at(at, "dtype '" + d + "' is not supported; expected float64 ('<f8' or '>f8')");
    }
  }

  bool boolean() {
    for (const auto& [word, value] :
         {std::pair{std::string_view("True"), true}, {"False", false}}) {
      if (text_.substr(pos_, word.size()) == word) {
        pos_ += word.size();
        return value;
      }
    }
    fail("fortran_order must be True or False");
  }

  std::vector<std::uint64_t> shape() {
    const std::size_t at = pos_;
    expect('(', "shape must be a tuple");
    std::vector<std::uint64_t> dims;
    skip_space();
    while (!consume(')')) {
      if (dims.size() == 2) fail("arrays of more than two dimensions are not supported");
      dims.push_back(dimension());
      skip_space();
      // Python needs the comma of a one-element tuple: (3) is an int, not a shape.
      if (!consume(',')) {
        if (dims.size() == 1) fail("shape must be a tuple: a one-element tuple needs a comma");
        expect(')', "expected ',' or ')' in shape");
        break;
      }
      skip_space();
    }
    if (dims.empty()) fail_at(at, "0-dimensional arrays (shape ()) are not supported");
    return dims;
  }

  std::uint64_t dimension() {
    const std::size_t begin = pos_;
    std::uint64_t value = 0;
    while (pos_ < text_.size() && text_[pos_] >= '0' && text_[pos_] <= '9') {
      const auto digit = static_cast<std::uint64_t>(text_[pos_] - '0');
      if (value > (kMaxDimension - digit) / 10) fail_at(begin, "array dimension is too large");
      value = value * 10 + digit;
      ++pos_;
    }
    if (pos_ == begin) fail("expected a non-negative integer in shape");
    return value;
  }

  std::string string_literal() {
    if (pos_ >= text_.size() || (text_[pos_] != '\'' && text_[pos_] != '"')) {
      fail("expected a quoted string");
    }
    const char quote = text_[pos_];
    const std::size_t begin = ++pos_;
    while (pos_ < text_.size() && text_[pos_] != quote) {
      if (text_[pos_] == '\\' || text_[pos_] == '\n') fail("unsupported character in a string");
      ++pos_;
    }
    if (pos_ == text_.size()) fail_at(begin - 1, "unterminated string");
    return std::string(text_.substr(begin, pos_++ - begin));
  }

  void skip_space() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t' ||
                                   text_[pos_] == '\n' || text_[pos_] == '\r')) {
      ++pos_;
    }
  }

  bool consume(char c) {
    if (pos_ < text_.size() && text_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }

  void expect(char c, const char* message) {
    if (!consume(c)) fail(message);
  }

  [[noreturn]] void fail(const std::string& message) const { fail_at(pos_, message); }
  [[noreturn]] void fail_at(std::size_t pos, const std::string& message) const {
    throw Error::at_byte(file_, offset_ + pos, message);
  }

  std::string_view text_;
  std::size_t offset_;
  const std::string& file_;
  std::size_t pos_ = 0;
  bool seen_[kKeyCount] = {false, false, false};
  Header header_;
};

// Where the header text starts and how long it is, from the magic, version and length fields.
std::pair<std::size_t, std::size_t> header_span(std::string_view bytes, const std::string& file) {
  if (bytes.size() < kMagic.size() || bytes.substr(0, kMagic.size()) != kMagic) {
    throw Error::at_byte(file, 0, "not an .npy file (no \\x93NUMPY magic)");
  }
  if (bytes.size() < kLengthOffset) throw Error::at_byte(file, bytes.size(), "truncated header");
  const auto major = static_cast<unsigned char>(bytes[kVersionOffset]);
  const auto minor = static_cast<unsigned char>(bytes[kVersionOffset + 1]);
  if (minor != 0 || major < 1 || major > 3) {
    throw Error::at_byte(file, kVersionOffset,
                         fmt::format("unsupported .npy version {}.{} (expected 1.0, 2.0 or 3.0)",
                                     static_cast<int>(major), static_cast<int>(minor)));
  }
  // Version 1.0 stores the header length in 2 bytes, later versions in 4.
  const std::size_t length_bytes = major == 1 ? 2 : 4;
  const std::size_t start = kLengthOffset + length_bytes;
  if (bytes.size() < start) throw Error::at_byte(file, bytes.size(), "truncated header");
  const std::uint64_t length = load_le(bytes.data() + kLengthOffset, length_bytes);
  if (length > bytes.size() - start) {
    throw Error::at_byte(file, kLengthOffset,
                         fmt::format("header length {} runs past the end of the {}-byte file",
                                     length, bytes.size()));
  }
  return {start, static_cast<std::size_t>(length)};
}

std::string shape_text(const std::vector<std::uint64_t>& shape) {
  if (shape.size() == 1) return fmt::format("({},)", shape[0]);
  return fmt::format("({}, {})", shape[0], shape[1]);
}

void check_data_size(const Header& h, std::size_t data_start, std::size_t data_bytes,
                     const std::string& file) {
  const std::uint64_t rows = h.shape[0], cols = h.shape.size() == 2 ? h.shape[1] : 1;
  const std::uint64_t values = data_bytes / kValueBytes;
  // Compared without forming rows * cols, which a hostile shape can overflow.
  const bool fits = data_bytes % kValueBytes == 0 &&
                    (cols == 0 ? values == 0 : rows <= values / cols && rows * cols == values);
  if (!fits) {
    throw Error::at_byte(file, data_start,
                         fmt::format("shape {} needs {} x {} float64 values, but the data holds {} "
                                     "bytes",
                                     shape_text(h.shape), rows, cols, data_bytes));
  }
}

}  // namespace

std::string format_npy(const Eigen::MatrixXd& matrix) {
  std::string header =
      fmt::format("{{'descr': '<f8', 'fortran_order': False, 'shape': ({}, {}), }}", matrix.rows(),
                  matrix.cols());
  // Spaces and a final newline bring the data to a 64-byte boundary, as NumPy aligns it.
  const std::size_t prelude = kLengthOffset + 2;
  const std::size_t unpadded = prelude + header.size() + 1;
  header.append((kAlignment - unpadded % kAlignment) % kAlignment, ' ');
  header.push_back('\n');

  std::string out(kMagic);
  out.push_back('\x01');
  out.push_back('\x00');
  append_le(out, header.size(), 2);
  out += header;
  out.reserve(out.size() + static_cast<std::size_t>(matrix.size()) * kValueBytes);
  // No row loop over an empty matrix: a shape of (10^10, 0) has no values but many rows.
  for (Eigen::Index r = 0; matrix.size() > 0 && r < matrix.rows(); ++r) {
    for (Eigen::Index c = 0; c < matrix.cols(); ++c) {
      append_le(out, std::bit_cast<std::uint64_t>(matrix(r, c)), kValueBytes);
    }
  }
  return out;
}

void write_npy(const std::filesystem::path& path, const Eigen::MatrixXd& matrix) {
  write_file(path, format_npy(matrix));
}

Eigen::MatrixXd parse_npy(std::string_view bytes, const std::string& file) {
  const auto [start, length] = header_span(bytes, file);
  const Header h = HeaderParser(bytes.substr(start, length), start, file).parse();
  const std::size_t data_start = start + length;
  check_data_size(h, data_start, bytes.size() - data_start, file);

  const auto rows = static_cast<Eigen::Index>(h.shape[0]);
  const auto cols = static_cast<Eigen::Index>(h.shape.size() == 2 ? h.shape[1] : 1);
  Eigen::MatrixXd matrix(rows, cols);
  const char* data = bytes.data() + data_start;
  for (Eigen::Index i = 0; i < matrix.size(); ++i) {
    const double value = load_double(data + static_cast<std::size_t>(i) * kValueBytes, h.order);
    // Fortran order is Eigen's own column-major layout; C order is row-major.
    if (h.fortran_order) {
      matrix.data()[i] = value;
    } else {
      matrix(i / cols, i % cols) = value;
    }
  }
  return matrix;
}

Eigen::MatrixXd read_npy(const std::filesystem::path& path) {
  return parse_npy(read_file(path), path.string());
}

}  // namespace lasyn
