#pragma once

// Which videos a participant rates: drawn once, at their start, from the study's stimuli.
// "balanced" takes the videos with the fewest current assignments first (ties broken by the
// seeded generator) while keeping the conditions balanced within the participant (27 over
// four conditions -> 7/7/7/6, the short condition being the one with the most assignments so
// far); "random" is the paper's plain draw without repeats. Either can allow at most one
// condition of any laugh per participant.
#include <cstddef>
#include <string>
#include <vector>

#include "core/rng.hpp"
#include "study/study_design.hpp"

namespace lasyn {

struct AssignableVideo {
  std::string condition, utterance;
  int assignments = 0;  // held by finished and active participants
};

// Indices into `pool` of `count` distinct videos, in the order they are to be shown. Throws
// Error when the pool cannot supply them under the design's constraints.
std::vector<std::size_t> draw_videos(const std::vector<AssignableVideo>& pool, int count,
                                     const AssignmentDesign& design, Rng& rng);

}  // namespace lasyn
