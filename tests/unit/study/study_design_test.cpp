#include "study/study_design.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/files.hpp"
#include "tests/support/lasyn_program.hpp"

namespace lasyn {
namespace {

using testing::HasSubstr;

std::string error_of(const std::string& json) {
  try {
    parse_study_design(json, "design.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(StudyDesign, DefaultsAreThePapers) {
  const StudyDesign d = default_study_design();
  ASSERT_EQ(d.questions.size(), 3u);
  EXPECT_EQ(d.questions[0].text, "Overall quality");
  EXPECT_EQ(d.questions[1].text, "Human-likeness");
  EXPECT_EQ(d.questions[2].text, "Spontaneousness");
  for (const RatingQuestion& q : d.questions) {
    EXPECT_EQ(q.min, 0);
    EXPECT_EQ(q.max, 4);
    EXPECT_EQ(q.labels.front(), "very poor");
    EXPECT_EQ(q.labels.back(), "excellent");
  }
  EXPECT_EQ(d.videos_per_participant, 27);
  std::vector<std::string> pre;
  for (const QuestionnaireField& f : d.pre_questionnaire) pre.push_back(f.id);
  EXPECT_EQ(pre, (std::vector<std::string>{"age", "gender", "audio_expert", "image_expert",
                                           "laughter_research", "listening"}));
  EXPECT_EQ(d.post_questionnaire.back().id, "comment");
  EXPECT_FALSE(d.post_questionnaire.back().required);
  EXPECT_EQ(format_screening_rules(d.screening), "");  // nobody is screened out unless told
}

TEST(StudyDesign, EveryFieldReadsBackAsWritten) {
  StudyDesign d = default_study_design();
  d.assignment.rule = AssignmentRule::random;
  d.assignment.one_condition_per_laugh = true;
  d.training = {{"C1", "laugh_001"}};
  d.gold = {{{"C1", "laugh_002"}, 3, 4}};
  d.trapping = {true, 1};
  d.completion_code = "ABC";
  d.completion_redirect = "https://example.org/done?cc=ABC";
  d.screening = parse_screening_rules("trapping,fast=1.5");
  const nlohmann::ordered_json written = study_design_json(d);
  EXPECT_EQ(study_design_json(parse_study_design(written.dump(), "design.json")), written);
  // An empty design is the default one.
  EXPECT_EQ(study_design_json(parse_study_design("{}", "design.json")),
            study_design_json(default_study_design()));
}

TEST(StudyDesign, TheExampleFileIsTheDefaultDesign) {
  // scenes/study-design.json spells out every default: it must not drift from them.
  const std::filesystem::path example =
      testing_support::lasyn_source_dir() / "scenes/study-design.json";
  EXPECT_EQ(read_file(example), study_design_json(default_study_design()).dump(2) + "\n");
  EXPECT_EQ(study_design_json(parse_study_design(read_file(example), example.string())),
            study_design_json(default_study_design()));
}

TEST(StudyDesign, ThePublicPartNamesNoStimulus) {
  StudyDesign d = default_study_design();
  d.training = {{"C1", "laugh_001"}};
  d.gold = {{{"C3", "laugh_002"}, 3, 4}};
  d.completion_code = "SECRET";
  const std::string shown = public_study_design_json(d).dump();
  for (const char* hidden : {"laugh_", "C1", "C3", "SECRET", "seed", "assignment", "gold"})
    EXPECT_THAT(shown, testing::Not(HasSubstr(hidden))) << hidden;
}

TEST(StudyDesign, ErrorsNameTheFileAndTheField) {
  EXPECT_THAT(error_of("{\"videos_per_participant\": 0}"),
              HasSubstr("design.json: /videos_per_participant: must be between 1 and 1000"));
  EXPECT_THAT(error_of("{\"screening\": \"trapping,kurtosis\"}"),
              HasSubstr("design.json: /screening: unknown rule 'kurtosis'"));
  EXPECT_THAT(error_of("{\"assignment\": {\"rul\": 1}}"),
              HasSubstr("/assignment/rul: is not a field of a study design"));
  EXPECT_THAT(error_of("{\"assignment\": {\"rule\": \"fair\"}}"),
              HasSubstr("/assignment/rule: must be \"balanced\" or \"random\""));
  EXPECT_THAT(
      error_of(R"({"questions": [{"id": "Q1", "text": "Quality", "labels": ["bad", "good"]}]})"),
      HasSubstr("/questions/0/labels: has 2 labels, expected 5 (one per scale point)"));
  EXPECT_THAT(error_of(R"({"questions": []})"),
              HasSubstr("/questions: must hold at least one question"));
  EXPECT_THAT(
      error_of(
          R"({"questions": [{"id": "Q 1", "text": "x", "min": 0, "max": 1, "labels": ["a", "b"]}]})"),
      HasSubstr("/questions/0/id: must be at most 40 letters, digits or underscores"));
  EXPECT_THAT(
      error_of(R"({"questions": [{"id": "Q", "text": "x", "min": 0, "max": 1, "labels": ["a", "b"]},
                                         {"id": "Q", "text": "y", "min": 0, "max": 1, "labels": ["a", "b"]}]})"),
      HasSubstr("/questions/1/id: repeats an earlier question's id"));
  EXPECT_THAT(
      error_of(R"({"pre_questionnaire": [{"id": "age", "label": "Age", "type": "number"}]})"),
      HasSubstr("/pre_questionnaire/0/type: must be \"integer\", \"choice\" or \"text\""));
  EXPECT_THAT(
      error_of(
          R"({"pre_questionnaire": [{"id": "a", "label": "A", "type": "text", "options": ["x", "y"]}]})"),
      HasSubstr("/pre_questionnaire/0/options: does not apply to a text field"));
  EXPECT_THAT(
      error_of(
          R"({"post_questionnaire": [{"id": "a", "label": "A", "type": "choice", "options": ["x", "x"]}]})"),
      HasSubstr("/post_questionnaire/0/options/1: repeats the option"));
  EXPECT_THAT(error_of(R"({"quality_control": {"trapping": {"score": 7}}})"),
              HasSubstr("/quality_control/trapping/score: is off the scale of question Q1"));
  EXPECT_THAT(
      error_of(
          R"({"quality_control": {"gold": [{"condition": "C1", "utterance": "l", "low": 3, "high": 2}]}})"),
      HasSubstr("/quality_control/gold/0/high: must be low or above"));
  EXPECT_THAT(error_of(R"j({"completion": {"redirect": "javascript:alert(1)"}})j"),
              HasSubstr("/completion/redirect: must be an http:// or https:// address"));
  EXPECT_THAT(error_of("{\"title\": \"x\",}"), HasSubstr("design.json"));
}

}  // namespace
}  // namespace lasyn
