#include "study/study_schema.hpp"

#include <fmt/format.h>

#include "core/error.hpp"

namespace lasyn {
namespace {

// Every CHECK states what the server guarantees, so that a row that breaks it cannot be
// written even by a faulty version of the server.
constexpr const char* kSchema = R"sql(
CREATE TABLE study (
  key   TEXT PRIMARY KEY,  -- design (JSON), stimuli (directory), created, lasyn_version
  value TEXT NOT NULL
) WITHOUT ROWID;

CREATE TABLE videos (
  id        TEXT PRIMARY KEY,  -- opaque: 16 hex digits from the OS's random source
  ordinal   INTEGER NOT NULL UNIQUE,  -- its place in the manifest; the trapping video last
  role      TEXT NOT NULL CHECK (role IN ('stimulus', 'trapping')),
  condition TEXT NOT NULL,     -- C1..C4; '' for the trapping video
  utterance TEXT NOT NULL,
  file      TEXT NOT NULL,     -- absolute path
  sha256    TEXT NOT NULL,
  bytes     INTEGER NOT NULL,
  seconds   REAL NOT NULL
) WITHOUT ROWID;

CREATE TABLE participants (
  id            INTEGER PRIMARY KEY,
  token         TEXT NOT NULL UNIQUE,  -- 128 bits from the OS's random source, as hex
  status        TEXT NOT NULL CHECK (status IN ('active', 'finished', 'abandoned')),
  step          TEXT NOT NULL CHECK (step IN ('pre_questionnaire', 'instructions', 'video',
                                              'post_questionnaire', 'done')),
  started       REAL NOT NULL,
  last_seen     REAL NOT NULL,
  finished      REAL,
  prolific_pid  TEXT NOT NULL,
  study_id      TEXT NOT NULL,
  session_id    TEXT NOT NULL,
  user_agent    TEXT NOT NULL,
  screen_width  INTEGER NOT NULL,
  screen_height INTEGER NOT NULL,
  pre_answers   TEXT,  -- JSON object, field id -> answer
  post_answers  TEXT
);

CREATE TABLE assignments (
  participant INTEGER NOT NULL REFERENCES participants (id),
  position    INTEGER NOT NULL,  -- order of showing, from 0; training videos first
  video       TEXT NOT NULL REFERENCES videos (id),
  kind        TEXT NOT NULL CHECK (kind IN ('training', 'test', 'gold', 'trapping')),
  plays       INTEGER NOT NULL DEFAULT 0,
  ended       INTEGER NOT NULL DEFAULT 0 CHECK (ended IN (0, 1)),
  shown       REAL,  -- first play
  ended_at    REAL,  -- first end
  rated       REAL,
  PRIMARY KEY (participant, position),
  UNIQUE (participant, video),
  CHECK (rated IS NULL OR ended = 1)
) WITHOUT ROWID;

CREATE TABLE ratings (
  participant INTEGER NOT NULL,
  video       TEXT NOT NULL,
  question    TEXT NOT NULL,
  score       INTEGER NOT NULL,
  PRIMARY KEY (participant, video, question),
  FOREIGN KEY (participant, video) REFERENCES assignments (participant, video)
) WITHOUT ROWID;

CREATE TABLE quality_failures (
  participant INTEGER NOT NULL REFERENCES participants (id),
  check_name  TEXT NOT NULL CHECK (check_name IN ('trapping', 'gold', 'straightlining')),
  video       TEXT NOT NULL,  -- '' for a check over all of a participant's ratings
  detail      TEXT NOT NULL
);
)sql";

void check_version(SqliteDatabase& db) {
  const std::int64_t version = db.single_integer("PRAGMA user_version");
  if (version != kStudySchemaVersion)
    throw Error(db.file(), fmt::format("the study database has schema version {}, this lasyn "
                                       "reads version {}",
                                       version, kStudySchemaVersion));
}

}  // namespace

std::filesystem::path study_database_path(const std::filesystem::path& study_dir) {
  return study_dir / "study.sqlite";
}

void create_study_schema(SqliteDatabase& db) {
  db.execute("PRAGMA journal_mode = WAL");
  SqliteTransaction transaction(db);
  db.execute(kSchema);
  db.execute(fmt::format("PRAGMA user_version = {}", kStudySchemaVersion));
  transaction.commit();
}

StudyDesign stored_study_design(SqliteDatabase& db) {
  SqliteStatement select(db, "SELECT value FROM study WHERE key = 'design'");
  if (!select.step()) throw Error(db.file(), "holds no design");
  return parse_study_design(select.text(0), db.file() + " (its design)");
}

SqliteDatabase open_study_database(const std::filesystem::path& study_dir) {
  const std::filesystem::path file = study_database_path(study_dir);
  if (!std::filesystem::exists(file))
    throw Error(file.string(), "no study here (lasyn study init makes one)");
  SqliteDatabase db(file, SqliteDatabase::Mode::open_existing);
  // A commit is on the disk before the server acknowledges it.
  db.execute("PRAGMA journal_mode = WAL; PRAGMA synchronous = FULL; PRAGMA foreign_keys = ON");
  check_version(db);
  return db;
}

}  // namespace lasyn
