#include "analysis/study_simulation.hpp"

#include <fmt/format.h>
#include <httplib.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <set>

#include "core/error.hpp"
#include "core/progress.hpp"
#include "study/study_requests.hpp"
#include "study/study_schema.hpp"
#include "study/study_store.hpp"

namespace lasyn {
namespace {

using nlohmann::json;

// What the simulated participants know of a study that a real one does not: which video is
// which. Read from its database, since the server (rightly) never tells.
struct StudyVideo {
  bool trapping = false;
  std::string condition, utterance;
  std::uint64_t ordinal = 0;  // the video's place in the manifest: its stream of the rater
};

struct StudyKey {
  StudyDesign design;
  std::map<std::string, StudyVideo> videos;  // by id
  std::set<std::string> conditions;
};

StudyKey read_study_key(const std::filesystem::path& study) {
  SqliteDatabase db = open_study_database(study);
  StudyKey key;
  key.design = stored_study_design(db);
  SqliteStatement select(db, "SELECT id, role, condition, utterance, ordinal FROM videos");
  while (select.step()) {
    const StudyVideo video{select.text(1) == "trapping", select.text(2), select.text(3),
                           static_cast<std::uint64_t>(select.integer(4))};
    if (!video.trapping) key.conditions.insert(video.condition);
    key.videos.emplace(select.text(0), video);
  }
  return key;
}

// How requests reach the study: the bodies the participant's page sends, answered with the
// participant's state (`GET /api/state`'s "state").
class Channel {
 public:
  virtual ~Channel() = default;
  virtual json start(const json& body) = 0;
  virtual json post(const std::string& path, const json& body) = 0;
  virtual void fetch(const std::string& video_url) = 0;
};

// The study's store in this process, through the parsers the server puts before it.
class StoreChannel : public Channel {
 public:
  explicit StoreChannel(StudyStore& store) : store_(store) {}

  json start(const json& body) override {
    participant_ =
        store_.participant(store_.start(parse_start_request(body.dump()), "", kSimulatedUserAgent));
    return store_.state(participant_);
  }

  json post(const std::string& path, const json& body) override {
    const std::string text = body.dump();
    if (path == "/api/questionnaire")
      store_.answer(participant_, parse_questionnaire_request(text, store_.design()));
    else if (path == "/api/instructions") {
      parse_empty_request(text);
      store_.finish_instructions(participant_);
    } else if (path == "/api/event")
      store_.record_event(participant_, parse_video_event_request(text));
    else
      store_.rate(participant_, parse_rating_request(text, store_.design()));
    return store_.state(participant_);
  }

  void fetch(const std::string& video_url) override {
    store_.video(participant_, video_url.substr(video_url.rfind('/') + 1));
  }

 private:
  StudyStore& store_;
  std::int64_t participant_ = 0;
};

// A running `lasyn study serve`, with the session token in the header the page uses.
class HttpChannel : public Channel {
 public:
  HttpChannel(httplib::Client& client, std::string url) : client_(client), url_(std::move(url)) {}

  json start(const json& body) override {
    const json reply = send("/api/start", body);
    headers_.emplace("X-Lasyn-Token", reply.at("token").get<std::string>());
    return reply.at("state");
  }

  json post(const std::string& path, const json& body) override {
    return send(path, body).at("state");
  }

  void fetch(const std::string& video_url) override {
    const httplib::Result result = client_.Get(video_url, headers_);
    check(result, video_url);
  }

 private:
  json send(const std::string& path, const json& body) {
    const httplib::Result result = client_.Post(path, headers_, body.dump(), "application/json");
    check(result, path);
    return json::parse(result->body);
  }

  void check(const httplib::Result& result, const std::string& path) const {
    if (!result)
      throw Error(fmt::format("{}{}: {}", url_, path, httplib::to_string(result.error())));
    if (result->status != 200) {
      const json reply = json::parse(result->body, nullptr, false);
      throw Error(fmt::format("{}{}: HTTP {}: {}", url_, path, result->status,
                              reply.is_object() ? reply.value("error", "") : ""));
    }
  }

