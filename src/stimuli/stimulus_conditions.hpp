#pragma once

// The four stimulus conditions of the perception test (the paper's Table 1): which facial
// motion and which sound each video combines.
//
//                      original audio   synthesized audio
//   original motion          C1                C2
//   synthesized motion       C3                C4
#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace lasyn {

struct StimulusCondition {
  std::string_view name;  // "C1" .. "C4": also the stimuli's subdirectory
  bool synthesized_motion, synthesized_audio;
  std::string_view description;  // "original motion · synthesized audio"
};

inline constexpr std::array<StimulusCondition, 4> kStimulusConditions{{
    {"C1", false, false, "original motion · original audio"},
    {"C2", false, true, "original motion · synthesized audio"},
    {"C3", true, false, "synthesized motion · original audio"},
    {"C4", true, true, "synthesized motion · synthesized audio"},
}};

// "C1,C3" -> those conditions, in C1..C4 order whatever the order given. Throws Error for an
// unknown or repeated name, or an empty list.
std::vector<StimulusCondition> parse_conditions(std::string_view list);

}  // namespace lasyn
