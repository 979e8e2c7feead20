// Full-context label names: whatever parse_full_context accepts, format_full_context must write
// back byte for byte; and any bytes as an HTK label file become full contexts or an Error.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "core/error.hpp"
#include "formats/laughter_context.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const lasyn::FullContext context = lasyn::parse_full_context(text);
    if (lasyn::format_full_context(context) != text) std::abort();
    if (lasyn::context_unit(text) != context.units[2]) std::abort();
  } catch (const lasyn::Error&) {
  }
  try {
    const auto labels = lasyn::parse_labels(text, "fuzz.lab");
    const auto names = lasyn::full_context_names(labels, {{"N", "sil"}, 0.2}, "fuzz.lab");
    for (const std::string& name : names)
      if (lasyn::format_full_context(lasyn::parse_full_context(name)) != name) std::abort();
  } catch (const lasyn::Error&) {
  }
  return 0;
}
