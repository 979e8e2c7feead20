// The analysis recovers what the rating model put in: on a study of synthetic raters with known
// condition effects and variance components, the mixed model's condition means land within a
// few standard errors of the scores the model expects, and its variance components near the
// model's (the residual with rounding's 1/12 added); and the paper's Tukey HSD finds the pairs
// that differ by far more than its interval, and not the pair that does not differ.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/condition_tests.hpp"
#include "analysis/rating_model.hpp"

namespace lasyn {
namespace {

constexpr int kParticipants = 300, kVideos = 760, kPerParticipant = 27;

// Effects in the middle of the scale, where clipping hardly ever happens: C2 and C4 are equal.
RatingModel model() {
  RatingModel m;
  m.effects = {{"C1", 2.6}, {"C2", 1.8}, {"C3", 2.3}, {"C4", 1.8}};
  m.participant_sd = 0.4;
  m.video_sd = 0.3;
  m.noise_sd = 0.6;
  m.question_sd = 0.3;
  return m;
}

// Participant p rates 27 consecutive videos from a start of their own; video v's condition is
// v % 4. The first question's scores.
QuestionRatings first_question(const RatingModel& m) {
  const SyntheticRater rater(m, Rng(11));
  const auto questions = default_study_design().questions;
  QuestionRatings r;
  r.conditions = 4;
  r.participants = kParticipants;
  r.items = kVideos;
  for (int p = 0; p < kParticipants; ++p)
    for (int i = 0; i < kPerParticipant; ++i) {
      const int v = (p * 53 + i) % kVideos;
      const std::string condition = "C" + std::to_string(v % 4 + 1);
      r.score.push_back(
          rater.scores(std::uint64_t(p), std::uint64_t(v), rater.effect(condition), questions)[0]);
      r.condition.push_back(v % 4);
      r.participant.push_back(p);
      r.item.push_back(v);
    }
  return r;
}

TEST(EffectRecovery, TheMixedModelFindsTheModelsMeansAndVariances) {
  const RatingModel m = model();
  const ConditionTests t = test_conditions(first_question(m), 0.99);
  ASSERT_TRUE(t.mixed.converged);
  const RatingQuestion q1 = default_study_design().questions[0];
  for (int c = 0; c < 4; ++c) {
    const double expected = expected_score(m.effects.at("C" + std::to_string(c + 1)), m, q1);
    const double se = std::sqrt(t.mixed.beta_covariance(c, c));
    EXPECT_NEAR(t.mixed.beta(c), expected, 3.5 * se) << "C" << c + 1;
  }
  EXPECT_NEAR(t.mixed.variance1, m.participant_sd * m.participant_sd, 0.03);
  EXPECT_NEAR(t.mixed.variance2, m.video_sd * m.video_sd, 0.02);
  EXPECT_NEAR(t.mixed.residual_variance, m.noise_sd * m.noise_sd + 1.0 / 12, 0.03);
}

TEST(EffectRecovery, TukeyFindsTheLargeDifferencesAndNotTheNullOne) {
  const ConditionTests t = test_conditions(first_question(model()), 0.99);
  // Pairs (0,1) (0,2) (0,3) (1,2) (1,3) (2,3): C2 and C4 (index 4) have the same effect.
  for (int i = 0; i < 6; ++i) {
    if (i == 4) {
      EXPECT_FALSE(t.tukey[i].significant);
      EXPECT_FALSE(t.mixed_pairs[i].significant);
      EXPECT_LT(t.tukey[i].low, 0);
      EXPECT_GT(t.tukey[i].high, 0);
    } else {
      EXPECT_TRUE(t.tukey[i].significant) << i;
      EXPECT_TRUE(t.mixed_pairs[i].significant) << i;
    }
  }
}

}  // namespace
}  // namespace lasyn
