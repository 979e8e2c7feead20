// The visual summary (WORK/visual/summary.json), read back as the run report reads it
// (json_round_trip.hpp).
#include "formats/visual_summary_file.hpp"
#include "tests/fuzz/json_round_trip.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return lasyn::json_round_trip(data, size, "summary.json", lasyn::parse_visual_summary,
                                lasyn::visual_summary_json);
}
