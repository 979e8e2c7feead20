// A run's timings: whatever parses must write back to JSON that parses to the same values, and so
// writes the same JSON again, since the run report reads what the stages wrote.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "core/error.hpp"
#include "formats/run_timings_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  lasyn::RunTimings parsed;
  try {
    parsed = lasyn::parse_run_timings(text, "timings.json");
  } catch (const lasyn::Error&) {
    return 0;
  }
  const std::string written = lasyn::run_timings_json(parsed).dump();
  if (lasyn::run_timings_json(lasyn::parse_run_timings(written, "timings.json")).dump() != written)
    std::abort();
  return 0;
}
