#pragma once

// Applies the screening rules to the ratings: first the rules on single ratings (not-ended,
// fast), then those on whole participants, judged on their remaining test ratings (trapping
// and gold from participants.csv's quality checks, straightlining, the correlations).
#include <optional>
#include <string>
#include <vector>

#include "analysis/rating_table.hpp"
#include "study/screening_rules.hpp"

namespace lasyn {

struct ScreeningEntry {
  std::string participant, rule;
  int ratings = 0;     // test ratings this entry removed
  bool whole = false;  // the participant is out altogether
  std::string detail;  // "r = 0.41 over 12 videos", "variance 0.02 on Q1"
};

struct ScreeningResult {
  std::vector<Rating> kept;  // the test ratings the analysis uses
  std::vector<ScreeningEntry> entries;
};

// Throws Error when a rule needs participants.csv (trapping, gold) and there is none.
ScreeningResult screen_ratings(const std::vector<Rating>& ratings,
                               const std::optional<std::vector<ParticipantRecord>>& participants,
                               const ScreeningRules& rules);

}  // namespace lasyn
