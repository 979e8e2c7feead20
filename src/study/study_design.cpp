#include "study/study_design.hpp"

#include <fmt/format.h>

#include <cctype>
#include <set>

#include "core/error.hpp"
#include "formats/json_document.hpp"
#include "formats/json_node.hpp"

namespace lasyn {
namespace {

const std::vector<std::string> kAcrLabels = {"very poor", "poor", "fair", "good", "excellent"};

QuestionnaireField make_field(std::string id, std::string label) {
  QuestionnaireField field;
  field.id = std::move(id);
  field.label = std::move(label);
  return field;
}

QuestionnaireField choice(std::string id, std::string label, std::vector<std::string> options) {
  QuestionnaireField field = make_field(std::move(id), std::move(label));
  field.type = QuestionnaireField::Type::choice;
  field.options = std::move(options);
  return field;
}

QuestionnaireField yes_no(std::string id, std::string label) {
  return choice(std::move(id), std::move(label), {"yes", "no"});
}

// The paper's first questionnaire: who the participant is and how they listen.
std::vector<QuestionnaireField> paper_pre_questionnaire() {
  QuestionnaireField age = make_field("age", "Your age");
  age.type = QuestionnaireField::Type::integer;
  age.min = 15;
  age.max = 99;
  return {age,
          choice("gender", "Gender", {"female", "male", "other", "prefer not to say"}),
          yes_no("audio_expert", "Are you an expert in audio processing?"),
          yes_no("image_expert", "Are you an expert in image processing?"),
          yes_no("laughter_research", "Do you work on laughter?"),
          choice("listening", "How will you listen? (headphones, please, if you can)",
                 {"headphones", "loudspeakers"})};
}

// The paper's second questionnaire asked about defects the authors suspected; these are the
// ones its conclusion names (head motion, the lack of blinking, audio-visual synchrony, the
// synthesized sound) and a free comment.
std::vector<QuestionnaireField> paper_post_questionnaire() {
  const std::vector<std::string> often = {"never", "sometimes", "often"};
  QuestionnaireField comment =
      make_field("comment", "Anything else you would like to tell us about the videos");
  comment.required = false;
  return {choice("head_motion", "Did the head move unnaturally?", often),
          choice("eyes", "Did the eyes look lifeless (no blinking)?", often),
          choice("synchrony", "Were the face and the sound out of step?", often),
          choice("sound", "Did the laughter sound buzzy or artificial?", often), comment};
}

}  // namespace

StudyDesign default_study_design() {
  StudyDesign design;
  design.questions = {{"Q1", "Overall quality", 0, 4, kAcrLabels},
                      {"Q2", "Human-likeness", 0, 4, kAcrLabels},
                      {"Q3", "Spontaneousness", 0, 4, kAcrLabels}};
  design.consent =
      "This study is about synthesized laughter. You will watch short videos of a laughing face "
      "and rate each on three scales. It takes about 15 minutes.\n\n"
      "Your answers are anonymous and are used for research only. You may stop at any time.";
  design.instructions =
      "Each video plays once you press Play. Watch it to the end; the rating scales unlock "
      "when it has ended.\n\n"
      "Rate the overall quality, how human the laugh looks and sounds, and how spontaneous it "
      "seems, from 0 (very poor) to 4 (excellent). Please use headphones.";
  design.pre_questionnaire = paper_pre_questionnaire();
  design.post_questionnaire = paper_post_questionnaire();
  return design;
}

namespace {

std::vector<std::string> distinct_texts(const JsonNode& node, const char* what) {
  std::vector<std::string> texts;
  std::set<std::string> seen;
  for (const JsonNode& element : node.elements(-1, "")) {
    texts.push_back(element.text());
    if (!seen.insert(texts.back()).second) element.fail(fmt::format("repeats the {}", what));
  }
  return texts;
}

// An identifier as the pages and the exports use it: letters, digits and underscores.
std::string identifier(const JsonNode& node) {
  const std::string id = node.text();
  for (const char c : id) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_') || id.size() > 40)
      node.fail("must be at most 40 letters, digits or underscores");
  }
  return id;
}

RatingQuestion read_question(const JsonNode& node) {
  node.only({"id", "text", "min", "max", "labels"});
  RatingQuestion q;
  q.id = identifier(node["id"]);
  q.text = node["text"].text();
  if (auto v = node.find("min")) q.min = v->integer(-100, 100);
  if (auto v = node.find("max")) q.max = v->integer(-100, 100);
  if (q.max <= q.min) node["max"].fail("must be above min");
  const JsonNode labels = node["labels"];
  q.labels = distinct_texts(labels, "label");
  if (q.labels.size() != static_cast<std::size_t>(q.max - q.min + 1))
    labels.fail(fmt::format("has {} labels, expected {} (one per scale point)", q.labels.size(),
                            q.max - q.min + 1));
  return q;
}

QuestionnaireField read_field(const JsonNode& node) {
  node.only({"id", "label", "type", "required", "min", "max", "options", "max_length"});
  QuestionnaireField field = make_field(identifier(node["id"]), node["label"].text());
  const JsonNode type = node["type"];
  const std::string name = type.text();
  if (auto v = node.find("required")) field.required = v->boolean();
  if (name == "integer") {
    field.type = QuestionnaireField::Type::integer;
    field.min = node["min"].integer();
    field.max = node["max"].integer();
    if (field.max < field.min) node["max"].fail("must be min or above");
  } else if (name == "choice") {
    field.type = QuestionnaireField::Type::choice;
    field.options = distinct_texts(node["options"], "option");
    if (field.options.size() < 2) node["options"].fail("must offer at least two options");
  } else if (name == "text") {
    field.type = QuestionnaireField::Type::text;
    if (auto v = node.find("max_length")) field.max_length = v->integer(1, 10000);
  } else {
    type.fail("must be \"integer\", \"choice\" or \"text\"");
  }
  // A key of another type is a mistake, not something to ignore.
  const auto own = [&](std::string_view key) {
    switch (field.type) {
      case QuestionnaireField::Type::integer: return key == "min" || key == "max";
      case QuestionnaireField::Type::choice: return key == "options";
      case QuestionnaireField::Type::text: break;
    }
    return key == "max_length";
  };
  for (const char* key : {"min", "max", "options", "max_length"}) {
    if (!own(key) && node.find(key)) node[key].fail("does not apply to a " + name + " field");
  }
  return field;
}

std::vector<QuestionnaireField> read_fields(const JsonNode& node) {
  std::vector<QuestionnaireField> fields;
  std::set<std::string> ids;
  for (const JsonNode& element : node.elements(-1, "")) {
    fields.push_back(read_field(element));
    if (!ids.insert(fields.back().id).second) element["id"].fail("repeats an earlier field's id");
  }
  return fields;
}

StimulusReference read_stimulus(const JsonNode& node) {
  return {node["condition"].text(), node["utterance"].text()};
}

void read_assignment(const JsonNode& node, AssignmentDesign& a) {
  node.only({"rule", "one_condition_per_laugh", "abandon_after_minutes"});
  if (auto v = node.find("rule")) {
    const std::string rule = v->text();
    if (rule == "balanced")
      a.rule = AssignmentRule::balanced;
    else if (rule == "random")
      a.rule = AssignmentRule::random;
    else
      v->fail("must be \"balanced\" or \"random\"");
  }
  if (auto v = node.find("one_condition_per_laugh")) a.one_condition_per_laugh = v->boolean();
  if (auto v = node.find("abandon_after_minutes")) a.abandon_after_minutes = v->positive();
}

void read_quality_control(const JsonNode& node, StudyDesign& design) {
  node.only({"trapping", "gold"});
  if (auto trap = node.find("trapping")) {
    trap->only({"score"});
    design.trapping.enabled = true;
    design.trapping.score = (*trap)["score"].integer();
  }
  if (auto gold = node.find("gold")) {
    for (const JsonNode& element : gold->elements(-1, "")) {
      element.only({"condition", "utterance", "low", "high"});
      GoldVideo g{read_stimulus(element), element["low"].integer(), element["high"].integer()};
      if (g.high < g.low) element["high"].fail("must be low or above");
      design.gold.push_back(g);
    }
  }
}

// Scores the design asks for must lie on every question's scale.
void check_scores(const StudyDesign& design, const JsonNode& root) {
  for (const RatingQuestion& q : design.questions) {
    const auto on_scale = [&](int score) { return score >= q.min && score <= q.max; };
    if (design.trapping.enabled && !on_scale(design.trapping.score))
      root["quality_control"]["trapping"]["score"].fail("is off the scale of question " + q.id);
    for (std::size_t i = 0; i < design.gold.size(); ++i) {
      if (!on_scale(design.gold[i].low) || !on_scale(design.gold[i].high))
        root["quality_control"]["gold"].elements(-1, "")[i].fail(
            "has a score range off the scale of question " + q.id);
    }
  }
}

void read_questions(const JsonNode& node, StudyDesign& design) {
  design.questions.clear();
  std::set<std::string> ids;
  for (const JsonNode& element : node.elements(-1, "")) {
    design.questions.push_back(read_question(element));
    if (!ids.insert(design.questions.back().id).second)
      element["id"].fail("repeats an earlier question's id");
  }
  if (design.questions.empty()) node.fail("must hold at least one question");
}

}  // namespace

