#pragma once

// A running study: what `lasyn study serve` does with each participant's request, on
// STUDY/study.sqlite. Every change is one BEGIN IMMEDIATE transaction, committed before the
// call returns, so that whatever the server acknowledges is on the disk. Changes go through one
// connection behind a mutex (SQLite writes one transaction at a time anyway); reads (whose
// token, which page, which video file) go through a second one, which WAL mode lets see the
// last commit without waiting for a writer's sync to the disk.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "study/sqlite_database.hpp"
#include "study/study_design.hpp"
#include "study/study_requests.hpp"

namespace lasyn {

// Seconds since 1970, UTC; tests pass their own to move time on.
using StudyClock = std::function<double()>;
double system_clock_seconds();

struct VideoFile {
  std::filesystem::path path;
  std::uint64_t bytes = 0;
};

// What a participant did, for the server's log.
struct ParticipantEvent {
  std::int64_t participant = 0;
  std::string what;  // "started (27 videos)", "rated 3 of 27", ...
};

class StudyStore {
 public:
  explicit StudyStore(const std::filesystem::path& study_dir,
                      StudyClock clock = system_clock_seconds);

  const StudyDesign& design() const { return design_; }

  // The participant a token belongs to; RequestError 401 when none does.
  std::int64_t participant(std::string_view token);
  // A new participant (their videos drawn at once), or, when `token` is already a
  // participant's, that one. Returns the token.
  std::string start(const StartRequest& request, std::string_view token,
                    const std::string& user_agent);
  // The page to show: src/study/README.md describes the object.
  nlohmann::json state(std::int64_t participant);
  void answer(std::int64_t participant, const QuestionnaireRequest& request);
  void finish_instructions(std::int64_t participant);
  void record_event(std::int64_t participant, const VideoEventRequest& request);
  void rate(std::int64_t participant, const RatingRequest& request);
  // One of the participant's videos; RequestError 404 for any other id.
  VideoFile video(std::int64_t participant, std::string_view id);

  // Called after each committed change (the server logs them).
  void on_event(std::function<void(const ParticipantEvent&)> listener) {
    listener_ = std::move(listener);
  }

 private:
  void touch(std::int64_t participant);
  void release_abandoned();
  std::int64_t insert_participant(const StartRequest& request, const std::string& token,
                                  const std::string& user_agent);
  void assign_videos(std::int64_t participant);
  void check_quality(std::int64_t participant, const std::string& video, const std::string& kind,
                     const RatingRequest& request);
  void advance_after(std::int64_t participant, const std::string& finished_step);
  void finish(std::int64_t participant);
  void emit(std::int64_t participant, std::string what);

  SqliteDatabase db_, reader_;
  StudyDesign design_;
  StudyClock clock_;
  std::mutex mutex_, reader_mutex_;
  std::function<void(const ParticipantEvent&)> listener_;
};

}  // namespace lasyn
