// HTK parameters: whatever parse_htk_parameters accepts, in either byte order or detected,
// format_htk_parameters must write in both orders and parsing must read back unchanged.
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string_view>

#include "core/error.hpp"
#include "formats/htk_parameters.hpp"

namespace {

void check_round_trip(std::string_view bytes, std::optional<lasyn::ByteOrder> order) {
  lasyn::HtkParameters p;
  try {
    p = lasyn::parse_htk_parameters(bytes, "fuzz.cmp", order);
  } catch (const lasyn::Error&) {
    return;
  }
  for (const auto written : {lasyn::ByteOrder::Little, lasyn::ByteOrder::Big}) {
    const std::string formatted = lasyn::format_htk_parameters(p, written);
    if (lasyn::parse_htk_parameters(formatted, "formatted.cmp") != p) std::abort();
    if (lasyn::parse_htk_parameters(formatted, "formatted.cmp", written) != p) std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  check_round_trip(bytes, std::nullopt);
  check_round_trip(bytes, lasyn::ByteOrder::Little);
  check_round_trip(bytes, lasyn::ByteOrder::Big);
  return 0;
}
