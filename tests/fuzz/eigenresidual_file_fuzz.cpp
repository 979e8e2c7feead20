// Eigenresidual files: whatever parse_eigenresidual accepts, format_eigenresidual must write
// and parse_eigenresidual must read back, and formatting is then a fixed point (nine
// significant digits read back to a double that prints as the same nine digits).
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "core/error.hpp"
#include "formats/eigenresidual_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  lasyn::Eigenresidual eigenresidual;
  try {
    eigenresidual = lasyn::parse_eigenresidual(text, "fuzz.txt");
  } catch (const lasyn::Error&) {
    return 0;
  }
  if (eigenresidual.waveform.size() != 2 * eigenresidual.period()) std::abort();
  const std::string formatted = lasyn::format_eigenresidual(eigenresidual);
  const lasyn::Eigenresidual back = lasyn::parse_eigenresidual(formatted, "formatted.txt");
  if (back.sample_rate != eigenresidual.sample_rate ||
      back.normalised_f0 != eigenresidual.normalised_f0 ||
      back.waveform.size() != eigenresidual.waveform.size() ||
      lasyn::format_eigenresidual(back) != formatted) {
    std::abort();
  }
  return 0;
}
