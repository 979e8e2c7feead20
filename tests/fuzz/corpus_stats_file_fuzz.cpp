// The corpus statistics (corpus-stats.json), read back as the run report reads it
// (json_round_trip.hpp).
#include "formats/corpus_stats_file.hpp"
#include "tests/fuzz/json_round_trip.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return lasyn::json_round_trip(data, size, "corpus-stats.json", lasyn::parse_corpus_stats,
                                lasyn::corpus_stats_json);
}
