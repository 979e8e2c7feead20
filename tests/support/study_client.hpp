#pragma once

// A participant of `lasyn study serve`, as the tests and the load benchmark play one: HTTP
// over loopback with cpp-httplib's client, the session token sent as the page sends it.
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

namespace lasyn::testing_support {

struct HttpReply {
  int status = 0;  // 0: no answer (connection refused or dropped)
  std::string body;
  std::multimap<std::string, std::string> headers;
  nlohmann::json json() const;                        // the body as JSON; null if it is not
  std::string header(const std::string& name) const;  // "" when absent
};

class StudyClient {
 public:
  explicit StudyClient(int port);
  StudyClient(StudyClient&&) noexcept;
  ~StudyClient();

  HttpReply get(const std::string& path,
                const std::multimap<std::string, std::string>& headers = {});
  HttpReply post(const std::string& path, const std::string& body,
                 const std::string& content_type = "application/json");

  // POST /api/start with `request` (consent added); keeps the token. Returns the reply.
  HttpReply start(nlohmann::json request = nlohmann::json::object());
  nlohmann::json state();  // GET /api/state's "state"

  std::string token;
  std::size_t requests = 0;  // sent so far

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Answers for the default design's questionnaires.
nlohmann::json default_pre_answers();
nlohmann::json default_post_answers(const std::string& comment);

struct ParticipantRun {
  // Called before each video's rating is sent, after its play and end were reported;
  // returns the score to give (every question), or a negative number to stop there.
  std::function<int(int position)> score = [](int) { return 2; };
  // Fetches each video whole, in 256 KiB Range requests, as a browser streams it.
  bool fetch_videos = true;
  // Seconds between a video's play and its end: the time a participant spends watching.
  double watch_seconds = 0;
  // Called for each acknowledged rating with its video and how long the answer took.
  std::function<void(const std::string& video, double seconds)> on_rating;
  std::string comment = "";
};

// Takes a started participant from wherever they are to the end (or until `score` says
// stop); returns the final state. Throws std::runtime_error on any unexpected answer.
nlohmann::json run_participant(StudyClient& client, const ParticipantRun& run);

}  // namespace lasyn::testing_support
