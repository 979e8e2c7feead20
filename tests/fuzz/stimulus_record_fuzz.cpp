// Stimulus records: whatever parses must print back to a record that parses to the same values,
// since a batch rerun compares records it reads with records it would write.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "core/error.hpp"
#include "formats/stimulus_record.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  lasyn::StimulusRecord record;
  try {
    record = lasyn::parse_stimulus_record(text, "record.json");
  } catch (const lasyn::Error&) {
    return 0;
  }
  const lasyn::StimulusRecord again =
      lasyn::parse_stimulus_record(lasyn::stimulus_record_json(record).dump(), "record.json");
  if (again.recipe != record.recipe || again.sha256 != record.sha256 ||
      again.bytes != record.bytes || again.frames != record.frames ||
      again.motion != record.motion || again.visual_voice != record.visual_voice)
    std::abort();
  return 0;
}