StudyDesign parse_study_design(std::string_view text, const std::string& file) {
  const nlohmann::json document = parse_json_document(text, file);
  const JsonNode root(document, "", file, "a study design");
  root.only({"title", "seed", "videos_per_participant", "assignment", "questions", "consent",
             "instructions", "pre_questionnaire", "post_questionnaire", "training",
             "quality_control", "completion", "screening", "max_request_bytes"});
  StudyDesign design = default_study_design();
  if (auto v = root.find("title")) design.title = v->text();
  if (auto v = root.find("seed")) design.seed = v->count();
  if (auto v = root.find("videos_per_participant"))
    design.videos_per_participant = v->integer(1, 1000);
  if (auto v = root.find("assignment")) read_assignment(*v, design.assignment);
  if (auto v = root.find("questions")) read_questions(*v, design);
  if (auto v = root.find("consent")) design.consent = v->text();
  if (auto v = root.find("instructions")) design.instructions = v->text();
  if (auto v = root.find("pre_questionnaire")) design.pre_questionnaire = read_fields(*v);
  if (auto v = root.find("post_questionnaire")) design.post_questionnaire = read_fields(*v);
  if (auto v = root.find("training")) {
    design.training.clear();
    for (const JsonNode& element : v->elements(-1, "")) {
      element.only({"condition", "utterance"});
      design.training.push_back(read_stimulus(element));
    }
  }
  if (auto v = root.find("quality_control")) read_quality_control(*v, design);
  if (auto v = root.find("completion")) {
    v->only({"code", "redirect"});
    if (auto c = v->find("code")) design.completion_code = c->string();
    if (auto r = v->find("redirect")) {
      design.completion_redirect = r->string();
      if (!design.completion_redirect.empty() && design.completion_redirect.rfind("https://", 0) &&
          design.completion_redirect.rfind("http://", 0))
        r->fail("must be an http:// or https:// address");
    }
  }
  if (auto v = root.find("screening")) {
    try {
      design.screening = parse_screening_rules(v->string());
    } catch (const Error& e) {
      v->fail(e.what());
    }
  }
  if (auto v = root.find("max_request_bytes")) design.max_request_bytes = v->integer(1024, 1 << 20);
  check_scores(design, root);
  return design;
}

