#include "study/study_export.hpp"

#include <fmt/format.h>

#include <cmath>
#include <ctime>
#include <nlohmann/json.hpp>

#include "core/csv_field.hpp"
#include "core/files.hpp"
#include "study/sqlite_database.hpp"
#include "study/study_design.hpp"
#include "study/study_schema.hpp"

namespace lasyn {

std::string iso_time(double seconds) {
  const auto whole = static_cast<std::time_t>(std::floor(seconds));
  const int millis =
      std::min(999, static_cast<int>(std::lround((seconds - std::floor(seconds)) * 1000)));
  std::tm utc{};
  gmtime_r(&whole, &utc);
  return fmt::format("{:04}-{:02}-{:02}T{:02}:{:02}:{:02}.{:03}Z", utc.tm_year + 1900,
                     utc.tm_mon + 1, utc.tm_mday, utc.tm_hour, utc.tm_min, utc.tm_sec, millis);
}

namespace {

std::string time_or_empty(const SqliteStatement& row, int column) {
  return row.is_null(column) ? std::string() : iso_time(row.real(column));
}

std::string seconds_between(const SqliteStatement& row, int from, int to) {
  if (row.is_null(from) || row.is_null(to)) return {};
  return fmt::format("{:.3f}", row.real(to) - row.real(from));
}

// One row per score: the long format of P.808's votes and of R's lme4.
std::size_t write_ratings(SqliteDatabase& db, const std::filesystem::path& file, bool training) {
  SqliteStatement select(db, fmt::format(R"sql(
    SELECT r.participant, r.video, v.condition, v.utterance, a.kind, r.question, r.score,
           a.shown, a.ended_at, a.rated, a.plays, a.ended, a.position
    FROM ratings r JOIN assignments a ON a.participant = r.participant AND a.video = r.video
    JOIN videos v ON v.id = r.video
    WHERE a.kind {} 'training' ORDER BY r.participant, a.position, r.question)sql",
                                         training ? "=" : "!="));
  std::string csv =
      csv_line({"participant", "video", "condition", "utterance", "kind", "question", "score",
                "shown", "rated", "seconds_to_rate", "plays", "ended", "position"});
  std::size_t rows = 0;
  while (select.step()) {
    csv +=
        csv_line({select.text(0), select.text(1), select.text(2), select.text(3), select.text(4),
                  select.text(5), select.text(6), time_or_empty(select, 7),
                  time_or_empty(select, 9), seconds_between(select, 8, 9), select.text(10),
                  select.integer(11) ? "true" : "false", std::to_string(select.integer(12) + 1)});
    ++rows;
  }
  write_file(file, csv);
  return rows;
}

std::string answer_text(const nlohmann::json& answers, const std::string& id) {
  if (!answers.is_object() || !answers.contains(id)) return {};
  const nlohmann::json& value = answers[id];
  return value.is_string() ? value.get<std::string>() : value.dump();
}

// Questionnaire answers that are not free text, one column each (pre_age, post_eyes, ...).
std::vector<const QuestionnaireField*> answer_columns(
    const std::vector<QuestionnaireField>& fields) {
  std::vector<const QuestionnaireField*> columns;
  for (const QuestionnaireField& f : fields) {
    if (f.type != QuestionnaireField::Type::text) columns.push_back(&f);
  }
  return columns;
}

nlohmann::json answers_of(const SqliteStatement& row, int column) {
  return row.is_null(column) ? nlohmann::json() : nlohmann::json::parse(row.text(column));
}

struct ParticipantFiles {
  std::size_t participants = 0, comments = 0;
};

ParticipantFiles write_participants(SqliteDatabase& db, const StudyDesign& design,
                                    const std::filesystem::path& dir) {
  const auto pre = answer_columns(design.pre_questionnaire),
             post = answer_columns(design.post_questionnaire);
  std::vector<std::string> header = {
      "participant",   "status",   "started",    "finished",        "last_seen",
      "prolific_pid",  "study_id", "session_id", "user_agent",      "screen_width",
      "screen_height", "videos",   "rated",      "quality_failures"};
  for (const auto* f : pre) header.push_back("pre_" + f->id);
  for (const auto* f : post) header.push_back("post_" + f->id);
  std::string csv = csv_line(header),
              comments = csv_line({"participant", "questionnaire", "field", "text"});
  SqliteStatement select(db, R"sql(
    SELECT p.id, p.status, p.started, p.finished, p.last_seen, p.prolific_pid, p.study_id,
           p.session_id, p.user_agent, p.screen_width, p.screen_height,
           (SELECT COUNT(*) FROM assignments a WHERE a.participant = p.id AND a.kind != 'training'),
           (SELECT COUNT(*) FROM assignments a WHERE a.participant = p.id AND a.kind != 'training'
              AND a.rated IS NOT NULL),
           (SELECT COALESCE(GROUP_CONCAT(DISTINCT q.check_name), '') FROM quality_failures q
              WHERE q.participant = p.id),
           p.pre_answers, p.post_answers
    FROM participants p ORDER BY p.id)sql");
  ParticipantFiles counts;
  while (select.step()) {
    std::vector<std::string> row = {select.text(0), select.text(1), time_or_empty(select, 2),
                                    time_or_empty(select, 3), time_or_empty(select, 4)};
    for (int c = 5; c <= 13; ++c) row.push_back(select.text(c));
    const nlohmann::json pre_answers = answers_of(select, 14),
                         post_answers = answers_of(select, 15);
    for (const auto* f : pre) row.push_back(answer_text(pre_answers, f->id));
    for (const auto* f : post) row.push_back(answer_text(post_answers, f->id));
    csv += csv_line(row);
    ++counts.participants;
    for (const auto& [which, answers, fields] :
         {std::tuple("pre", &pre_answers, &design.pre_questionnaire),
          std::tuple("post", &post_answers, &design.post_questionnaire)}) {
      for (const QuestionnaireField& f : *fields) {
        const std::string text = answer_text(*answers, f.id);
        if (f.type != QuestionnaireField::Type::text || text.empty()) continue;
        comments += csv_line({select.text(0), which, f.id, text});
        ++counts.comments;
      }
    }
  }
  write_file(dir / "participants.csv", csv);
  write_file(dir / "comments.csv", comments);
  return counts;
}

std::size_t write_quality(SqliteDatabase& db, const std::filesystem::path& file) {
  SqliteStatement select(db,
                         "SELECT participant, check_name, video, detail FROM quality_failures "
                         "ORDER BY participant, rowid");
  std::string csv = csv_line({"participant", "check", "video", "detail"});
  std::size_t rows = 0;
  for (; select.step(); ++rows)
    csv += csv_line({select.text(0), select.text(1), select.text(2), select.text(3)});
  write_file(file, csv);
  return rows;
}

}  // namespace

StudyExportResult export_study(const std::filesystem::path& study_dir,
                               const std::filesystem::path& out) {
  SqliteDatabase db = open_study_database(study_dir);
  const StudyDesign design = stored_study_design(db);
  // One read transaction: every file shows the same moment of a study still running.
  db.execute("BEGIN");
  StudyExportResult result{out};
  result.ratings = write_ratings(db, out / "ratings.csv", false);
  result.training_ratings = write_ratings(db, out / "training-ratings.csv", true);
  const ParticipantFiles participants = write_participants(db, design, out);
  result.participants = participants.participants;
  result.comments = participants.comments;
  result.quality_failures = write_quality(db, out / "quality.csv");
  db.execute("COMMIT");
  return result;
}

std::string format_study_export_summary(const StudyExportResult& r) {
  return fmt::format(
      "exported {} participants, {} ratings ({} of training videos), {} comments, "
      "{} quality-control failures to {}\n",
      r.participants, r.ratings, r.training_ratings, r.comments, r.quality_failures,
      r.dir.string());
}

}  // namespace lasyn
