// `lasyn study init` on the quick run's stimuli and `lasyn study serve` on loopback, driven
// over HTTP as a participant's browser would: the whole path with its exports, resume after a
// dropped connection, Range requests byte for byte, blindness (nothing the browser receives
// names a condition or a laugh, the MP4s' own tags included), and every bad request answered
// with a 4xx and a message, nothing stored.
#include <arpa/inet.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <regex>

#include "core/files.hpp"
#include "formats/stimulus_manifest.hpp"
#include "tests/support/command.hpp"
#include "tests/support/ffprobe.hpp"
#include "tests/support/lasyn_program.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/run_quick_fixture.hpp"
#include "tests/support/scratch_dir.hpp"
#include "tests/support/study_client.hpp"
#include "tests/support/study_server_process.hpp"

namespace lasyn {
namespace {

namespace fs = std::filesystem;
using testing::HasSubstr;
using testing::Not;
using namespace testing_support;

std::string trimmed(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  return text;
}

class StudyHttp : public testing::Test {
 protected:
  void SetUp() override {
    stimuli_ = run_quick_fixture() / "out/stimuli";
    manifest_ = read_stimulus_manifest(stimuli_ / "manifest.json");
    write_file(
        dir_ / "design.json",
        nlohmann::json{
            {"videos_per_participant", 3},
            {"training", {{{"condition", "C1"}, {"utterance", manifest_.videos.back().utterance}}}},
            {"completion",
             {{"code", "LASYN-OK"}, {"redirect", "https://example.org/done?cc=LASYN-OK"}}}}
            .dump());
    run_checked(lasyn_command("study init --stimuli " + stimuli_.string() + " --out " +
                              study().string() + " --design " + (dir_ / "design.json").string()));
    server_ = std::make_unique<StudyServerProcess>(study(), dir_ / "serve.log");
  }

  fs::path study() const { return dir_ / "study"; }

  // What a study's tables hold, as one line, to show that a refused request changed nothing.
  std::string stored() {
    return run_checked(
        "sqlite3 " + (study() / "study.sqlite").string() +
        " \"SELECT (SELECT COUNT(*) FROM participants), (SELECT COUNT(*) FROM ratings), "
        "(SELECT SUM(plays) FROM assignments), (SELECT COUNT(*) FROM assignments WHERE rated IS "
        "NOT NULL), "
        "(SELECT GROUP_CONCAT(step) FROM participants)\"");
  }

  // The file behind a video id, from the study's own table.
  fs::path file_of(const std::string& id) {
    return trimmed(run_checked("sqlite3 " + (study() / "study.sqlite").string() +
                               " \"SELECT file FROM videos WHERE id = '" + id + "'\""));
  }

  StudyClient participant_at_first_video() {
    StudyClient client(server_->port());
    EXPECT_EQ(client.start().status, 200);
    EXPECT_EQ(client
                  .post("/api/questionnaire",
                        nlohmann::json{{"which", "pre"}, {"answers", default_pre_answers()}}.dump())
                  .status,
              200);
    EXPECT_EQ(client.post("/api/instructions", "{}").status, 200);
    return client;
  }

