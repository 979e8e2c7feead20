#include "core/error.hpp"

#include <fmt/format.h>

namespace lasyn {

Error::Error(const std::string& file, const std::string& message)
    : std::runtime_error(file + ": " + message) {}

Error::Error(const std::string& file, std::size_t line, const std::string& message)
    : std::runtime_error(fmt::format("{}:{}: {}", file, line, message)) {}

Error Error::at_byte(const std::string& file, std::uint64_t offset, const std::string& message) {
  return Error(file, fmt::format("byte {}: {}", offset, message));
}

}  // namespace lasyn
