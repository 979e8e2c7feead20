// The voice summary (WORK/MODALITY/voice/summary.json), read back as the run report reads it
// (json_round_trip.hpp).
#include "formats/voice_summary_file.hpp"
#include "tests/fuzz/json_round_trip.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return lasyn::json_round_trip(data, size, "summary.json", lasyn::parse_voice_summary,
                                lasyn::voice_summary_json);
}