  ScratchDir dir_{"study_http"};
  fs::path stimuli_;
  StimulusManifest manifest_;
  std::unique_ptr<StudyServerProcess> server_;
};

TEST_F(StudyHttp, AParticipantTakesTheWholePath) {
  StudyClient client(server_->port());
  const HttpReply page = client.get("/?PROLIFIC_PID=abc&STUDY_ID=s1&SESSION_ID=x9");
  ASSERT_EQ(page.status, 200);
  EXPECT_THAT(page.header("Content-Type"), HasSubstr("text/html"));
  EXPECT_THAT(page.header("Content-Security-Policy"), HasSubstr("script-src 'self'"));
  EXPECT_THAT(page.header("Content-Security-Policy"), Not(HasSubstr("unsafe-inline")));
  EXPECT_EQ(page.header("X-Content-Type-Options"), "nosniff");
  EXPECT_THAT(page.body, Not(HasSubstr("<script>")));
  EXPECT_THAT(page.body, Not(HasSubstr("http")));  // nothing from outside
  EXPECT_THAT(client.get("/app.js").header("Content-Type"), HasSubstr("text/javascript"));

  const HttpReply start = client.start({{"prolific_pid", "abc"},
                                        {"study_id", "s1"},
                                        {"session_id", "x9"},
                                        {"screen", {{"width", 1280}, {"height", 800}}}});
  ASSERT_EQ(start.status, 200) << start.body;
  EXPECT_EQ(client.token.size(), 32u);
  const std::string cookie = start.header("Set-Cookie");
  EXPECT_THAT(cookie, HasSubstr("lasyn_token=" + client.token));
  EXPECT_THAT(cookie, HasSubstr("HttpOnly"));
  EXPECT_THAT(cookie, HasSubstr("SameSite=Strict"));

  std::vector<int> positions;
  ParticipantRun run;
  run.score = [&](int k) {
    positions.push_back(k);
    return k % 5;
  };
  run.comment = "<script>alert('é')</script> «très» ☺";
  const nlohmann::json done = run_participant(client, run);
  EXPECT_EQ(positions, (std::vector<int>{1, 1, 2, 3}));  // the practice video, then the three
  EXPECT_EQ(done["completion"]["code"], "LASYN-OK");
  EXPECT_EQ(done["completion"]["redirect"], "https://example.org/done?cc=LASYN-OK");

  run_checked(lasyn_command("study export --study " + study().string() + " --out " +
                            (dir_ / "export").string()));
  if (oracle_missing(missing_python_modules({"pandas"}))) return;
  const std::string check = run_checked(
      "/usr/bin/python3 -c \"import csv, sys, pandas\n"
      "r = pandas.read_csv(sys.argv[1] + '/ratings.csv')\n"
      "t = pandas.read_csv(sys.argv[1] + '/training-ratings.csv')\n"
      "p = list(csv.DictReader(open(sys.argv[1] + '/participants.csv', encoding='utf-8')))\n"
      "c = list(csv.DictReader(open(sys.argv[1] + '/comments.csv', encoding='utf-8')))\n"
      "print(len(r), len(t), sorted(r.score.unique()), sorted(r.position.unique()), r.ended.all(), "
      "(r.plays == 1).all())\n"
      "print(p[0]['status'], p[0]['prolific_pid'], p[0]['study_id'], p[0]['session_id'], "
      "p[0]['screen_width'], p[0]['pre_age'], p[0]['post_sound'])\n"
      "print(c[0]['text'])\" " +
      (dir_ / "export").string());
  std::istringstream lines(check);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "9 3 [1, 2, 3] [2, 3, 4] True True");
  std::getline(lines, line);
  EXPECT_EQ(line, "finished abc s1 x9 1280 30 often");
  std::getline(lines, line);
  EXPECT_EQ(line, "<script>alert('é')</script> «très» ☺");
  EXPECT_THAT(run_checked(lasyn_command("study status --study " + study().string())),
              HasSubstr("participants: 1 started, 1 finished, 0 active, 0 abandoned"));
  EXPECT_THAT(server_->log(), HasSubstr("participant 1: finished"));
}

TEST_F(StudyHttp, NothingTheBrowserReceivesNamesAConditionOrALaugh) {
  StudyClient client = participant_at_first_video();
  std::string received = client.get("/").body + client.get("/app.js").body +
                         client.get("/app.css").body + client.get("/api/design").body;
  std::set<std::string> ids;
  ParticipantRun run;
  run.fetch_videos = false;
  run.score = [&](int) {
    const nlohmann::json state = client.state();
    received += state.dump();
    ids.insert(state["video"]["id"].get<std::string>());
    return 1;
  };
  run_participant(client, run);
  received += client.state().dump();
  ASSERT_EQ(ids.size(), 4u);
  std::set<std::string> names;
  for (const StimulusRecord& v : manifest_.videos) names.insert(v.utterance);
  for (const std::string& name : names) EXPECT_THAT(received, Not(HasSubstr(name)));
  EXPECT_FALSE(std::regex_search(received, std::regex("\\bC[1-4]\\b"))) << received;
  for (const std::string& id : ids) {
    const HttpReply video = client.get("/video/" + id);
    ASSERT_EQ(video.status, 200);
    EXPECT_EQ(video.header("Content-Disposition"), "");
    write_file(dir_ / "served.mp4", video.body);
    const MediaProbe probe = probe_media(dir_ / "served.mp4");
    const std::string tags = probe.format.dump() + probe.video.dump() + probe.audio.dump();
    for (const std::string& name : names) EXPECT_THAT(tags, Not(HasSubstr(name)));
    EXPECT_FALSE(std::regex_search(tags, std::regex("\\bC[1-4]\\b"))) << tags;
  }
}

TEST_F(StudyHttp, RangeRequestsAreAnsweredByteForByte) {
  StudyClient client = participant_at_first_video();
  const std::string id = client.state()["video"]["id"];
  const std::string bytes = read_file(file_of(id));
  const std::size_t size = bytes.size();
  const HttpReply whole = client.get("/video/" + id);
  EXPECT_EQ(whole.status, 200);
  EXPECT_EQ(whole.header("Content-Type"), "video/mp4");
  EXPECT_EQ(whole.header("Accept-Ranges"), "bytes");
  EXPECT_THAT(whole.header("Cache-Control"), HasSubstr("private"));
  EXPECT_TRUE(whole.body == bytes);
  struct Case {
    std::string range;
    std::size_t first, last;
  };
  for (const Case& c :
       std::vector<Case>{{"bytes=0-1", 0, 1},
                         {"bytes=100-4195", 100, 4195},
                         {"bytes=" + std::to_string(size - 10) + "-", size - 10, size - 1},
                         {"bytes=-777", size - 777, size - 1},
                         {"bytes=" + std::to_string(size - 5) + "-99999999", size - 5, size - 1}}) {
    const HttpReply part = client.get("/video/" + id, {{"Range", c.range}});
    EXPECT_EQ(part.status, 206) << c.range;
    EXPECT_EQ(part.header("Content-Range"), "bytes " + std::to_string(c.first) + "-" +
                                                std::to_string(c.last) + "/" +
                                                std::to_string(size));
    EXPECT_EQ(part.header("Content-Length"), std::to_string(c.last - c.first + 1)) << c.range;
    EXPECT_TRUE(part.body == bytes.substr(c.first, c.last - c.first + 1)) << c.range;
  }
  const HttpReply outside =
      client.get("/video/" + id, {{"Range", "bytes=" + std::to_string(size) + "-"}});
  EXPECT_EQ(outside.status, 416);
  EXPECT_EQ(outside.header("Content-Range"), "bytes */" + std::to_string(size));
  // The cookie alone is enough, as for a <video> element.
  StudyClient by_cookie(server_->port());
  const HttpReply cookie =
      by_cookie.get("/video/" + id, {{"Cookie", "other=1; lasyn_token=" + client.token}});
  EXPECT_EQ(cookie.status, 200);
  EXPECT_EQ(by_cookie.get("/video/" + id + "?t=" + client.token).status, 200);
}

// A request sent whole whose answer never arrives: the connection drops before it.
void send_and_drop(int port, const std::string& request) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  ASSERT_EQ(::write(fd, request.data(), request.size()), static_cast<ssize_t>(request.size()));
  ::shutdown(fd, SHUT_WR);
  ::close(fd);
}