  httplib::Client& client_;
  std::string url_;
  httplib::Headers headers_{{"User-Agent", kSimulatedUserAgent}};
};

// A plausible answer: ages around 30, as in an online panel; any option of a choice; a short
// comment where one is required (an optional one is left out, as most participants do).
void answer(const QuestionnaireField& field, Rng& rng, json& answers) {
  switch (field.type) {
    case QuestionnaireField::Type::integer: {
      const int low = std::max(field.min, 18), high = std::min(field.max, 70);
      answers[field.id] = field.id == "age" && low <= high
                              ? static_cast<int>(std::clamp(std::round(rng.normal(30, 9)),
                                                            double(low), double(high)))
                              : rng.integer(field.min, field.max);
      return;
    }
    case QuestionnaireField::Type::choice:
      answers[field.id] = field.options[rng.integer(0, int(field.options.size()) - 1)];
      return;
    case QuestionnaireField::Type::text:
      if (field.required)
        answers[field.id] = std::string("simulated").substr(0, std::size_t(field.max_length));
      return;
  }
}

json questionnaire(const std::vector<QuestionnaireField>& fields, bool post, Rng& rng) {
  json answers = json::object();
  for (const QuestionnaireField& field : fields) answer(field, rng, answers);
  return {{"which", post ? "post" : "pre"}, {"answers", answers}};
}

class SimulatedParticipant {
 public:
  SimulatedParticipant(const StudyKey& key, const SyntheticRater& rater, std::uint64_t index,
                       Rng rng)
      : key_(key), rater_(rater), index_(index), rng_(rng) {}

  // Takes the participant from consent to the thanks page; returns the test videos rated.
  std::size_t take_part(Channel& channel) {
    constexpr int kScreens[][2] = {{1920, 1080}, {1536, 864}, {1366, 768}, {390, 844}};
    const auto& screen = kScreens[rng_.integer(0, 3)];
    json state = channel.start(
        {{"consent", true}, {"screen", {{"width", screen[0]}, {"height", screen[1]}}}});
    // Every step but a video's moves the participant on; each video is one step.
    const std::size_t most_steps = key_.videos.size() + 8;
    for (std::size_t steps = 0; state.at("step") != "done"; ++steps) {
      const std::string step = state.at("step");
      if (steps > most_steps) throw Error(fmt::format("the study stays at step {}", step));
      if (step == "pre_questionnaire" || step == "post_questionnaire") {
        const bool post = step == "post_questionnaire";
        state = channel.post(
            "/api/questionnaire",
            questionnaire(post ? key_.design.post_questionnaire : key_.design.pre_questionnaire,
                          post, rng_));
      } else if (step == "instructions") {
        state = channel.post("/api/instructions", json::object());
      } else {
        state = watch_and_rate(channel, state);
      }
    }
    return rated_;
  }

 private:
  json watch_and_rate(Channel& channel, const json& state) {
    const std::string id = state.at("video").at("id");
    channel.fetch(state.at("video").at("url"));
    for (const char* event : {"play", "ended"})
      channel.post("/api/event", {{"video", id}, {"event", event}});
    const std::vector<int> given = scores(id, state.at("practice"));
    json scores = json::object();
    for (std::size_t q = 0; q < given.size(); ++q) scores[key_.design.questions[q].id] = given[q];
    return channel.post("/api/rating", {{"video", id}, {"scores", scores}});
  }

  std::vector<int> scores(const std::string& id, bool practice) {
    const auto video = key_.videos.find(id);
    if (video == key_.videos.end())
      throw Error(fmt::format("video {} is not in the study (is --url serving --study?)", id));
    const std::vector<RatingQuestion>& questions = key_.design.questions;
    const StudyVideo& v = video->second;
    if (v.trapping) return std::vector<int>(questions.size(), key_.design.trapping.score);
    for (const GoldVideo& gold : key_.design.gold) {
      if (gold.stimulus.condition != v.condition || gold.stimulus.utterance != v.utterance)
        continue;
      std::vector<int> scores;
      for (std::size_t q = 0; q < questions.size(); ++q)
        scores.push_back(rng_.integer(gold.low, gold.high));
      return scores;
    }
    rated_ += practice ? 0 : 1;
    return rater_.scores(index_, v.ordinal, rater_.effect(v.condition), questions);
  }

