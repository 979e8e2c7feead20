#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "core/error.hpp"

namespace lasyn {

// Walks a text buffer line by line (LF or CRLF), keeping the 1-based number of the current line
// so that parsers can report exactly where input went wrong. Works on a view: the buffer must
// outlive the reader.
class TextLines {
 public:
  TextLines(std::string_view text, std::string file) : text_(text), file_(std::move(file)) {}

  // The next line without its terminator, or nullopt at the end of the buffer.
  std::optional<std::string_view> next();
  std::size_t line_number() const { return line_; }
  const std::string& file() const { return file_; }

  // An Error located at the current line.
  Error error(const std::string& message) const { return Error(file_, line_, message); }

 private:
  std::string_view text_;
  std::string file_;
  std::size_t pos_ = 0;
  std::size_t line_ = 0;
};

// Splits off the next whitespace-separated token of `rest` (spaces, tabs); empty when none is left.
std::string_view next_token(std::string_view& rest);

// Whole-token conversions with std::from_chars. They reject partial matches ("1.5x"), and the
// double version also rejects NaN and infinities, which no lasyn file format allows.
std::optional<double> parse_finite_double(std::string_view token);
std::optional<std::int64_t> parse_int64(std::string_view token);

// A token for an error message between single quotes, cut to its first 40 characters (then
// "...") so that garbage input still gives a readable line.
std::string quoted_token(std::string_view token);

// Shortest text that reads back to exactly the same double (std::to_chars), so that
// write -> read round-trips bit for bit.
std::string format_double(double value);

}  // namespace lasyn
