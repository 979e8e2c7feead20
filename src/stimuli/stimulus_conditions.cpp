#include "stimuli/stimulus_conditions.hpp"

#include <algorithm>

#include "core/error.hpp"

namespace lasyn {

std::vector<StimulusCondition> parse_conditions(std::string_view list) {
  std::array<bool, kStimulusConditions.size()> wanted{};
  std::size_t at = 0;
  while (at <= list.size()) {
    const std::size_t comma = std::min(list.find(',', at), list.size());
    const std::string_view name = list.substr(at, comma - at);
    const auto* found = std::find_if(kStimulusConditions.begin(), kStimulusConditions.end(),
                                     [&](const StimulusCondition& c) { return c.name == name; });
    if (found == kStimulusConditions.end())
      throw Error("--conditions: unknown condition '" + std::string(name) + "' (C1, C2, C3, C4)");
    bool& seen = wanted[static_cast<std::size_t>(found - kStimulusConditions.begin())];
    if (seen) throw Error("--conditions: " + std::string(name) + " is given twice");
    seen = true;
    at = comma + 1;
  }
  std::vector<StimulusCondition> conditions;
  for (std::size_t c = 0; c < wanted.size(); ++c) {
    if (wanted[c]) conditions.push_back(kStimulusConditions[c]);
  }
  return conditions;
}

}  // namespace lasyn
