#include "study/screening_rules.hpp"

#include <gtest/gtest.h>

#include "tests/support/error_text.hpp"

namespace lasyn {
namespace {
using testing_support::error_of;

TEST(ScreeningRules, NoneByDefault) {
  const ScreeningRules rules = parse_screening_rules("");
  EXPECT_FALSE(rules.trapping || rules.gold || rules.not_ended);
  EXPECT_FALSE(rules.fast || rules.straightlining || rules.video_correlation ||
               rules.condition_correlation);
  EXPECT_EQ(format_screening_rules(rules), "");
}

TEST(ScreeningRules, ReadsEveryRuleAndWritesItBack) {
  const std::string text =
      "trapping,gold,not-ended,fast=1.5,straightlining=0.15,video-correlation=0.75,"
      "condition-correlation=0.5";
  const ScreeningRules rules = parse_screening_rules(text);
  EXPECT_TRUE(rules.trapping && rules.gold && rules.not_ended);
  EXPECT_EQ(*rules.fast, 1.5);
  EXPECT_EQ(*rules.straightlining, 0.15);
  EXPECT_EQ(*rules.video_correlation, 0.75);
  EXPECT_EQ(*rules.condition_correlation, 0.5);
  EXPECT_EQ(format_screening_rules(rules), text);
}

TEST(ScreeningRules, RefusesWhatItCannotRead) {
  EXPECT_EQ(error_of([] { parse_screening_rules("kurtosis"); }),
            "unknown rule 'kurtosis' (known: trapping, gold, not-ended, fast=S, "
            "straightlining=V, video-correlation=R, condition-correlation=R)");
  EXPECT_EQ(error_of([] { parse_screening_rules("fast"); }),
            "rule 'fast' needs a threshold of 0 or more, as fast=VALUE");
  EXPECT_EQ(error_of([] { parse_screening_rules("fast=-1"); }),
            "rule 'fast' needs a threshold of 0 or more, as fast=VALUE");
  EXPECT_EQ(error_of([] { parse_screening_rules("gold=1"); }), "rule 'gold' takes no threshold");
  EXPECT_EQ(error_of([] { parse_screening_rules("gold,,fast=1"); }), "an empty rule in the list");
  EXPECT_EQ(error_of([] { parse_screening_rules("gold,"); }),
            "an empty rule at the end of the list");
}

}  // namespace
}  // namespace lasyn
