#pragma once

// The bodies the participant's page sends (src/study/README.md lists them), parsed strictly:
// a JSON object with exactly the known members, of the right types and sizes, and answers that
// fit the design. Anything else is a RequestError, which the server sends back as a 4xx with
// its message; nothing of a refused request is stored.
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <string_view>

#include "study/study_design.hpp"

namespace lasyn {

class RequestError : public std::runtime_error {
 public:
  RequestError(int status, const std::string& message)
      : std::runtime_error(message), status_(status) {}
  int status() const { return status_; }

 private:
  int status_;
};

struct StartRequest {
  std::string prolific_pid, study_id, session_id;  // from the entry URL, may be empty
  int screen_width = 0, screen_height = 0;
};

struct QuestionnaireRequest {
  bool post = false;  // "pre" or "post"
  // Field id -> the answer, as JSON: a number for integer fields, a string otherwise.
  nlohmann::json answers;
};

struct VideoEventRequest {
  std::string video;
  bool ended = false;  // "ended"; otherwise "play"
};

struct RatingRequest {
  std::string video;
  std::map<std::string, int> scores;  // question id -> score
};

// What marks a step done without saying more: `{}`.
struct EmptyRequest {};

StartRequest parse_start_request(std::string_view body);
EmptyRequest parse_empty_request(std::string_view body);
QuestionnaireRequest parse_questionnaire_request(std::string_view body, const StudyDesign& design);
VideoEventRequest parse_video_event_request(std::string_view body);
RatingRequest parse_rating_request(std::string_view body, const StudyDesign& design);

// A video id as the study makes them (16 lowercase hex digits) and a session token (32).
bool is_video_id(std::string_view text);
bool is_session_token(std::string_view text);

}  // namespace lasyn
