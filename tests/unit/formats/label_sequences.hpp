#pragma once

// Transcriptions for tests: consecutive labels from (name, seconds) pairs, starting at 0.

#include <string>
#include <utility>
#include <vector>

#include "formats/htk_label.hpp"

namespace lasyn {

inline std::vector<Label> consecutive_labels(
    const std::vector<std::pair<std::string, double>>& units) {
  std::vector<Label> labels;
  std::int64_t t = 0;
  for (const auto& [name, seconds] : units) {
    const std::int64_t end = t + to_htk_units(seconds);
    labels.push_back({t, end, name, std::nullopt});
    t = end;
  }
  return labels;
}

}  // namespace lasyn
