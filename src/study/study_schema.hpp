#pragma once

// The tables of STUDY/study.sqlite, version kStudySchemaVersion (PRAGMA user_version); the
// README's "Perception test" section shows them. Times are seconds since 1970 (UTC) as REAL.
#include "study/sqlite_database.hpp"
#include "study/study_design.hpp"

namespace lasyn {

inline constexpr int kStudySchemaVersion = 1;

// Creates the tables in an empty database and sets its version.
void create_study_schema(SqliteDatabase& db);

// Opens STUDY/study.sqlite for reading and writing, in WAL mode with full durability, and
// checks that its schema is the one this lasyn writes: Error naming the file otherwise.
SqliteDatabase open_study_database(const std::filesystem::path& study_dir);

std::filesystem::path study_database_path(const std::filesystem::path& study_dir);

// The design `lasyn study init` stored in the database.
StudyDesign stored_study_design(SqliteDatabase& db);

}  // namespace lasyn
