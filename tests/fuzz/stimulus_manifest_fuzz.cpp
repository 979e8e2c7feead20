// Stimulus manifests: whatever parses must write back to JSON that parses to the same values,
// and so writes the same JSON again, since the report and the study read what the batch wrote.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "core/error.hpp"
#include "formats/stimulus_manifest.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  lasyn::StimulusManifest parsed;
  try {
    parsed = lasyn::parse_stimulus_manifest(text, "manifest.json");
  } catch (const lasyn::Error&) {
    return 0;
  }
  const std::string written = lasyn::stimulus_manifest_json(parsed);
  const lasyn::StimulusManifest again = lasyn::parse_stimulus_manifest(written, "manifest.json");
  if (lasyn::stimulus_manifest_json(again) != written) std::abort();
  lasyn::stimulus_manifest_csv(again);
  return 0;
}
