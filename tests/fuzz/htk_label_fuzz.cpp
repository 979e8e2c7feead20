// Labels: whatever parse_labels accepts, format_labels must write and parse_labels must read
// back to the same labels.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "core/error.hpp"
#include "formats/htk_label.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::vector<lasyn::Label> labels;
  try {
    labels = lasyn::parse_labels(text, "fuzz.lab");
  } catch (const lasyn::Error&) {
    return 0;
  }
  if (lasyn::parse_labels(lasyn::format_labels(labels), "formatted.lab") != labels) std::abort();
  lasyn::check_labels_within(labels, labels.back().end, 0, "fuzz.wav");
  return 0;
}
