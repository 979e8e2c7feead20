// WORK/audio/model.json: whatever parse_audio_model accepts, format_audio_model must write and
// parse_audio_model must read back to the same text.
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "core/error.hpp"
#include "formats/audio_model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  lasyn::AudioModel model;
  try {
    model = lasyn::parse_audio_model(text, "model.json");
  } catch (const lasyn::Error&) {
    return 0;
  }
  const std::string formatted = lasyn::format_audio_model(model);
  const lasyn::AudioModel back = lasyn::parse_audio_model(formatted, "formatted.json");
  if (lasyn::format_audio_model(back) != formatted) std::abort();
  return 0;
}
