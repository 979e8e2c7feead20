#include "tests/support/study_client.hpp"

#include <httplib.h>

#include <chrono>
#include <stdexcept>
#include <string_view>
#include <thread>

namespace lasyn::testing_support {

nlohmann::json HttpReply::json() const { return nlohmann::json::parse(body, nullptr, false); }

std::string HttpReply::header(const std::string& name) const {
  const auto it = headers.find(name);
  return it == headers.end() ? std::string() : it->second;
}

struct StudyClient::Impl {
  httplib::Client http;
  explicit Impl(int port) : http("127.0.0.1", port) {
    http.set_connection_timeout(10);
    http.set_read_timeout(30);
  }
};

StudyClient::StudyClient(int port) : impl_(std::make_unique<Impl>(port)) {}
StudyClient::StudyClient(StudyClient&&) noexcept = default;
StudyClient::~StudyClient() = default;

namespace {

HttpReply reply_of(const httplib::Result& result) {
  HttpReply reply;
  if (!result) {
    reply.body = httplib::to_string(result.error());  // why there is no answer
    return reply;
  }
  reply.status = result->status;
  reply.body = result->body;
  for (const auto& [name, value] : result->headers) reply.headers.emplace(name, value);
  return reply;
}

}  // namespace

HttpReply StudyClient::get(const std::string& path,
                           const std::multimap<std::string, std::string>& headers) {
  httplib::Headers all(headers.begin(), headers.end());
  if (!token.empty()) all.emplace("X-Lasyn-Token", token);
  ++requests;
  return reply_of(impl_->http.Get(path, all));
}

HttpReply StudyClient::post(const std::string& path, const std::string& body,
                            const std::string& content_type) {
  httplib::Headers headers;
  if (!token.empty()) headers.emplace("X-Lasyn-Token", token);
  ++requests;
  return reply_of(impl_->http.Post(path, headers, body, content_type));
}

HttpReply StudyClient::start(nlohmann::json request) {
  request["consent"] = true;
  HttpReply reply = post("/api/start", request.dump());
  if (reply.status == 200) token = reply.json()["token"];
  return reply;
}

nlohmann::json StudyClient::state() {
  const HttpReply reply = get("/api/state");
  if (reply.status != 200)
    throw std::runtime_error("GET /api/state: " + std::to_string(reply.status) + " " + reply.body);
  return reply.json()["state"];
}

nlohmann::json default_pre_answers() {
  return {{"age", 30},
          {"gender", "female"},
          {"audio_expert", "no"},
          {"image_expert", "no"},
          {"laughter_research", "no"},
          {"listening", "headphones"}};
}

nlohmann::json default_post_answers(const std::string& comment) {
  nlohmann::json answers = {
      {"head_motion", "never"}, {"eyes", "sometimes"}, {"synchrony", "never"}, {"sound", "often"}};
  if (!comment.empty()) answers["comment"] = comment;
  return answers;
}

namespace {

nlohmann::json expect_state(const HttpReply& reply, const std::string& what) {
  if (reply.status != 200)
    throw std::runtime_error(what + ": " + std::to_string(reply.status) + " " + reply.body);
  return reply.json()["state"];
}

void fetch_whole(StudyClient& client, const std::string& url) {
  constexpr std::size_t kPiece = 256 * 1024;
  for (std::size_t first = 0;; first += kPiece) {
    const HttpReply piece = client.get(url, {{"Range", "bytes=" + std::to_string(first) + "-" +
                                                           std::to_string(first + kPiece - 1)}});
    if (piece.status != 206)
      throw std::runtime_error("GET " + url + ": " + std::to_string(piece.status));
    const std::string range = piece.header("Content-Range");
    const std::size_t total = std::stoul(range.substr(range.find('/') + 1));
    if (first + kPiece >= total) return;
  }
}

}  // namespace

nlohmann::json run_participant(StudyClient& client, const ParticipantRun& run) {
  nlohmann::json state = client.state();
  while (state["step"] != "done") {
    const std::string step = state["step"];
    if (step == "pre_questionnaire" || step == "post_questionnaire") {
      const nlohmann::json answers =
          step == "pre_questionnaire" ? default_pre_answers() : default_post_answers(run.comment);
      const nlohmann::json body = {{"which", step == "pre_questionnaire" ? "pre" : "post"},
                                   {"answers", answers}};
      state = expect_state(client.post("/api/questionnaire", body.dump()), step);
    } else if (step == "instructions") {
      state = expect_state(client.post("/api/instructions", "{}"), step);
    } else {
      const std::string video = state["video"]["id"];
      if (run.fetch_videos) fetch_whole(client, state["video"]["url"]);
      for (const char* event : {"play", "ended"}) {
        expect_state(
            client.post("/api/event", nlohmann::json{{"video", video}, {"event", event}}.dump()),
            event);
        if (event == std::string_view("play"))
          std::this_thread::sleep_for(std::chrono::duration<double>(run.watch_seconds));
      }
      const int score = run.score(state["position"]);
      if (score < 0) return state;
      const nlohmann::json rating = {{"video", video},
                                     {"scores", {{"Q1", score}, {"Q2", score}, {"Q3", score}}}};
      const auto began = std::chrono::steady_clock::now();
      state = expect_state(client.post("/api/rating", rating.dump()), "rating");
      if (run.on_rating)
        run.on_rating(
            video, std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count());
    }
  }
  return state;
}

}  // namespace lasyn::testing_support
