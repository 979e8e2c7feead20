#include "study/study_status.hpp"

#include <fmt/format.h>

#include "study/sqlite_database.hpp"
#include "study/study_schema.hpp"

namespace lasyn {
namespace {

std::string participant_line(SqliteDatabase& db, const StudyDesign& design, double now) {
  SqliteStatement count(db, R"sql(
    SELECT COUNT(*), SUM(status = 'finished'),
           SUM(status = 'abandoned' OR (status = 'active' AND last_seen < ?1))
    FROM participants)sql");
  count.bind_all(now - 60 * design.assignment.abandon_after_minutes).step();
  const std::int64_t started = count.integer(0), finished = count.integer(1),
                     abandoned = count.integer(2);
  return fmt::format("participants: {} started, {} finished, {} active, {} abandoned\n", started,
                     finished, started - finished - abandoned, abandoned);
}

std::string condition_line(SqliteDatabase& db) {
  SqliteStatement select(db, R"sql(
    SELECT v.condition, COUNT(a.rated) FROM videos v
    LEFT JOIN assignments a ON a.video = v.id AND a.kind != 'training'
    WHERE v.role = 'stimulus' GROUP BY v.condition ORDER BY v.condition)sql");
  std::string line = "rated videos per condition:";
  while (select.step()) line += fmt::format(" {} {}", select.text(0), select.integer(1));
  return line + "\n";
}

// The extremes of how often each stimulus has been rated (training and gold uses apart).
std::string spread_line(SqliteDatabase& db) {
  SqliteStatement select(db, R"sql(
    WITH counts AS (
      SELECT v.condition, v.utterance,
             (SELECT COUNT(a.rated) FROM assignments a WHERE a.video = v.id AND a.kind = 'test') AS n
      FROM videos v WHERE v.role = 'stimulus')
    SELECT MIN(n), MAX(n), AVG(n),
      (SELECT COUNT(*) FROM counts WHERE n = (SELECT MIN(n) FROM counts)),
      (SELECT condition || ' ' || utterance FROM counts ORDER BY n DESC, condition, utterance LIMIT 1),
      (SELECT condition || ' ' || utterance FROM counts ORDER BY n, condition, utterance LIMIT 1)
    FROM counts)sql");
  select.step();
  return fmt::format(
      "ratings per video: least {} ({} videos, e.g. {}), most {} ({}), mean {:.2f}\n",
      select.integer(0), select.integer(3), select.text(5), select.integer(1), select.text(4),
      select.real(2));
}

std::string quality_line(SqliteDatabase& db) {
  SqliteStatement select(db,
                         "SELECT check_name, COUNT(DISTINCT participant) FROM quality_failures "
                         "GROUP BY check_name ORDER BY check_name");
  std::string checks;
  while (select.step())
    checks += fmt::format("{}{} {}", checks.empty() ? "" : ", ", select.text(0), select.integer(1));
  return "participants failing quality checks: " + (checks.empty() ? "none" : checks) + "\n";
}

}  // namespace

std::string study_status(const std::filesystem::path& study_dir, double now) {
  SqliteDatabase db = open_study_database(study_dir);
  const StudyDesign design = stored_study_design(db);
  const std::int64_t videos =
      db.single_integer("SELECT COUNT(*) FROM videos WHERE role = 'stimulus'");
  return fmt::format("study {}: {} videos, {} per participant ({} assignment)\n",
                     study_dir.string(), videos, design.videos_per_participant,
                     to_string(design.assignment.rule)) +
         participant_line(db, design, now) + condition_line(db) + spread_line(db) +
         quality_line(db);
}

}  // namespace lasyn
