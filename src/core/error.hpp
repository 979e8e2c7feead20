#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace lasyn {

// The one error type of the project. Its message always says where the problem is, in the
// compiler-style form users can click on: "corpus/bvh/laugh_012.bvh:57: expected 105 channel
// values, found 99". The command line prints what() on one line and exits non-zero.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
  // "FILE: MESSAGE"
  Error(const std::string& file, const std::string& message);
  // "FILE:LINE: MESSAGE" (lines count from 1)
  Error(const std::string& file, std::size_t line, const std::string& message);

  // "FILE: byte OFFSET: MESSAGE", for binary formats.
  static Error at_byte(const std::string& file, std::uint64_t offset, const std::string& message);
};

}  // namespace lasyn