  const StudyKey& key_;
  const SyntheticRater& rater_;
  std::uint64_t index_;
  Rng rng_;
  std::size_t rated_ = 0;
};

std::unique_ptr<httplib::Client> http_client(const std::string& url, const StudyDesign& design,
                                             const std::filesystem::path& study) {
  auto client = std::make_unique<httplib::Client>(url);
  if (!client->is_valid()) throw Error(fmt::format("--url {}: expected http://HOST:PORT", url));
  client->set_connection_timeout(10);
  client->set_read_timeout(60);
  const httplib::Result reply = client->Get("/api/design");
  if (!reply || reply->status != 200)
    throw Error(fmt::format(
        "--url {}: no study answers there ({})", url,
        reply ? "HTTP " + std::to_string(reply->status) : httplib::to_string(reply.error())));
  if (json::parse(reply->body, nullptr, false) !=
      json::parse(public_study_design_json(design).dump()))
    throw Error(fmt::format("--url {}: serves another study than {}", url, study.string()));
  return client;
}

// The streams of the simulation's generator.
enum Stream : std::uint64_t { kRatings = 0, kParticipants = 1 };

}  // namespace

StudySimulationResult simulate_study(const StudySimulationOptions& options) {
  if (options.participants < 1)
    throw Error(fmt::format("--participants {}: expected at least 1", options.participants));
  const StudyKey key = read_study_key(options.study);
  check_effects_match(options.model.effects, key.conditions, options.study.string());
  const Rng rng(options.seed);
  const SyntheticRater rater(options.model, rng.fork(kRatings));
  std::unique_ptr<StudyStore> store;
  std::unique_ptr<httplib::Client> client;
  if (options.url.empty())
    store = std::make_unique<StudyStore>(options.study);
  else
    client = http_client(options.url, key.design, options.study);

  StudySimulationResult result;
  Progress progress("simulating participants", std::size_t(options.participants));
  for (int i = 0; i < options.participants; ++i) {
    const auto index = static_cast<std::uint64_t>(i);
    SimulatedParticipant participant(key, rater, index, rng.fork(kParticipants).fork(index));
    std::unique_ptr<Channel> channel;
    if (store)
      channel = std::make_unique<StoreChannel>(*store);
    else
      channel = std::make_unique<HttpChannel>(*client, options.url);
    try {
      result.ratings += participant.take_part(*channel);
    } catch (const std::exception& e) {
      throw Error(
          fmt::format("simulated participant {} of {}: {}", i + 1, options.participants, e.what()));
    }
    ++result.participants;
    progress.advance();
  }
  for (const auto& [condition, effect] : options.model.effects)
    result.expected_means[condition] =
        expected_score(effect, options.model, key.design.questions.front());
  return result;
}

std::string format_study_simulation_summary(const StudySimulationOptions& options,
                                            const StudySimulationResult& result) {
  std::string means;
  for (const auto& [condition, mean] : result.expected_means)
    means += fmt::format("{}{} {:.2f}", means.empty() ? "" : ", ", condition, mean);
  return fmt::format(
      "simulated {} participants ({} ratings of test videos; effects {}, sd participant {}, "
      "video {}, noise {} of which {} per question; seed {}) in {}\n"
      "expected mean scores after rounding and clipping: {}\n",
      result.participants, result.ratings, format_rating_effects(options.model.effects),
      options.model.participant_sd, options.model.video_sd, options.model.noise_sd,
      options.model.question_sd, options.seed,
      options.url.empty() ? options.study.string() : options.url, means);
}

}  // namespace lasyn
