#include "study/study_init.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <set>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "core/sha256.hpp"
#include "formats/stimulus_manifest.hpp"
#include "study/secure_random.hpp"
#include "study/sqlite_database.hpp"
#include "study/study_schema.hpp"
#include "study/study_store.hpp"
#include "study/trapping_video.hpp"
#include "study/video_assignment.hpp"

namespace lasyn {
namespace {

namespace fs = std::filesystem;

void check_videos(const fs::path& stimuli, const StimulusManifest& manifest) {
  const std::string manifest_file = (stimuli / "manifest.json").string();
  std::vector<std::string> problems(manifest.videos.size());
  parallel_for(manifest.videos.size(), [&](std::size_t i) {
    const StimulusRecord& video = manifest.videos[i];
    const fs::path file = stimuli / video.file;
    std::error_code error;
    const auto bytes = fs::file_size(file, error);
    if (error)
      problems[i] = "is missing";
    else if (bytes != video.bytes)
      problems[i] = fmt::format("has {} bytes, the manifest says {}", bytes, video.bytes);
    else if (sha256_file(file) != video.sha256)
      problems[i] = "differs from the manifest (SHA-256)";
  });
  for (std::size_t i = 0; i < problems.size(); ++i) {
    if (!problems[i].empty())
      throw Error(manifest_file, fmt::format("{} {}; the study would not show what the manifest "
                                             "says (rerun lasyn stimuli)",
                                             manifest.videos[i].file, problems[i]));
  }
}

std::size_t find_stimulus(const StimulusManifest& manifest, const StimulusReference& ref,
                          const char* what) {
  for (std::size_t i = 0; i < manifest.videos.size(); ++i) {
    if (manifest.videos[i].condition == ref.condition &&
        manifest.videos[i].utterance == ref.utterance)
      return i;
  }
  throw Error(fmt::format("the design's {} video {} {} is not among the stimuli", what,
                          ref.condition, ref.utterance));
}

std::string new_video_id(std::set<std::string>& ids) {
  std::string id;
  do id = secure_random_hex(8);
  while (!ids.insert(id).second);
  return id;
}

void insert_videos(SqliteDatabase& db, const fs::path& stimuli, const StimulusManifest& manifest,
                   std::set<std::string>& ids) {
  SqliteStatement insert(db,
                         "INSERT INTO videos VALUES (?1, ?2, 'stimulus', ?3, ?4, ?5, ?6, ?7, ?8)");
  for (std::size_t i = 0; i < manifest.videos.size(); ++i) {
    const StimulusRecord& v = manifest.videos[i];
    insert
        .bind_all(new_video_id(ids), static_cast<std::int64_t>(i), v.condition, v.utterance,
                  fs::absolute(stimuli / v.file).lexically_normal().string(), v.sha256,
                  static_cast<std::int64_t>(v.bytes), v.seconds)
        .run();
  }
}

// STUDY/trapping.mp4, at the stimuli's size and rate, shown last in the table.
void insert_trapping_video(SqliteDatabase& db, const StudyInitOptions& options,
                           const StimulusManifest& manifest, const std::string& id) {
  const StimulusRecord& like = manifest.videos.front();
  const fs::path file = fs::absolute(options.study / "trapping.mp4").lexically_normal();
  const double seconds =
      write_trapping_video(file, options.design, like.width, like.height, like.fps);
  SqliteStatement insert(db,
                         "INSERT INTO videos VALUES (?1, ?2, 'trapping', '', '', ?3, ?4, ?5, ?6)");
  insert
      .bind_all(id, static_cast<std::int64_t>(manifest.videos.size()), file.string(),
                sha256_file(file), static_cast<std::int64_t>(fs::file_size(file)), seconds)
      .run();
}

void write_database(const fs::path& file, const StudyInitOptions& options,
                    const StimulusManifest& manifest) {
  SqliteDatabase db(file, SqliteDatabase::Mode::create);
  create_study_schema(db);
  SqliteTransaction transaction(db);
  SqliteStatement setting(db, "INSERT INTO study VALUES (?1, ?2)");
  setting.bind_all("design", study_design_json(options.design).dump(2)).run();
  setting.bind_all("stimuli", fs::absolute(options.stimuli).lexically_normal().string()).run();
  setting.bind_all("created", fmt::format("{:.3f}", system_clock_seconds())).run();
  setting.bind_all("lasyn_version", LASYN_VERSION).run();
  std::set<std::string> ids;
  insert_videos(db, options.stimuli, manifest, ids);
  if (options.design.trapping.enabled)
    insert_trapping_video(db, options, manifest, new_video_id(ids));
  transaction.commit();
  // The server's mode; set last, so that the file is whole when it is renamed into place.
  db.execute("PRAGMA journal_mode = WAL");
}

}  // namespace

std::vector<AssignableVideo> drawable_pool(const StimulusManifest& manifest,
                                           const StudyDesign& design) {
  std::set<std::size_t> apart;
  for (const StimulusReference& t : design.training)
    apart.insert(find_stimulus(manifest, t, "training"));
  for (const GoldVideo& g : design.gold) apart.insert(find_stimulus(manifest, g.stimulus, "gold"));
  std::vector<AssignableVideo> pool;
  for (std::size_t i = 0; i < manifest.videos.size(); ++i) {
    if (!apart.count(i))
      pool.push_back({manifest.videos[i].condition, manifest.videos[i].utterance});
  }
  return pool;
}

StudyInitResult init_study(const StudyInitOptions& options) {
  const fs::path database = study_database_path(options.study);
  if (fs::exists(database))
    throw Error(database.string(),
                "already holds a study; nothing was changed (choose another --out)");
  const StimulusManifest manifest = read_stimulus_manifest(options.stimuli / "manifest.json");
  if (manifest.videos.empty())
    throw Error((options.stimuli / "manifest.json").string(), "lists no videos");
  const std::vector<AssignableVideo> pool = drawable_pool(manifest, options.design);
  Rng trial(options.design.seed);
  draw_videos(pool, options.design.videos_per_participant, options.design.assignment, trial);
  check_videos(options.stimuli, manifest);

  fs::create_directories(options.study);
  const fs::path partial = database.string() + ".partial";
  fs::remove(partial);
  try {
    write_database(partial, options, manifest);
  } catch (...) {
    fs::remove(partial);
    fs::remove(options.study / "trapping.mp4");
    throw;
  }
  fs::rename(partial, database);

  StudyInitResult result{database, manifest.videos.size()};
  std::set<std::string> laughs, conditions;
  for (const StimulusRecord& v : manifest.videos) {
    laughs.insert(v.utterance);
    conditions.insert(v.condition);
  }
  result.laughs = laughs.size();
  result.conditions = conditions.size();
  return result;
}

std::string format_study_init_summary(const StudyInitResult& result) {
  return fmt::format("study: {} videos ({} laughs x {} conditions) in {}\n", result.videos,
                     result.laughs, result.conditions, result.database.string());
}

}  // namespace lasyn
