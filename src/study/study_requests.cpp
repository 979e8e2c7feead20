#include "study/study_requests.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <initializer_list>

namespace lasyn {
namespace {

[[noreturn]] void refuse(const std::string& message) { throw RequestError(400, message); }

nlohmann::json parse_object(std::string_view body, std::initializer_list<const char*> keys) {
  nlohmann::json json = nlohmann::json::parse(body, nullptr, false);
  if (json.is_discarded()) refuse("the request body is not JSON");
  if (!json.is_object()) refuse("the request body must be a JSON object");
  for (auto it = json.begin(); it != json.end(); ++it) {
    const std::string& key = it.key();
    if (std::none_of(keys.begin(), keys.end(), [&](const char* k) { return key == k; }))
      refuse(fmt::format("unknown member \"{}\"", key.substr(0, 40)));
  }
  return json;
}

std::string short_string(const nlohmann::json& json, const char* key, std::size_t max_bytes) {
  const auto it = json.find(key);
  if (it == json.end()) return {};
  if (!it->is_string()) refuse(fmt::format("\"{}\" must be a string", key));
  const auto& text = it->get_ref<const std::string&>();
  if (text.size() > max_bytes)
    refuse(fmt::format("\"{}\" is longer than {} bytes", key, max_bytes));
  return text;
}

int bounded_integer(const nlohmann::json& value, const std::string& what, int low, int high) {
  if (!value.is_number_integer()) refuse(what + " must be a whole number");
  const auto number = value.get<std::int64_t>();
  if (number < low || number > high)
    throw RequestError(422, fmt::format("{} must be between {} and {}", what, low, high));
  return static_cast<int>(number);
}

std::string video_member(const nlohmann::json& json) {
  const std::string video = short_string(json, "video", 64);
  if (!is_video_id(video)) refuse("\"video\" must be a video id");
  return video;
}

bool hex_of_length(std::string_view text, std::size_t length) {
  return text.size() == length && std::all_of(text.begin(), text.end(), [](char c) {
           return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
         });
}

// Code points of valid UTF-8 (the JSON parser has checked it), as a text field's maxlength counts.
std::size_t characters(const std::string& text) {
  return static_cast<std::size_t>(std::count_if(text.begin(), text.end(), [](char c) {
    return (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  }));
}

void check_answer(const QuestionnaireField& field, const nlohmann::json& value) {
  const std::string what = fmt::format("the answer to \"{}\"", field.id);
  switch (field.type) {
    case QuestionnaireField::Type::integer:
      bounded_integer(value, what, field.min, field.max);
      return;
    case QuestionnaireField::Type::choice:
      if (!value.is_string() || std::find(field.options.begin(), field.options.end(),
                                          value.get<std::string>()) == field.options.end())
        throw RequestError(422, what + " must be one of its options");
      return;
    case QuestionnaireField::Type::text:
      if (!value.is_string()) refuse(what + " must be a string");
      if (characters(value.get_ref<const std::string&>()) >
          static_cast<std::size_t>(field.max_length))
        throw RequestError(422,
                           fmt::format("{} is longer than {} characters", what, field.max_length));
      return;
  }
}

}  // namespace

bool is_video_id(std::string_view text) { return hex_of_length(text, 16); }
bool is_session_token(std::string_view text) { return hex_of_length(text, 32); }

StartRequest parse_start_request(std::string_view body) {
  const nlohmann::json json =
      parse_object(body, {"consent", "prolific_pid", "study_id", "session_id", "screen"});
  if (json.value("consent", nlohmann::json()) != true) refuse("\"consent\" must be true");
  StartRequest start{short_string(json, "prolific_pid", 64), short_string(json, "study_id", 64),
                     short_string(json, "session_id", 64)};
  if (const auto screen = json.find("screen"); screen != json.end()) {
    if (!screen->is_object() || screen->size() != 2 || !screen->contains("width") ||
        !screen->contains("height"))
      refuse("\"screen\" must be {\"width\": W, \"height\": H}");
    start.screen_width = bounded_integer((*screen)["width"], "the screen width", 0, 100000);
    start.screen_height = bounded_integer((*screen)["height"], "the screen height", 0, 100000);
  }
  return start;
}

EmptyRequest parse_empty_request(std::string_view body) {
  parse_object(body, {});
  return {};
}

QuestionnaireRequest parse_questionnaire_request(std::string_view body, const StudyDesign& design) {
  const nlohmann::json json = parse_object(body, {"which", "answers"});
  const std::string which = short_string(json, "which", 8);
  if (which != "pre" && which != "post") refuse("\"which\" must be \"pre\" or \"post\"");
  QuestionnaireRequest request{which == "post", json.value("answers", nlohmann::json())};
  if (!request.answers.is_object()) refuse("\"answers\" must be an object");
  const auto& fields = request.post ? design.post_questionnaire : design.pre_questionnaire;
  for (auto it = request.answers.begin(); it != request.answers.end(); ++it) {
    const std::string& id = it.key();
    const nlohmann::json& value = it.value();
    const auto field = std::find_if(fields.begin(), fields.end(),
                                    [&](const QuestionnaireField& f) { return f.id == id; });
    if (field == fields.end()) refuse(fmt::format("there is no question \"{}\"", id.substr(0, 40)));
    check_answer(*field, value);
  }
  for (const QuestionnaireField& field : fields) {
    if (field.required && !request.answers.contains(field.id))
      throw RequestError(422, fmt::format("\"{}\" needs an answer", field.label));
  }
  return request;
}

VideoEventRequest parse_video_event_request(std::string_view body) {
  const nlohmann::json json = parse_object(body, {"video", "event"});
  const std::string event = short_string(json, "event", 8);
  if (event != "play" && event != "ended") refuse("\"event\" must be \"play\" or \"ended\"");
  return {video_member(json), event == "ended"};
}

RatingRequest parse_rating_request(std::string_view body, const StudyDesign& design) {
  const nlohmann::json json = parse_object(body, {"video", "scores"});
  RatingRequest rating{video_member(json), {}};
  const nlohmann::json scores = json.value("scores", nlohmann::json());
  if (!scores.is_object() || scores.size() != design.questions.size())
    refuse(fmt::format("\"scores\" must hold one score for each of the {} questions",
                       design.questions.size()));
  for (const RatingQuestion& q : design.questions) {
    const auto it = scores.find(q.id);
    if (it == scores.end()) refuse(fmt::format("\"scores\" lacks question \"{}\"", q.id));
    rating.scores[q.id] = bounded_integer(*it, "the score of " + q.id, q.min, q.max);
  }
  return rating;
}

}  // namespace lasyn
