#pragma once

// Which participants and ratings the analysis leaves out, as a study design's "screening" and
// `lasyn study analyse --exclude` write them: a comma list of rules, each with its threshold
// where it has one, e.g.
//   trapping,gold,not-ended,fast=1,straightlining=0.15,video-correlation=0.75
// Every rule is off unless named.
#include <optional>
#include <string>
#include <string_view>

namespace lasyn {

struct ScreeningRules {
  bool trapping = false;                 // participants who failed the trapping video
  bool gold = false;                     // participants who scored a gold video outside its range
  bool not_ended = false;                // ratings of videos not played to their end
  std::optional<double> fast;            // ratings given within this many seconds of the end
  std::optional<double> straightlining;  // participants whose scores of a question vary less
  // Participants whose Pearson r with the other participants' means of the same videos (or
  // with everyone's means per condition and question) is below this (VQEG HDTV, Annex I).
  std::optional<double> video_correlation, condition_correlation;
};

// Throws Error naming the rule for an unknown rule, a missing or bad threshold (the caller
// says where the text came from).
ScreeningRules parse_screening_rules(std::string_view text);
// The text parse_screening_rules reads back to the same rules; "" when none is on.
std::string format_screening_rules(const ScreeningRules& rules);

}  // namespace lasyn
