#include "study/study_store.hpp"

#include <fmt/format.h>

#include <chrono>
#include <map>
#include <set>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "study/secure_random.hpp"
#include "study/study_schema.hpp"
#include "study/video_assignment.hpp"

namespace lasyn {

double system_clock_seconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

namespace {

std::string first_step(const StudyDesign& design) {
  return design.pre_questionnaire.empty() ? "instructions" : "pre_questionnaire";
}

// A header's bytes are not checked UTF-8, and the exports must be: user agents are ASCII.
std::string printable_ascii(const std::string& text, std::size_t max_bytes) {
  std::string kept;
  for (const char c : text.substr(0, max_bytes)) kept += c >= 32 && c < 127 ? c : '?';
  return kept;
}

nlohmann::json video_json(const std::string& id) { return {{"id", id}, {"url", "/video/" + id}}; }

// Training videos first, in the design's order; then the drawn videos with the gold and
// trapping videos each put at a random place after the first.
struct Sequence {
  std::vector<std::pair<std::string, std::string>> items;  // (video id, kind)
  void insert_later(std::string id, const char* kind, Rng& rng, std::size_t first) {
    const std::size_t span = items.size() - first;  // places after the first drawn video
    const std::size_t at = first + 1 + (span ? rng.next_u64() % span : 0);
    items.insert(items.begin() + static_cast<std::ptrdiff_t>(std::min(at, items.size())),
                 {std::move(id), kind});
  }
};

struct Position {
  bool any = false;  // false when every video is rated
  std::int64_t position = 0;
  std::string video, kind;
  bool ended = false;
};

std::string step(SqliteDatabase& db, std::int64_t participant) {
  SqliteStatement select(db, "SELECT step FROM participants WHERE id = ?1");
  if (!select.bind_all(participant).step()) throw RequestError(401, "unknown participant");
  return select.text(0);
}

// The first video not yet rated.
Position current(SqliteDatabase& db, std::int64_t participant) {
  SqliteStatement select(db,
                         "SELECT position, video, kind, ended FROM assignments WHERE participant = "
                         "?1 AND rated IS NULL ORDER BY position LIMIT 1");
  if (!select.bind_all(participant).step()) return {};
  return {true, select.integer(0), select.text(1), select.text(2), select.integer(3) != 0};
}

}  // namespace

StudyStore::StudyStore(const std::filesystem::path& study_dir, StudyClock clock)
    : db_(open_study_database(study_dir)),
      reader_(open_study_database(study_dir)),
      design_(stored_study_design(db_)),
      clock_(std::move(clock)) {}

void StudyStore::emit(std::int64_t participant, std::string what) {
  if (listener_) listener_({participant, std::move(what)});
}

std::int64_t StudyStore::participant(std::string_view token) {
  if (!is_session_token(token))
    throw RequestError(401, "no valid session: start from the study's first page");
  std::lock_guard lock(reader_mutex_);
  SqliteStatement select(reader_, "SELECT id FROM participants WHERE token = ?1");
  if (!select.bind_all(token).step())
    throw RequestError(401, "unknown session: start from the study's first page");
  return select.integer(0);
}

void StudyStore::touch(std::int64_t participant) {
  // A participant back after the timeout holds their videos again.
  SqliteStatement update(db_,
                         "UPDATE participants SET last_seen = ?2, status = CASE status WHEN "
                         "'abandoned' THEN 'active' ELSE status END WHERE id = ?1");
  update.bind_all(participant, clock_()).run();
}

void StudyStore::release_abandoned() {
  const double cutoff = clock_() - 60 * design_.assignment.abandon_after_minutes;
  SqliteStatement update(db_,
                         "UPDATE participants SET status = 'abandoned' WHERE status = 'active' "
                         "AND last_seen < ?1");
  update.bind_all(cutoff).run();
}

std::int64_t StudyStore::insert_participant(const StartRequest& request, const std::string& token,
                                            const std::string& user_agent) {
  SqliteStatement insert(
      db_,
      "INSERT INTO participants (token, status, step, started, last_seen, "
      "prolific_pid, study_id, session_id, user_agent, screen_width, "
      "screen_height) VALUES (?1, 'active', ?2, ?3, ?3, ?4, ?5, ?6, ?7, ?8, ?9)");
  insert
      .bind_all(token, first_step(design_), clock_(), request.prolific_pid, request.study_id,
                request.session_id, printable_ascii(user_agent, 512), request.screen_width,
                request.screen_height)
      .run();
  return db_.last_insert_id();
}

namespace {

// The stimuli with how many videos each has with participants who count (finished, or active
// within the timeout), by manifest order.
struct StimulusPool {
  std::vector<std::string> ids;
  std::vector<AssignableVideo> videos;
  std::map<std::pair<std::string, std::string>, std::string> id_of;  // (condition, utterance)