TEST_F(StudyHttp, ADroppedConnectionLosesNothing) {
  StudyClient client = participant_at_first_video();
  ASSERT_EQ(client.state()["practice"], true);
  const std::string video = client.state()["video"]["id"];
  for (const char* event : {"play", "ended"})
    ASSERT_EQ(
        client.post("/api/event", nlohmann::json{{"video", video}, {"event", event}}.dump()).status,
        200);
  const std::string rating =
      nlohmann::json{{"video", video}, {"scores", {{"Q1", 1}, {"Q2", 2}, {"Q3", 3}}}}.dump();
  send_and_drop(server_->port(),
                "POST /api/rating HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
                "X-Lasyn-Token: " +
                    client.token + "\r\nContent-Length: " + std::to_string(rating.size()) +
                    "\r\nConnection: close\r\n\r\n" + rating);
  // The page retries after the drop: the rating is in, and the retry is acknowledged.
  for (int tries = 0; tries < 100 && client.state()["video"]["id"] == video; ++tries) usleep(20000);
  const nlohmann::json state = client.state();
  EXPECT_NE(state["video"]["id"], video);
  EXPECT_EQ(state["practice"], false);
  EXPECT_EQ(client.post("/api/rating", rating).status, 200);
  // A reload: a new connection with the token from the URL, or with the cookie alone.
  StudyClient reloaded(server_->port());
  EXPECT_EQ(reloaded.get("/api/state?t=" + client.token).json()["state"], state);
  EXPECT_EQ(reloaded.get("/api/state", {{"Cookie", "lasyn_token=" + client.token}}).json()["state"],
            state);
  reloaded.token = client.token;
  EXPECT_EQ(reloaded.start().json()["token"], client.token);  // starting again continues
  EXPECT_THAT(stored(), HasSubstr("1|3|"));
}