const char* to_string(AssignmentRule rule) {
  return rule == AssignmentRule::random ? "random" : "balanced";
}

const char* to_string(QuestionnaireField::Type type) {
  switch (type) {
    case QuestionnaireField::Type::integer: return "integer";
    case QuestionnaireField::Type::choice: return "choice";
    case QuestionnaireField::Type::text: break;
  }
  return "text";
}

namespace {

nlohmann::ordered_json field_json(const QuestionnaireField& f) {
  nlohmann::ordered_json j = {
      {"id", f.id}, {"label", f.label}, {"type", to_string(f.type)}, {"required", f.required}};
  if (f.type == QuestionnaireField::Type::integer) {
    j["min"] = f.min;
    j["max"] = f.max;
  } else if (f.type == QuestionnaireField::Type::choice) {
    j["options"] = f.options;
  } else {
    j["max_length"] = f.max_length;
  }
  return j;
}

nlohmann::ordered_json fields_json(const std::vector<QuestionnaireField>& fields) {
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  for (const QuestionnaireField& f : fields) j.push_back(field_json(f));
  return j;
}

nlohmann::ordered_json questions_json(const std::vector<RatingQuestion>& questions) {
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  for (const RatingQuestion& q : questions)
    j.push_back(
        {{"id", q.id}, {"text", q.text}, {"min", q.min}, {"max", q.max}, {"labels", q.labels}});
  return j;
}

nlohmann::ordered_json stimulus_json(const StimulusReference& s) {
  return {{"condition", s.condition}, {"utterance", s.utterance}};
}

}  // namespace

nlohmann::ordered_json study_design_json(const StudyDesign& design) {
  nlohmann::ordered_json training = nlohmann::ordered_json::array(),
                         gold = nlohmann::ordered_json::array();
  for (const StimulusReference& s : design.training) training.push_back(stimulus_json(s));
  for (const GoldVideo& g : design.gold) {
    nlohmann::ordered_json j = stimulus_json(g.stimulus);
    j["low"] = g.low;
    j["high"] = g.high;
    gold.push_back(j);
  }
  nlohmann::ordered_json quality = {{"gold", gold}};
  if (design.trapping.enabled) quality["trapping"] = {{"score", design.trapping.score}};
  return {
      {"title", design.title},
      {"seed", design.seed},
      {"videos_per_participant", design.videos_per_participant},
      {"assignment",
       {{"rule", to_string(design.assignment.rule)},
        {"one_condition_per_laugh", design.assignment.one_condition_per_laugh},
        {"abandon_after_minutes", design.assignment.abandon_after_minutes}}},
      {"questions", questions_json(design.questions)},
      {"consent", design.consent},
      {"instructions", design.instructions},
      {"pre_questionnaire", fields_json(design.pre_questionnaire)},
      {"post_questionnaire", fields_json(design.post_questionnaire)},
      {"training", training},
      {"quality_control", quality},
      {"completion", {{"code", design.completion_code}, {"redirect", design.completion_redirect}}},
      {"screening", format_screening_rules(design.screening)},
      {"max_request_bytes", design.max_request_bytes}};
}

nlohmann::ordered_json public_study_design_json(const StudyDesign& design) {
  return {{"title", design.title},
          {"consent", design.consent},
          {"instructions", design.instructions},
          {"questions", questions_json(design.questions)},
          {"pre_questionnaire", fields_json(design.pre_questionnaire)},
          {"post_questionnaire", fields_json(design.post_questionnaire)}};
}

}  // namespace lasyn
