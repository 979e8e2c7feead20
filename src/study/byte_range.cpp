#include "study/byte_range.hpp"

#include <algorithm>
#include <charconv>
#include <optional>

namespace lasyn {
namespace {

std::optional<std::uint64_t> number(std::string_view text) {
  if (text.empty()) return std::nullopt;
  std::uint64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

}  // namespace

ByteRange resolve_byte_range(std::string_view header, std::uint64_t size) {
  constexpr std::string_view prefix = "bytes=";
  if (header.substr(0, prefix.size()) != prefix) return {};
  const std::string_view spec = header.substr(prefix.size());
  const std::size_t dash = spec.find('-');
  if (dash == std::string_view::npos || spec.find(',') != std::string_view::npos) return {};
  const auto first = number(spec.substr(0, dash)), last = number(spec.substr(dash + 1));
  constexpr ByteRange unsatisfiable{ByteRange::Kind::unsatisfiable};
  if (!first) {  // "-N": the last N bytes
    if (!last) return {};
    if (*last == 0 || size == 0) return unsatisfiable;
    return {ByteRange::Kind::partial, size - std::min(*last, size), size - 1};
  }
  if (!last && dash + 1 != spec.size()) return {};
  if (last && *last < *first) return {};
  if (*first >= size) return unsatisfiable;
  return {ByteRange::Kind::partial, *first, last ? std::min(*last, size - 1) : size - 1};
}

}  // namespace lasyn
