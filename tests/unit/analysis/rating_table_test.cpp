#include "analysis/rating_table.hpp"

#include <gtest/gtest.h>

#include "tests/support/error_text.hpp"

namespace lasyn {
namespace {
using testing_support::error_of;

// The header `lasyn study export` writes.
constexpr const char* kExportHeader =
    "participant,video,condition,utterance,kind,question,score,shown,rated,seconds_to_rate,"
    "plays,ended,position\n";

TEST(RatingTable, ReadsTheStudyExport) {
  const std::string text = std::string(kExportHeader) +
                           "3,v9,C2,laugh_01,test,Q1,4,2026-12-24T05:00:00.000Z,"
                           "2026-12-24T05:00:09.000Z,2.5,1,true,5\n"
                           "3,v7,,,trapping,Q2,3,,,,0,false,6\n";  // no condition
  const auto ratings = parse_ratings_csv(text, "ratings.csv");
  ASSERT_EQ(ratings.size(), 2u);
  EXPECT_EQ(ratings[0].participant, "3");
  EXPECT_EQ(ratings[0].video, "v9");
  EXPECT_EQ(ratings[0].condition, "C2");
  EXPECT_EQ(ratings[0].utterance, "laugh_01");
  EXPECT_EQ(ratings[0].kind, "test");
  EXPECT_EQ(ratings[0].question, "Q1");
  EXPECT_EQ(ratings[0].score, 4);
  EXPECT_EQ(*ratings[0].seconds_to_rate, 2.5);
  EXPECT_TRUE(*ratings[0].ended);
  EXPECT_EQ(ratings[1].kind, "trapping");
  EXPECT_EQ(ratings[1].condition, "");
  EXPECT_FALSE(ratings[1].seconds_to_rate);
  EXPECT_FALSE(*ratings[1].ended);
}

TEST(RatingTable, NeedsOnlyTheAnalysedColumns) {
  const auto ratings =
      parse_ratings_csv("question,score,condition,video,participant\nQ3,0,C1,a,p\n", "r.csv");
  ASSERT_EQ(ratings.size(), 1u);
  EXPECT_EQ(ratings[0].kind, "test");
  EXPECT_EQ(ratings[0].utterance, "");
  EXPECT_FALSE(ratings[0].ended);
}

TEST(RatingTable, NamesTheBadRecord) {
  const std::string header = "participant,video,condition,question,score,ended\n";
  EXPECT_EQ(error_of([] { parse_ratings_csv("participant,video\n", "r.csv"); }),
            "r.csv: no column 'condition'");
  EXPECT_EQ(error_of([&] { parse_ratings_csv(header + "p,v,C1,Q1,,true\n", "r.csv"); }),
            "r.csv:2: score '' is not a number");
  EXPECT_EQ(error_of([&] { parse_ratings_csv(header + "p,v,C1,Q1,nan,true\n", "r.csv"); }),
            "r.csv:2: score 'nan' is not a number");
  EXPECT_EQ(error_of([&] { parse_ratings_csv(header + "p,,C1,Q1,1,true\n", "r.csv"); }),
            "r.csv:2: empty video");
  EXPECT_EQ(error_of([&] { parse_ratings_csv(header + "p,v,,Q1,1,true\n", "r.csv"); }),
            "r.csv:2: empty condition");
  EXPECT_EQ(error_of([&] { parse_ratings_csv(header + "p,v,C1,Q1,1,yes\n", "r.csv"); }),
            "r.csv:2: ended 'yes' is neither true nor false");
}

TEST(RatingTable, ReadsParticipantsAnswersAndChecks) {
  const auto participants = parse_participants_csv(
      "participant,status,user_agent,quality_failures,pre_age,pre_gender,post_eyes,screen_width\n"
      "1,finished,Mozilla,\"trapping,straightlining\",26,male,yes,1280\n"
      "2,active,,,,female,,\n",
      "participants.csv");
  ASSERT_EQ(participants.size(), 2u);
  EXPECT_EQ(participants[0].status, "finished");
  EXPECT_EQ(participants[0].user_agent, "Mozilla");
  EXPECT_EQ(participants[0].quality_failures,
            (std::vector<std::string>{"trapping", "straightlining"}));
  EXPECT_EQ(participants[0].answers,
            (std::map<std::string, std::string>{
                {"pre_age", "26"}, {"pre_gender", "male"}, {"post_eyes", "yes"}}));
  EXPECT_TRUE(participants[1].quality_failures.empty());
  EXPECT_EQ(participants[1].answers.size(), 1u);
}

}  // namespace
}  // namespace lasyn
