#include "analysis/participant_summary.hpp"

#include <gtest/gtest.h>

namespace lasyn {
namespace {

ParticipantRecord person(const std::string& id, const std::string& gender, int age,
                         const std::string& audio_expert = "no") {
  ParticipantRecord p;
  p.participant = id;
  p.answers = {{"pre_gender", gender},
               {"pre_age", std::to_string(age)},
               {"pre_audio_expert", audio_expert},
               {"pre_listening", "headphones"}};
  return p;
}

TEST(ParticipantSummary, WritesThePapersSentence) {
  // 33 male and 13 female, aged 15 to 49, mean 26.5: ages summing to 46 x 26.5 = 1219.
  std::vector<ParticipantRecord> people;
  std::set<std::string> analysed;
  int age_sum = 0;
  for (int i = 0; i < 46; ++i) {
    const int age = i == 0 ? 15 : i == 1 ? 49 : 26;
    age_sum += age;
    people.push_back(person(std::to_string(i), i < 33 ? "male" : "female", age));
    analysed.insert(std::to_string(i));
  }
  people.back().answers["pre_age"] = std::to_string(26 + (1219 - age_sum));
  people.push_back(person("not-analysed", "other", 99, "yes"));
  const ParticipantSummary s = summarize_participants(analysed, people);
  EXPECT_EQ(s.participants, 46);
  EXPECT_EQ(s.with_answers, 46);
  EXPECT_EQ(s.gender.at("male"), 33);
  EXPECT_EQ(s.gender.count("other"), 0u);
  EXPECT_EQ(s.listening.at("headphones"), 46);
  EXPECT_EQ(s.yes.count("audio_expert"), 0u);
  EXPECT_DOUBLE_EQ(*s.age_mean, 26.5);
  EXPECT_EQ(participant_sentence(s),
            "Forty-six participants (33 male, 13 female, aged 15 to 49 with mean age 26.5)");
}

TEST(ParticipantSummary, SaysLessWithoutAnswers) {
  const ParticipantSummary s = summarize_participants({"a", "b", "c"}, std::nullopt);
  EXPECT_EQ(s.participants, 3);
  EXPECT_EQ(s.with_answers, 0);
  EXPECT_EQ(participant_sentence(s), "Three participants");
  ParticipantSummary many;
  many.participants = 120;
  EXPECT_EQ(participant_sentence(many), "120 participants");
}

TEST(ParticipantSummary, CountsSimulatedParticipantsAndExperts) {
  ParticipantRecord p = person("a", "female", 30, "yes");
  p.user_agent = "lasyn-simulated/1";
  const ParticipantSummary s = summarize_participants({"a"}, std::vector{p});
  EXPECT_EQ(s.simulated, 1);
  EXPECT_EQ(s.yes.at("audio_expert"), 1);
  EXPECT_EQ(participant_sentence(s),
            "One participant (1 female, aged 30 to 30 with mean age 30.0)");
}

}  // namespace
}  // namespace lasyn
