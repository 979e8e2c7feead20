// Audio: parse_audio on arbitrary bytes either throws lasyn::Error or returns mono samples
// that are all finite, with a result that agrees.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "core/error.hpp"
#include "formats/audio_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  lasyn::AudioReadResult result;
  lasyn::Audio audio;
  try {
    audio = lasyn::parse_audio(bytes, "fuzz.wav", std::nullopt, &result);
  } catch (const lasyn::Error&) {
    return 0;
  }
  if (audio.samples.empty() || !(audio.sample_rate > 0) || result.channels < 1) std::abort();
  if (result.mixed_down != (result.channels > 1) || result.format.empty()) std::abort();
  for (const float sample : audio.samples) {
    if (!std::isfinite(sample)) std::abort();
  }
  return 0;
}
