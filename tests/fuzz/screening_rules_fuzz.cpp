// --exclude's rules: whatever parses must format to text that parses to the same rules.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "core/error.hpp"
#include "study/screening_rules.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const std::string written = lasyn::format_screening_rules(lasyn::parse_screening_rules(text));
    if (lasyn::format_screening_rules(lasyn::parse_screening_rules(written)) != written)
      std::abort();
  } catch (const lasyn::Error&) {
  }
  return 0;
}
