#include "analysis/study_analysis.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "core/rng.hpp"
#include "tests/support/error_text.hpp"

namespace lasyn {
namespace {
using testing_support::error_of;

// Participant p rates laugh l in condition (p + l) % 4 when `one_per_laugh`, else every
// condition of it; Q1 = the condition's level + noise, Q2 = Q1, Q3 = 4 - Q1.
std::vector<Rating> ratings(int participants, int laughs, bool one_per_laugh) {
  Rng rng(7);
  std::vector<Rating> out;
  for (int p = 0; p < participants; ++p)
    for (int l = 0; l < laughs; ++l)
      for (int c = 0; c < 4; ++c) {
        if (one_per_laugh && c != (p + l) % 4) continue;
        const double q1 = std::clamp(std::round(3 - 0.6 * c + rng.normal(0, 0.8)), 0.0, 4.0);
        for (const auto& [question, score] :
             {std::pair{"Q1", q1}, std::pair{"Q2", q1}, std::pair{"Q3", 4 - q1}}) {
          Rating r;
          r.participant = "p" + std::to_string(p);
          r.condition = "C" + std::to_string(c + 1);
          r.utterance = "laugh_" + std::to_string(l);
          r.video = r.condition + "/" + r.utterance;
          r.question = question;
          r.score = score;
          r.kind = "test";
          out.push_back(r);
        }
      }
  return out;
}

TEST(StudyAnalysis, MeansCorrelationsAndTestsPerQuestion) {
  const auto data = ratings(12, 10, false);
  const StudyAnalysis a = analyse_study(data, std::nullopt, default_study_design().questions, {});
  ASSERT_EQ(a.questions.size(), 3u);
  EXPECT_EQ(a.conditions, (std::vector<std::string>{"C1", "C2", "C3", "C4"}));
  EXPECT_EQ(a.ratings, int(data.size()));
  EXPECT_EQ(a.participants.participants, 12);
  EXPECT_EQ(a.item, "video");  // every participant saw every condition of a laugh
  for (int c = 0; c < 4; ++c) {
    double sum = 0;
    int n = 0;
    for (const Rating& r : data)
      if (r.question == "Q1" && r.condition == a.conditions[c]) sum += r.score, ++n;
    EXPECT_EQ(a.means[0][c].n, n);
    EXPECT_NEAR(a.means[0][c].mean, sum / n, 1e-12);
    EXPECT_NEAR(a.means[2][c].mean, 4 - sum / n, 1e-12);
  }
  ASSERT_EQ(a.correlations.size(), 3u);
  EXPECT_EQ(a.correlations[0].a, "Q1");
  EXPECT_EQ(a.correlations[0].b, "Q2");
  EXPECT_EQ(a.correlations[0].correlation.n, 12 * 10 * 4);
  EXPECT_NEAR(a.correlations[0].correlation.r, 1, 1e-12);
  EXPECT_NEAR(a.correlations[1].correlation.r, -1, 1e-12);
  ASSERT_EQ(a.tests.size(), 3u);
  EXPECT_EQ(a.tests[0].anova.df_between, 3);
  EXPECT_EQ(a.tests[0].anova.df_within, 12 * 10 * 4 - 4);
  EXPECT_EQ(a.tests[0].tukey.size(), 6u);
  EXPECT_EQ(a.tests[0].mixed_pairs.size(), 6u);
  // Q3 mirrors Q1: the same F, the same pairs with opposite differences.
  EXPECT_NEAR(a.tests[2].anova.f, a.tests[0].anova.f, 1e-9 * a.tests[0].anova.f);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR(a.tests[2].tukey[i].difference, -a.tests[0].tukey[i].difference, 1e-12);
    EXPECT_EQ(a.tests[2].tukey[i].significant, a.tests[0].tukey[i].significant);
  }
  // Levels 3, 2.4, 1.8, 1.2 with 120 scores each: C1 and C4 differ beyond doubt.
  EXPECT_TRUE(a.tests[0].tukey[2].significant);
  EXPECT_TRUE(a.tests[0].mixed_pairs[2].significant);
}

TEST(StudyAnalysis, TheLaughIsTheItemWhenEachParticipantSawOneConditionOfIt) {
  const StudyAnalysis a =
      analyse_study(ratings(16, 12, true), std::nullopt, default_study_design().questions, {});
  EXPECT_EQ(a.item, "laugh");
  EXPECT_EQ(a.means[0][0].n, 16 * 12 / 4);
}

TEST(StudyAnalysis, RefusesRatingsTheDesignCannotPlace) {
  const auto questions = default_study_design().questions;
  auto data = ratings(3, 4, false);
  data[5].question = "Q9";
  EXPECT_EQ(error_of([&] { analyse_study(data, std::nullopt, questions, {}); }),
            "ratings: question 'Q9' is not in the design");
  data = ratings(3, 4, false);
  data[0].score = 5;
  EXPECT_EQ(error_of([&] { analyse_study(data, std::nullopt, questions, {}); }),
            "ratings: participant p0 scored 5 on Q1, outside its scale 0..4");
  for (Rating& r : data) r.kind = "gold";
  EXPECT_EQ(error_of([&] { analyse_study(data, std::nullopt, questions, {}); }),
            "ratings: no test rating is left to analyse");
  data = ratings(3, 4, false);
  for (Rating& r : data) r.condition = "C1";
  EXPECT_EQ(error_of([&] { analyse_study(data, std::nullopt, questions, {}); }),
            "ratings: fewer than two conditions to compare");
}

}  // namespace
}  // namespace lasyn
