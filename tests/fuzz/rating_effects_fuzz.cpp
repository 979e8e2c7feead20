// The --effects text of lasyn study simulate and power: whatever parse_rating_effects accepts
// is finite effects of well-formed condition names, which format_rating_effects writes back
// to text that parses to the same; anything else is an Error on one line.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "analysis/rating_model.hpp"
#include "core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  lasyn::RatingEffects effects;
  try {
    effects = lasyn::parse_rating_effects(text);
  } catch (const lasyn::Error& e) {
    if (std::string_view(e.what()).find('\n') != std::string_view::npos) std::abort();
    return 0;
  }
  if (effects.empty()) std::abort();
  for (const auto& [name, effect] : effects)
    if (name.empty() || !std::isfinite(effect)) std::abort();
  if (lasyn::parse_rating_effects(lasyn::format_rating_effects(effects)) != effects) std::abort();
  return 0;
}