TEST_F(StudyHttp, BadRequestsAreRefusedWithAMessageAndLeaveNoTrace) {
  StudyClient client = participant_at_first_video();
  const nlohmann::json state = client.state();
  const std::string video = state["video"]["id"], next = state["next"]["id"];
  StudyClient other(server_->port());
  ASSERT_EQ(other.start().status, 200);
  // A video of the other participant's that is not this one's.
  const std::string foreign =
      trimmed(run_checked("sqlite3 " + (study() / "study.sqlite").string() +
                          " \"SELECT video FROM assignments WHERE participant = 2 AND video NOT IN "
                          "(SELECT video FROM assignments WHERE participant = 1) LIMIT 1\""));
  ASSERT_FALSE(foreign.empty());
  const std::string before = stored();
  const auto rating = [](const std::string& v, int q1) {
    return nlohmann::json{{"video", v}, {"scores", {{"Q1", q1}, {"Q2", 2}, {"Q3", 3}}}}.dump();
  };
  struct Case {
    std::string what;
    std::function<HttpReply()> send;
    int status;
    std::string message;
  };
  StudyClient stranger(server_->port());
  stranger.token = "0123456789abcdef0123456789abcdef";
  StudyClient malformed(server_->port());
  malformed.token = "<script>";
  const std::vector<Case> cases = {
      {"malformed JSON", [&] { return client.post("/api/rating", "{\"video\": "); }, 400,
       "the request body is not JSON"},
      {"not an object", [&] { return client.post("/api/event", "[1, 2]"); }, 400,
       "must be a JSON object"},
      {"a form post",
       [&] { return client.post("/api/rating", "video=1", "application/x-www-form-urlencoded"); },
       415, "application/json"},
      {"an oversized body",
       [&] { return client.post("/api/questionnaire", std::string(20000, ' ') + "{}"); }, 413,
       "too large"},
      {"an unknown token", [&] { return stranger.post("/api/rating", rating(video, 1)); }, 401,
       "unknown session"},
      {"a forged token", [&] { return malformed.get("/api/state"); }, 401, "no valid session"},
      {"no token", [&] { return StudyClient(server_->port()).get("/api/state"); }, 401,
       "no valid session"},
      {"rating another's video", [&] { return client.post("/api/rating", rating(foreign, 1)); },
       403, "not one of yours"},
      {"rating before the end", [&] { return client.post("/api/rating", rating(video, 1)); }, 409,
       "not played to its end"},
      {"rating the next video", [&] { return client.post("/api/rating", rating(next, 1)); }, 409,
       "not the video being shown"},
      {"an out-of-range score", [&] { return client.post("/api/rating", rating(video, 9)); }, 422,
       "between 0 and 4"},
      {"a score as text",
       [&] {
         return client.post("/api/rating", R"({"video": ")" + video +
                                               R"(", "scores": {"Q1": "4", "Q2": 2, "Q3": 3}})");
       },
       400, "whole number"},
      {"an unknown member",
       [&] {
         return client.post("/api/rating",
                            R"({"video": ")" + video + R"(", "scores": {}, "admin": true})");
       },
       400, "unknown member \"admin\""},
      {"an event for another video",
       [&] {
         return client.post("/api/event",
                            nlohmann::json{{"video", foreign}, {"event", "play"}}.dump());
       },
       409, "not the video being shown"},
      {"an unknown event",
       [&] {
         return client.post("/api/event",
                            nlohmann::json{{"video", video}, {"event", "seeked"}}.dump());
       },
       400, "\"event\""},
      {"the pre-questionnaire again, changed",
       [&] {
         nlohmann::json answers = default_pre_answers();
         answers["age"] = 31;
         return client.post("/api/questionnaire",
                            nlohmann::json{{"which", "pre"}, {"answers", answers}}.dump());
       },
       409, "not the one to answer now"},
      {"a video by path", [&] { return client.get("/video/../../etc/passwd"); }, 404, "not found"},
      {"a video by encoded path", [&] { return client.get("/video/%2e%2e%2fstudy.sqlite"); }, 404,
       "not found"},
      {"another's video", [&] { return client.get("/video/" + foreign); }, 404, "no such video"},
      {"the database", [&] { return client.get("/study.sqlite"); }, 404, "not found"},
      {"the manifest", [&] { return client.get("/manifest.json"); }, 404, "not found"},
  };
  for (const Case& c : cases) {
    const HttpReply reply = c.send();
    EXPECT_EQ(reply.status, c.status) << c.what << ": " << reply.body;
    EXPECT_THAT(reply.json().value("error", ""), HasSubstr(c.message))
        << c.what << ": " << reply.body;
    EXPECT_EQ(reply.header("X-Content-Type-Options"), "nosniff") << c.what;
  }
  EXPECT_EQ(stored(), before);
}

}  // namespace
}  // namespace lasyn
