#pragma once

// A perception study's design: what `lasyn study init --design DESIGN.json` reads and the study
// database keeps. Every field has a default; the defaults are the online MOS test of the paper
// (three 0-4 questions on 27 videos per participant, its two questionnaires), with the balanced
// assignment rule in place of its plain random draw. scenes/study-design.json spells them all
// out; src/study/README.md documents each field.
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "study/screening_rules.hpp"

namespace lasyn {

struct RatingQuestion {
  std::string id, text;             // "Q1", "Overall quality"
  int min = 0, max = 4;             // the scale's end points
  std::vector<std::string> labels;  // one per scale point, min first
};

struct QuestionnaireField {
  enum class Type { integer, choice, text };
  std::string id, label;
  Type type = Type::text;
  bool required = true;
  int min = 0, max = 0;              // integer
  std::vector<std::string> options;  // choice
  int max_length = 2000;             // text, in characters (code points)
};

enum class AssignmentRule {
  balanced,  // the videos with the fewest assignments first, conditions balanced
  random,    // the paper's: a plain random draw without repeats
};

struct AssignmentDesign {
  AssignmentRule rule = AssignmentRule::balanced;
  bool one_condition_per_laugh = false;
  // An unfinished participant unseen for this long no longer holds their videos.
  double abandon_after_minutes = 60;
};

// A stimulus of the manifest, by its condition and utterance.
struct StimulusReference {
  std::string condition, utterance;
};

// A video whose expected answer is known; `low`..`high` is the accepted range of every
// question's score.
struct GoldVideo {
  StimulusReference stimulus;
  int low = 0, high = 0;
};

// A video that tells the viewer, in picture and sound, to give `score` to every question.
struct TrappingVideo {
  bool enabled = false;
  int score = 0;
};

struct StudyDesign {
  std::string title = "Laughter videos";
  std::uint64_t seed = 1;
  int videos_per_participant = 27;
  AssignmentDesign assignment;
  std::vector<RatingQuestion> questions;
  std::string consent, instructions;
  std::vector<QuestionnaireField> pre_questionnaire, post_questionnaire;
  std::vector<StimulusReference> training;
  TrappingVideo trapping;
  std::vector<GoldVideo> gold;
  std::string completion_code, completion_redirect;
  // Whom `lasyn study analyse` leaves out unless told otherwise (--exclude); none by default.
  ScreeningRules screening;
  // Largest accepted sizes of a request body, in bytes.
  int max_request_bytes = 16384;
};

// The paper's design.
StudyDesign default_study_design();

// Reads a design; fields left out keep the defaults. Throws Error naming `file` and the JSON
// pointer of the faulty field.
StudyDesign parse_study_design(std::string_view text, const std::string& file);

// Every field, defaults included; parse_study_design reads it back to the same design.
nlohmann::ordered_json study_design_json(const StudyDesign& design);

// What the participant's page may know: texts, questions, questionnaires; never the stimuli.
nlohmann::ordered_json public_study_design_json(const StudyDesign& design);

const char* to_string(AssignmentRule rule);
const char* to_string(QuestionnaireField::Type type);

}  // namespace lasyn
