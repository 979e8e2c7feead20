// The visual summary: whatever parses must write back to JSON that parses to the same values, and
// so writes the same JSON again, since the run report reads what the stages wrote.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "core/error.hpp"
#include "formats/visual_summary_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  lasyn::VisualPrepareSummary parsed;
  try {
    parsed = lasyn::parse_visual_summary(text, "summary.json");
  } catch (const lasyn::Error&) {
    return 0;
  }
  const std::string written = lasyn::visual_summary_json(parsed).dump();
  if (lasyn::visual_summary_json(lasyn::parse_visual_summary(written, "summary.json")).dump() !=
      written)
    std::abort();
  return 0;
}
