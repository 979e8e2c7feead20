#include "study/study_requests.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace lasyn {
namespace {

using testing::HasSubstr;

// The status and message of the RequestError `parse` throws.
template <typename Parse>
std::pair<int, std::string> refusal(Parse parse) {
  try {
    parse();
  } catch (const RequestError& e) {
    return {e.status(), e.what()};
  }
  return {200, "(accepted)"};
}

const std::string kVideo = "0123456789abcdef";

TEST(StudyRequests, ReadsWhatThePageSends) {
  const StartRequest start = parse_start_request(
      R"({"consent": true, "prolific_pid": "p1", "study_id": "s", "session_id": "x", "screen": {"width": 390, "height": 844}})");
  EXPECT_EQ(start.prolific_pid, "p1");
  EXPECT_EQ(start.screen_width, 390);
  const StudyDesign design = default_study_design();
  const RatingRequest rating = parse_rating_request(
      R"({"video": ")" + kVideo + R"(", "scores": {"Q1": 0, "Q2": 4, "Q3": 2}})", design);
  EXPECT_EQ(rating.scores, (std::map<std::string, int>{{"Q1", 0}, {"Q2", 4}, {"Q3", 2}}));
  const QuestionnaireRequest post = parse_questionnaire_request(
      R"({"which": "post", "answers": {"head_motion": "never", "eyes": "often", "synchrony": "never", "sound": "sometimes", "comment": "<b>très</b> bien ☺"}})",
      design);
  EXPECT_TRUE(post.post);
  EXPECT_EQ(post.answers["comment"], "<b>très</b> bien ☺");
  EXPECT_TRUE(
      parse_video_event_request(R"({"video": ")" + kVideo + R"(", "event": "ended"})").ended);
}

TEST(StudyRequests, RefusesEverythingElseWithAReason) {
  const StudyDesign d = default_study_design();
  const auto rating = [&](const std::string& body) {
    return refusal([&] { parse_rating_request(body, d); });
  };
  EXPECT_EQ(rating("{"), std::pair(400, std::string("the request body is not JSON")));
  EXPECT_EQ(rating("[]").second, "the request body must be a JSON object");
  EXPECT_EQ(rating("{\"video\": \"" + kVideo + "\", \"scores\": {}, \"extra\": 1}").second,
            "unknown member \"extra\"");
  EXPECT_EQ(rating("{\"video\": \"../../etc/passwd\", \"scores\": {}}").second,
            "\"video\" must be a video id");
  EXPECT_EQ(rating("{\"video\": \"" + kVideo + "\", \"scores\": {\"Q1\": 1, \"Q2\": 1}}").second,
            "\"scores\" must hold one score for each of the 3 questions");
  EXPECT_EQ(rating("{\"video\": \"" + kVideo + "\", \"scores\": {\"Q1\": 1, \"Q2\": 1, \"Q4\": 1}}")
                .second,
            "\"scores\" lacks question \"Q3\"");
  EXPECT_EQ(
      rating("{\"video\": \"" + kVideo + "\", \"scores\": {\"Q1\": 5, \"Q2\": 1, \"Q3\": 1}}"),
      std::pair(422, std::string("the score of Q1 must be between 0 and 4")));
  EXPECT_EQ(
      rating("{\"video\": \"" + kVideo + "\", \"scores\": {\"Q1\": 1.5, \"Q2\": 1, \"Q3\": 1}}")
          .second,
      "the score of Q1 must be a whole number");
  EXPECT_EQ(
      rating("{\"video\": \"" + kVideo + "\", \"scores\": {\"Q1\": \"1\", \"Q2\": 1, \"Q3\": 1}}")
          .second,
      "the score of Q1 must be a whole number");
  // Invalid UTF-8 is not JSON.
  EXPECT_EQ(rating("{\"video\": \"\xff\xfe\"}").second, "the request body is not JSON");

  EXPECT_EQ(refusal([] { parse_start_request("{}"); }).second, "\"consent\" must be true");
  EXPECT_NO_THROW(parse_empty_request("{}"));
  EXPECT_EQ(refusal([] { parse_empty_request(R"({"read": true})"); }).second,
            "unknown member \"read\"");
  EXPECT_EQ(refusal([] {
              parse_start_request(R"({"consent": true, "prolific_pid": ")" + std::string(65, 'x') +
                                  "\"}");
            }).second,
            "\"prolific_pid\" is longer than 64 bytes");
  EXPECT_EQ(refusal([] {
              parse_start_request(R"({"consent": true, "screen": {"width": -1, "height": 2}})");
            }).second,
            "the screen width must be between 0 and 100000");
  EXPECT_EQ(refusal([] {
              parse_video_event_request(R"({"video": "0123456789abcdef", "event": "seek"})");
            }).second,
            "\"event\" must be \"play\" or \"ended\"");

  const auto answers = [&](const std::string& body) {
    return refusal([&] { parse_questionnaire_request(body, d); });
  };
  EXPECT_EQ(answers(R"({"which": "pre", "answers": {"age": 14}})"),
            std::pair(422, std::string("the answer to \"age\" must be between 15 and 99")));
  EXPECT_EQ(answers(R"({"which": "pre", "answers": {"gender": "robot"}})").second,
            "the answer to \"gender\" must be one of its options");
  EXPECT_EQ(answers(R"({"which": "pre", "answers": {"shoe_size": 44}})").second,
            "there is no question \"shoe_size\"");
  EXPECT_EQ(answers(R"({"which": "pre", "answers": {"age": 30}})"),
            std::pair(422, std::string("\"Gender\" needs an answer")));
  EXPECT_EQ(answers(R"({"which": "mid", "answers": {}})").second,
            "\"which\" must be \"pre\" or \"post\"");
  const std::string long_comment(2001, 'a');
  EXPECT_EQ(
      answers(
          R"({"which": "post", "answers": {"head_motion": "never", "eyes": "often", "synchrony": "never", "sound": "never", "comment": ")" +
          long_comment + "\"}}")
          .second,
      "the answer to \"comment\" is longer than 2000 characters");
}

TEST(StudyRequests, TextLengthsCountCharactersAsTheBrowserDoes) {
  const StudyDesign d = default_study_design();
  std::string comment;
  for (int i = 0; i < 2000; ++i) comment += "é";  // 4000 bytes, 2000 characters
  EXPECT_NO_THROW(parse_questionnaire_request(
      R"({"which": "post", "answers": {"head_motion": "never", "eyes": "often", "synchrony": "never", "sound": "never", "comment": ")" +
          comment + "\"}}",
      d));
}

TEST(StudyRequests, TokensAndVideoIdsHaveOneShape) {
  EXPECT_TRUE(is_session_token("0123456789abcdef0123456789abcdef"));
  EXPECT_FALSE(is_session_token("0123456789ABCDEF0123456789abcdef"));
  EXPECT_FALSE(is_session_token("0123456789abcdef"));
  EXPECT_TRUE(is_video_id(kVideo));
  EXPECT_FALSE(is_video_id("0123456789abcdeg"));
}

}  // namespace
}  // namespace lasyn
