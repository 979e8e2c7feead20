// The analysis's inputs, ratings.csv and participants.csv: any bytes give records or a
// lasyn::Error, never a crash.
#include <cstdint>
#include <string_view>

#include "analysis/rating_table.hpp"
#include "core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    lasyn::parse_ratings_csv(text, "ratings.csv");
  } catch (const lasyn::Error&) {
  }
  try {
    lasyn::parse_participants_csv(text, "participants.csv");
  } catch (const lasyn::Error&) {
  }
  return 0;
}
