// A run's timings (RUN/timings.json), read back as the run report reads it (json_round_trip.hpp).
#include "formats/run_timings_file.hpp"
#include "tests/fuzz/json_round_trip.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return lasyn::json_round_trip(data, size, "timings.json", lasyn::parse_run_timings,
                                lasyn::run_timings_json);
}
