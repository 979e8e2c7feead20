#include "analysis/screening.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>

#include "tests/support/error_text.hpp"

namespace lasyn {
namespace {
using testing_support::error_of;

Rating rating(const std::string& participant, const std::string& video, double score,
              const std::string& question = "Q1") {
  Rating r;
  r.participant = participant;
  r.video = video;
  r.condition = "C" + std::string(1, char('1' + (video.back() - '0') % 4));
  r.question = question;
  r.score = score;
  r.kind = "test";
  return r;
}

std::map<std::string, int> kept_per_participant(const ScreeningResult& result) {
  std::map<std::string, int> counts;
  for (const Rating& r : result.kept) ++counts[r.participant];
  return counts;
}

TEST(Screening, KeepsEveryTestRatingWithoutRulesAndNeverGoldOrTrapping) {
  std::vector<Rating> ratings = {rating("a", "v0", 1), rating("a", "v1", 2)};
  ratings.push_back(rating("a", "v2", 3));
  ratings.back().kind = "gold";
  ratings.push_back(rating("a", "v3", 3));
  ratings.back().kind = "trapping";
  const ScreeningResult result = screen_ratings(ratings, std::nullopt, {});
  EXPECT_EQ(result.kept.size(), 2u);
  EXPECT_TRUE(result.entries.empty());
}

TEST(Screening, DropsSingleRatingsNotEndedOrTooFast) {
  std::vector<Rating> ratings;
  for (int i = 0; i < 6; ++i) {
    ratings.push_back(rating("a", "v" + std::to_string(i), i % 5));
    ratings.back().ended = i != 0;
    ratings.back().seconds_to_rate = i < 3 ? 0.5 : 4.0;
  }
  const ScreeningResult result =
      screen_ratings(ratings, std::nullopt, parse_screening_rules("not-ended,fast=1"));
  // v0 is not ended (counted there, not twice), v1 and v2 were rated within 1 s.
  EXPECT_EQ(result.kept.size(), 3u);
  ASSERT_EQ(result.entries.size(), 2u);
  EXPECT_EQ(result.entries[0].rule, "fast");
  EXPECT_EQ(result.entries[0].ratings, 2);
  EXPECT_FALSE(result.entries[0].whole);
  EXPECT_EQ(result.entries[1].rule, "not-ended");
  EXPECT_EQ(result.entries[1].ratings, 1);
}

TEST(Screening, QualityChecksNeedParticipantsAndExcludeWholeParticipants) {
  const std::vector<Rating> ratings = {rating("a", "v0", 1), rating("b", "v1", 2),
                                       rating("b", "v2", 3)};
  EXPECT_THAT(
      error_of([&] { screen_ratings(ratings, std::nullopt, parse_screening_rules("gold")); }),
      testing::HasSubstr("--exclude gold needs the participants' quality checks"));
  std::vector<ParticipantRecord> participants(2);
  participants[0].participant = "a";
  participants[1].participant = "b";
  participants[1].quality_failures = {"gold", "trapping"};
  const ScreeningResult result =
      screen_ratings(ratings, participants, parse_screening_rules("trapping,gold"));
  EXPECT_EQ(kept_per_participant(result), (std::map<std::string, int>{{"a", 1}}));
  ASSERT_EQ(result.entries.size(), 2u);  // b, once per rule failed
  EXPECT_EQ(result.entries[0].rule, "trapping");
  EXPECT_EQ(result.entries[1].rule, "gold");
  EXPECT_TRUE(result.entries[0].whole);
  EXPECT_EQ(result.entries[0].ratings, 2);
}

TEST(Screening, StraightliningUsesThePopulationVarianceOfAQuestion) {
  std::vector<Rating> ratings;
  // a: 2,2,2,2,3 on Q1 -> variance 0.16, kept at 0.15; b: 2,2,2,2,2 on Q2 -> 0, out.
  for (int i = 0; i < 5; ++i) {
    ratings.push_back(rating("a", "v" + std::to_string(i), i == 4 ? 3 : 2));
    ratings.push_back(rating("b", "v" + std::to_string(i), i % 5, "Q1"));
    ratings.push_back(rating("b", "v" + std::to_string(i), 2, "Q2"));
  }
  const ScreeningResult result =
      screen_ratings(ratings, std::nullopt, parse_screening_rules("straightlining=0.15"));
  EXPECT_EQ(kept_per_participant(result), (std::map<std::string, int>{{"a", 5}}));
  ASSERT_EQ(result.entries.size(), 1u);
  EXPECT_EQ(result.entries[0].detail, "Q2: variance 0.000 over 5 videos");
  EXPECT_EQ(result.entries[0].ratings, 10);
}

TEST(Screening, VideoCorrelationComparesWithTheOthersMeans) {
  // Three raters agree on six videos; "contrary" scores them in reverse.
  std::vector<Rating> ratings;
  for (int v = 0; v < 6; ++v) {
    const std::string video = "v" + std::to_string(v);
    for (const char* p : {"x", "y", "z"}) ratings.push_back(rating(p, video, v % 5));
    ratings.push_back(rating("contrary", video, 4 - v % 5));
  }
  const ScreeningResult result =
      screen_ratings(ratings, std::nullopt, parse_screening_rules("video-correlation=0.75"));
  ASSERT_EQ(result.entries.size(), 1u);
  EXPECT_EQ(result.entries[0].participant, "contrary");
  EXPECT_EQ(result.entries[0].rule, "video-correlation");
  EXPECT_EQ(kept_per_participant(result).count("contrary"), 0u);
  EXPECT_EQ(result.kept.size(), 18u);
}

TEST(Screening, ACorrelationNeedsFivePointsToJudge) {
  std::vector<Rating> ratings;
  for (int v = 0; v < 4; ++v)
    for (const char* p : {"x", "y"})
      ratings.push_back(rating(p, "v" + std::to_string(v), p[0] == 'x' ? v : 3 - v));
  const ScreeningResult result =
      screen_ratings(ratings, std::nullopt, parse_screening_rules("video-correlation=0.75"));
  EXPECT_TRUE(result.entries.empty());
}

}  // namespace
}  // namespace lasyn
