// model.json: whatever parse_visual_model accepts, format_visual_model must write and
// parse_visual_model must read back to the same text, hence the same doubles (the text is the
// shortest that reads back to each double, so equal text means equal bits).
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "core/error.hpp"
#include "formats/visual_model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  lasyn::VisualModel model;
  try {
    model = lasyn::parse_visual_model(text, "model.json");
  } catch (const lasyn::Error&) {
    return 0;
  }
  const std::string formatted = lasyn::format_visual_model(model);
  const lasyn::VisualModel back = lasyn::parse_visual_model(formatted, "formatted.json");
  if (lasyn::format_visual_model(back) != formatted || back.markers != model.markers ||
      back.gmm_classes != model.gmm_classes || back.units != model.units) {
    std::abort();
  }
  return 0;
}
