#include "analysis/rating_model.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "core/error.hpp"

namespace lasyn {
namespace {

using testing::HasSubstr;
using testing::StartsWith;

std::vector<RatingQuestion> three_questions() {
  return default_study_design().questions;  // Q1..Q3 on 0-4
}

std::string effects_error(const std::string& text) {
  try {
    parse_rating_effects(text);
  } catch (const Error& e) {
    return e.what();
  }
  return "accepted";
}

TEST(RatingEffects, ParsesConditionsAndNumbers) {
  const RatingEffects effects = parse_rating_effects("C1=2.9,C2=1.6,C3=2.4,C4=-0.25");
  EXPECT_EQ(effects, (RatingEffects{{"C1", 2.9}, {"C2", 1.6}, {"C3", 2.4}, {"C4", -0.25}}));
  EXPECT_EQ(parse_rating_effects(format_rating_effects(effects)), effects);
  EXPECT_EQ(parse_rating_effects("original_audio=3"), (RatingEffects{{"original_audio", 3}}));
  EXPECT_EQ(parse_rating_effects(format_rating_effects(default_rating_effects())),
            default_rating_effects());
}

TEST(RatingEffects, RefusesBadTextOnOneLineNamingTheOption) {
  for (const std::string& bad : std::vector<std::string>{
           "", "C1", "C1=", "C1=abc", "C1=2,C1=3", "=2", "C1=2,", ",C1=2", "C 1=2", "C1=inf",
           "C1=nan", "C1=2.5x", "C1==2", "C1=1e999", "C1=2;C2=3", std::string("C1=2\nC2=3")}) {
    const std::string message = effects_error(bad);
    EXPECT_THAT(message, StartsWith("--effects: ")) << bad;
    EXPECT_EQ(message.find('\n'), std::string::npos) << bad;
  }
  EXPECT_THAT(effects_error("C1=2,C1=3"), HasSubstr("given twice"));
  EXPECT_THAT(effects_error("C1=abc"), HasSubstr("not a finite number"));
  EXPECT_THAT(effects_error(std::string(200, 'C')), HasSubstr("...\""));
}

TEST(RatingEffects, MustMatchTheConditionsOfTheStimuli) {
  const RatingEffects effects = default_rating_effects();
  EXPECT_NO_THROW(check_effects_match(effects, {"C1", "C2", "C3", "C4"}, "stim"));
  EXPECT_THROW(check_effects_match(effects, {"C1", "C2", "C3"}, "stim"), Error);
  EXPECT_THROW(check_effects_match(effects, {"C1", "C2", "C3", "C4", "C5"}, "stim"), Error);
}

TEST(RatingModelCheck, RefusesNegativeSdsAndQuestionNoiseAboveTheNoise) {
  RatingModel model;
  EXPECT_NO_THROW(check_rating_model(model));
  model.video_sd = -0.1;
  EXPECT_THROW(check_rating_model(model), Error);
  model.video_sd = NAN;
  EXPECT_THROW(check_rating_model(model), Error);
  model = RatingModel{};
  model.question_sd = 0.9;  // above the noise's 0.8
  EXPECT_THROW(SyntheticRater(model, Rng(1)), Error);
}

// Ratings that share no participant and no video are independent draws of the model.
std::vector<std::vector<int>> independent_scores(const RatingModel& model, double effect, int count,
                                                 std::uint64_t seed = 7) {
  const SyntheticRater rater(model, Rng(seed));
  std::vector<std::vector<int>> scores;
  for (int i = 0; i < count; ++i)
    scores.push_back(rater.scores(std::uint64_t(i), std::uint64_t(i), effect, three_questions()));
  return scores;
}

double mean_of(const std::vector<std::vector<int>>& scores, std::size_t question) {
  double sum = 0;
  for (const auto& s : scores) sum += s[question];
  return sum / double(scores.size());
}

TEST(SyntheticRater, MeanScoresAreTheModelsExpectedScores) {
  const RatingModel model;
  const RatingQuestion q = three_questions()[0];
  // Mid-scale, rounding and clipping are symmetric: the mean is the effect.
  EXPECT_NEAR(expected_score(2.0, model, q), 2.0, 1e-12);
  for (const auto& [condition, effect] : default_rating_effects()) {
    const auto scores = independent_scores(model, effect, 20000);
    // sd of a score ~1.1: the mean of 20000 is within 0.04 (5 standard errors).
    for (std::size_t question = 0; question < 3; ++question)
      EXPECT_NEAR(mean_of(scores, question), expected_score(effect, model, q), 0.04) << condition;
    // Rounding and clipping move the default effects by at most 0.15.
    EXPECT_NEAR(expected_score(effect, model, q), effect, 0.15) << condition;
  }
  // Near the top, clipping pulls the mean below the effect.
  EXPECT_LT(expected_score(3.6, model, q), 3.4);
}

TEST(SyntheticRater, ComponentsAddUpToTheScoresVariance) {
  RatingModel model;
  model.participant_sd = 0.3;
  model.video_sd = 0.2;
  model.noise_sd = 0.5;
  model.question_sd = 0.3;
  const auto scores = independent_scores(model, 2.0, 20000);
  const double mean = mean_of(scores, 0);
  double ss = 0;
  for (const auto& s : scores) ss += (s[0] - mean) * (s[0] - mean);
  // 0.09 + 0.04 + 0.25 = 0.38, plus rounding's ~1/12 (clipping is negligible at 2 +- 3.3 sd).
  EXPECT_NEAR(ss / (double(scores.size()) - 1), 0.38 + 1.0 / 12, 0.03);
}

TEST(SyntheticRater, QuestionsCorrelateAsThePapersDo) {
  // The paper's conditions in equal shares, as a study's ratings are.
  const SyntheticRater rater(RatingModel{}, Rng(11));
  std::vector<double> q1, q2;
  const std::vector<double> effects = {2.9, 1.6, 2.4, 1.2};
  for (int i = 0; i < 40000; ++i) {
    const auto s =
        rater.scores(std::uint64_t(i), std::uint64_t(i), effects[i % 4], three_questions());
    q1.push_back(s[0]);
    q2.push_back(s[1]);
  }
  const double n = double(q1.size());
  const double m1 = std::accumulate(q1.begin(), q1.end(), 0.0) / n;
  const double m2 = std::accumulate(q2.begin(), q2.end(), 0.0) / n;
  double s11 = 0, s22 = 0, s12 = 0;
  for (std::size_t i = 0; i < q1.size(); ++i) {
    s11 += (q1[i] - m1) * (q1[i] - m1);
    s22 += (q2[i] - m2) * (q2[i] - m2);
    s12 += (q1[i] - m1) * (q2[i] - m2);
  }
  const double r = s12 / std::sqrt(s11 * s22);
  EXPECT_GT(r, 0.80);
  EXPECT_LT(r, 0.89);
}

TEST(SyntheticRater, ScoresAreRoundedAndClippedToEachQuestionsScale) {
  std::vector<RatingQuestion> questions = three_questions();
  questions[2].min = 1;
  questions[2].max = 7;
  const SyntheticRater rater(RatingModel{}, Rng(3));
  for (std::uint64_t i = 0; i < 200; ++i) {
    EXPECT_EQ(rater.scores(i, i, 10, questions), (std::vector<int>{4, 4, 7}));
    EXPECT_EQ(rater.scores(i, i, -10, questions), (std::vector<int>{0, 0, 1}));
    for (const int s : rater.scores(i, i, 2.5, questions)) EXPECT_TRUE(s >= 0 && s <= 7);
  }
  EXPECT_NEAR(expected_score(20, RatingModel{}, questions[2]), 7, 1e-9);
  RatingModel exact;
  exact.participant_sd = exact.video_sd = exact.noise_sd = exact.question_sd = 0;
  const SyntheticRater noiseless(exact, Rng(3));
  EXPECT_EQ(noiseless.scores(1, 2, 2.4, questions), (std::vector<int>{2, 2, 2}));
  EXPECT_EQ(noiseless.scores(1, 2, 2.6, questions), (std::vector<int>{3, 3, 3}));
  EXPECT_EQ(expected_score(2.6, exact, questions[0]), 3);
}

TEST(SyntheticRater, SameSeedSameScoresInAnyOrder) {
  const RatingModel model;
  const SyntheticRater a(model, Rng(5)), b(model, Rng(5)), other(model, Rng(6));
  std::vector<std::vector<int>> forward, backward, different;
  for (std::uint64_t p = 0; p < 30; ++p)
    for (std::uint64_t v = 0; v < 30; ++v) forward.push_back(a.scores(p, v, 2, three_questions()));
  for (std::uint64_t p = 30; p-- > 0;)
    for (std::uint64_t v = 30; v-- > 0;)
      backward.insert(backward.begin(), b.scores(p, v, 2, three_questions()));
  EXPECT_EQ(forward, backward);
  for (std::uint64_t p = 0; p < 30; ++p)
    for (std::uint64_t v = 0; v < 30; ++v)
      different.push_back(other.scores(p, v, 2, three_questions()));
  EXPECT_NE(forward, different);
}

TEST(SyntheticRater, ParticipantsAndVideosKeepTheirOwnEffects) {
  // Without rating noise, a participant's scores differ from another's by their biases alone.
  RatingModel model;
  model.video_sd = model.noise_sd = model.question_sd = 0;
  model.participant_sd = 1;
  const SyntheticRater rater(model, Rng(9));
  for (std::uint64_t p = 0; p < 20; ++p) {
    const auto first = rater.scores(p, 0, 2, three_questions());
    for (std::uint64_t v = 1; v < 10; ++v)
      EXPECT_EQ(rater.scores(p, v, 2, three_questions()), first);
  }
  EXPECT_THROW(rater.effect("C9"), Error);
  EXPECT_EQ(rater.effect("C3"), 2.4);
}

}  // namespace
}  // namespace lasyn
