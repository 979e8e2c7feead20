// HTS voices: whatever parse_htsvoice accepts, format_htsvoice must write, and parsing that must
// give the same voice back. Tree walks over an accepted voice must not crash either.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "core/error.hpp"
#include "formats/htsvoice.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  lasyn::HtsVoice voice;
  try {
    voice = lasyn::parse_htsvoice(bytes, "fuzz.htsvoice");
  } catch (const lasyn::Error&) {
    return 0;
  }
  if (lasyn::parse_htsvoice(lasyn::format_htsvoice(voice), "formatted.htsvoice") != voice)
    std::abort();
  // A tree walk may find that no tree serves the label (an Error), but must not fail otherwise.
  for (const lasyn::HtsTree& tree : voice.duration.trees) {
    try {
      lasyn::find_hts_pdf(voice.duration, tree.state, "x^x-a+b=c");
    } catch (const lasyn::Error&) {
    }
  }
  return 0;
}