  const std::string& id(const StimulusReference& s) const {
    return id_of.at({s.condition, s.utterance});
  }
};

StimulusPool stimulus_pool(SqliteDatabase& db) {
  SqliteStatement select(db, R"sql(
    SELECT v.id, v.condition, v.utterance,
      (SELECT COUNT(*) FROM assignments a JOIN participants p ON p.id = a.participant
       WHERE a.video = v.id AND a.kind = 'test' AND p.status != 'abandoned')
    FROM videos v WHERE v.role = 'stimulus' ORDER BY v.ordinal)sql");
  StimulusPool pool;
  while (select.step()) {
    pool.ids.push_back(select.text(0));
    pool.videos.push_back({select.text(1), select.text(2), static_cast<int>(select.integer(3))});
    pool.id_of[{select.text(1), select.text(2)}] = select.text(0);
  }
  return pool;
}

}  // namespace

void StudyStore::assign_videos(std::int64_t participant) {
  const StimulusPool pool = stimulus_pool(db_);
  Sequence sequence;
  std::set<std::string> apart;  // shown for another reason than the draw
  for (const StimulusReference& t : design_.training) {
    sequence.items.emplace_back(pool.id(t), "training");
    apart.insert(pool.id(t));
  }
  for (const GoldVideo& g : design_.gold) apart.insert(pool.id(g.stimulus));
  std::vector<std::string> drawable_ids;
  std::vector<AssignableVideo> drawable;
  for (std::size_t i = 0; i < pool.ids.size(); ++i) {
    if (apart.count(pool.ids[i])) continue;
    drawable_ids.push_back(pool.ids[i]);
    drawable.push_back(pool.videos[i]);
  }
  Rng rng = Rng(design_.seed).fork(static_cast<std::uint64_t>(participant));
  const std::size_t first = sequence.items.size();
  for (const std::size_t i :
       draw_videos(drawable, design_.videos_per_participant, design_.assignment, rng))
    sequence.items.emplace_back(drawable_ids[i], "test");
  for (const GoldVideo& g : design_.gold)
    sequence.insert_later(pool.id(g.stimulus), "gold", rng, first);
  if (design_.trapping.enabled) {
    SqliteStatement trap(db_, "SELECT id FROM videos WHERE role = 'trapping'");
    if (!trap.step())
      throw Error(db_.file(), "the design has a trapping video, the study does not");
    sequence.insert_later(trap.text(0), "trapping", rng, first);
  }
  SqliteStatement insert(
      db_, "INSERT INTO assignments (participant, position, video, kind) VALUES (?1, ?2, ?3, ?4)");
  for (std::size_t i = 0; i < sequence.items.size(); ++i)
    insert
        .bind_all(participant, static_cast<std::int64_t>(i), sequence.items[i].first,
                  sequence.items[i].second)
        .run();
}

std::string StudyStore::start(const StartRequest& request, std::string_view token,
                              const std::string& user_agent) {
  std::lock_guard lock(mutex_);
  if (is_session_token(token)) {
    SqliteStatement select(db_, "SELECT id FROM participants WHERE token = ?1");
    if (select.bind_all(token).step()) return std::string(token);
  }
  SqliteTransaction transaction(db_);
  release_abandoned();
  const std::string new_token = secure_random_hex(16);
  const std::int64_t id = insert_participant(request, new_token, user_agent);
  assign_videos(id);
  transaction.commit();
  // The log is one line per event: an identifier sent by the browser cannot break it.
  const std::string pid = printable_ascii(request.prolific_pid, 64);
  emit(id, fmt::format("started{}", pid.empty() ? "" : " (Prolific " + pid + ")"));
  return new_token;
}

nlohmann::json StudyStore::state(std::int64_t participant) {
  std::lock_guard lock(reader_mutex_);
  const std::string now = step(reader_, participant);
  nlohmann::json state = {{"step", now}};
  if (now == "done") {
    state["completion"] = {{"code", design_.completion_code},
                           {"redirect", design_.completion_redirect}};
  } else if (now == "video") {
    const Position p = current(reader_, participant);
    const auto training = static_cast<std::int64_t>(design_.training.size());
    const bool practice = p.kind == "training";
    SqliteStatement count(reader_, "SELECT COUNT(*) FROM assignments WHERE participant = ?1");
    count.bind_all(participant).step();
    state["video"] = video_json(p.video);
    state["video"]["ended"] = p.ended;
    state["practice"] = practice;
    state["position"] = practice ? p.position + 1 : p.position - training + 1;
    state["total"] = practice ? training : count.integer(0) - training;
    SqliteStatement next(reader_,
                         "SELECT video FROM assignments WHERE participant = ?1 AND position = ?2");
    state["next"] = next.bind_all(participant, p.position + 1).step() ? video_json(next.text(0))
                                                                      : nlohmann::json();
  }
  return state;
}

void StudyStore::advance_after(std::int64_t participant, const std::string& finished_step) {
  std::string to = "done";
  if (finished_step == "pre_questionnaire")
    to = "instructions";
  else if (finished_step == "instructions")
    to = "video";
  else if (finished_step == "video" && !design_.post_questionnaire.empty())
    to = "post_questionnaire";
  SqliteStatement update(db_, "UPDATE participants SET step = ?2 WHERE id = ?1");
  update.bind_all(participant, to).run();
  if (to == "done") finish(participant);
}

void StudyStore::answer(std::int64_t participant, const QuestionnaireRequest& request) {
  std::lock_guard lock(mutex_);
  const char* column = request.post ? "post_answers" : "pre_answers";
  const std::string wanted = request.post ? "post_questionnaire" : "pre_questionnaire";
  SqliteTransaction transaction(db_);
  touch(participant);
  const std::string now = step(db_, participant);
  if (now != wanted) {
    // A retry of an answer already stored (its acknowledgement lost on the way) is fine.
    SqliteStatement stored(db_, fmt::format("SELECT {} FROM participants WHERE id = ?1", column));
    stored.bind_all(participant).step();
    if (!stored.is_null(0) && nlohmann::json::parse(stored.text(0)) == request.answers) return;
    throw RequestError(409,
                       fmt::format("this questionnaire is not the one to answer now ({})", now));
  }
  SqliteStatement update(db_, fmt::format("UPDATE participants SET {} = ?2 WHERE id = ?1", column));
  update.bind_all(participant, request.answers.dump()).run();
  advance_after(participant, wanted);
  transaction.commit();
  emit(participant, fmt::format("answered the {}-questionnaire", request.post ? "post" : "pre"));
}

void StudyStore::finish_instructions(std::int64_t participant) {
  std::lock_guard lock(mutex_);
  SqliteTransaction transaction(db_);
  touch(participant);
  const std::string now = step(db_, participant);
  if (now == "pre_questionnaire") throw RequestError(409, "the questionnaire comes first");
  if (now == "instructions") advance_after(participant, now);
  transaction.commit();
}

void StudyStore::record_event(std::int64_t participant, const VideoEventRequest& request) {
  std::lock_guard lock(mutex_);
  SqliteTransaction transaction(db_);
  touch(participant);
  if (step(db_, participant) != "video") throw RequestError(409, "no video is being shown now");
  const Position p = current(db_, participant);
  if (p.video != request.video) throw RequestError(409, "this is not the video being shown now");
  const double now = clock_();
  if (request.ended) {
    SqliteStatement update(db_,
                           "UPDATE assignments SET ended = 1, ended_at = COALESCE(ended_at, ?3) "
                           "WHERE participant = ?1 AND video = ?2 AND plays > 0");
    update.bind_all(participant, request.video, now).run();
    if (db_.changes() == 0) throw RequestError(409, "the video ended before it was played");
  } else {
    SqliteStatement update(db_,
                           "UPDATE assignments SET plays = plays + 1, shown = COALESCE(shown, ?3) "
                           "WHERE participant = ?1 AND video = ?2");
    update.bind_all(participant, request.video, now).run();
  }
  transaction.commit();
}

namespace {

std::map<std::string, int> stored_scores(SqliteDatabase& db, std::int64_t participant,
                                         const std::string& video) {
  SqliteStatement select(
      db, "SELECT question, score FROM ratings WHERE participant = ?1 AND video = ?2");
  select.bind_all(participant, video);
  std::map<std::string, int> scores;
  while (select.step()) scores[select.text(0)] = static_cast<int>(select.integer(1));
  return scores;
}

std::string assigned_kind(SqliteDatabase& db, std::int64_t participant, const std::string& video) {
  SqliteStatement select(db, "SELECT kind FROM assignments WHERE participant = ?1 AND video = ?2");
  if (!select.bind_all(participant, video).step())
    throw RequestError(403, "this video is not one of yours");
  return select.text(0);
}

}  // namespace

void StudyStore::rate(std::int64_t participant, const RatingRequest& request) {
  std::lock_guard lock(mutex_);
  SqliteTransaction transaction(db_);
  touch(participant);
  const std::string kind = assigned_kind(db_, participant, request.video);
  const std::map<std::string, int> stored = stored_scores(db_, participant, request.video);
  if (!stored.empty()) {
    if (stored == request.scores) return;  // the same answer again: acknowledged, not stored twice
    throw RequestError(409, "this video is already rated, with other scores");
  }
  if (step(db_, participant) != "video") throw RequestError(409, "no video is being shown now");
  const Position p = current(db_, participant);
  if (p.video != request.video) throw RequestError(409, "this is not the video being shown now");
  if (!p.ended) throw RequestError(409, "the video has not played to its end yet");
  SqliteStatement insert(db_, "INSERT INTO ratings VALUES (?1, ?2, ?3, ?4)");
  for (const auto& [question, score] : request.scores)
    insert.bind_all(participant, request.video, question, score).run();
  SqliteStatement rated(db_,
                        "UPDATE assignments SET rated = ?3 WHERE participant = ?1 AND video = ?2");
  rated.bind_all(participant, request.video, clock_()).run();
  check_quality(participant, request.video, kind, request);
  if (!current(db_, participant).any) advance_after(participant, "video");
  transaction.commit();
  emit(participant, fmt::format("rated video {} ({})", p.position + 1, kind));
}

void StudyStore::check_quality(std::int64_t participant, const std::string& video,
                               const std::string& kind, const RatingRequest& request) {
  SqliteStatement failure(db_, "INSERT INTO quality_failures VALUES (?1, ?2, ?3, ?4)");
  if (kind == "trapping") {
    for (const auto& [question, score] : request.scores) {
      if (score != design_.trapping.score)
        failure
            .bind_all(participant, "trapping", video,
                      fmt::format("{} scored {}, the video asked for {}", question, score,
                                  design_.trapping.score))
            .run();
    }
  } else if (kind == "gold") {
    SqliteStatement which(db_, "SELECT condition, utterance FROM videos WHERE id = ?1");
    which.bind_all(video).step();
    for (const GoldVideo& gold : design_.gold) {
      if (gold.stimulus.condition != which.text(0) || gold.stimulus.utterance != which.text(1))
        continue;
      for (const auto& [question, score] : request.scores) {
        if (score < gold.low || score > gold.high)
          failure
              .bind_all(participant, "gold", video,
                        fmt::format("{} scored {}, expected {} to {}", question, score, gold.low,
                                    gold.high))
              .run();
      }
    }
  }
}

void StudyStore::finish(std::int64_t participant) {
  SqliteStatement update(
      db_, "UPDATE participants SET status = 'finished', finished = ?2 WHERE id = ?1");
  update.bind_all(participant, clock_()).run();
  // Straight-lining (P.808): scores of the test videos that hardly vary, per question.
  SqliteStatement spread(db_, R"sql(
    SELECT r.question, COUNT(*), AVG(r.score * r.score) - AVG(r.score) * AVG(r.score)
    FROM ratings r JOIN assignments a ON a.participant = r.participant AND a.video = r.video
    WHERE r.participant = ?1 AND a.kind = 'test' GROUP BY r.question ORDER BY r.question)sql");
  spread.bind_all(participant);
  SqliteStatement failure(db_,
                          "INSERT INTO quality_failures VALUES (?1, 'straightlining', '', ?2)");
  while (spread.step()) {
    if (spread.integer(1) > 1 && spread.real(2) < 0.15)
      failure
          .bind_all(participant, fmt::format("{}: variance {:.3f} over {} videos, below 0.15",
                                             spread.text(0), spread.real(2), spread.integer(1)))
          .run();
  }
  emit(participant, "finished");
}

VideoFile StudyStore::video(std::int64_t participant, std::string_view id) {
  std::lock_guard lock(reader_mutex_);
  SqliteStatement select(
      reader_,
      "SELECT v.file, v.bytes FROM assignments a JOIN videos v ON v.id = a.video "
      "WHERE a.participant = ?1 AND a.video = ?2");
  if (!select.bind_all(participant, id).step()) throw RequestError(404, "no such video");
  return {select.text(0), static_cast<std::uint64_t>(select.integer(1))};
}

}  // namespace lasyn
