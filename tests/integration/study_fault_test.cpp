// The study server killed with SIGKILL in the middle of a load of participants, and started
// again: every rating it acknowledged is in the database, whole (three scores and the time it
// was rated, or nothing), the database passes SQLite's integrity check, and every participant
// resumes where they were and finishes, each video rated exactly once.
#include <gtest/gtest.h>

#include <csignal>
#include <mutex>
#include <set>
#include <thread>

#include "study/sqlite_database.hpp"
#include "study/study_schema.hpp"
#include "tests/support/command.hpp"
#include "tests/support/lasyn_program.hpp"
#include "tests/support/scratch_dir.hpp"
#include "tests/support/study_client.hpp"
#include "tests/support/study_server_process.hpp"
#include "tests/support/test_stimuli.hpp"

namespace lasyn {
namespace {

using namespace testing_support;

constexpr int kParticipants = 12, kVideos = 8, kKillAfter = 30;

TEST(StudyFaults, AKilledServerLosesNoAcknowledgedRating) {
  ScratchDir dir("study_fault");
  write_test_stimuli(dir / "stimuli", 20, 200 * 1024);
  write_file(dir / "design.json", nlohmann::json{{"videos_per_participant", kVideos}}.dump());
  run_checked(lasyn_command("study init --stimuli " + (dir / "stimuli").string() + " --out " +
                            (dir / "study").string() + " --design " +
                            (dir / "design.json").string()));
  auto server = std::make_unique<StudyServerProcess>(dir / "study", dir / "serve.log");

  std::mutex mutex;
  std::set<std::pair<std::string, std::string>> acknowledged;  // (token, video)
  std::vector<std::string> tokens(kParticipants);
  std::vector<std::thread> participants;
  for (int p = 0; p < kParticipants; ++p) {
    participants.emplace_back([&, p] {
      StudyClient client(server->port());
      if (client.start().status != 200) return;
      tokens[p] = client.token;
      ParticipantRun run;
      run.on_rating = [&](const std::string& video, double) {
        std::lock_guard lock(mutex);
        acknowledged.emplace(client.token, video);
      };
      try {
        run_participant(client, run);
      } catch (const std::exception&) {
        // The server is gone: this participant's browser would retry later.
      }
    });
  }
  for (;;) {
    {
      std::lock_guard lock(mutex);
      if (acknowledged.size() >= static_cast<std::size_t>(kKillAfter)) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const int status = server->kill(SIGKILL);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  for (std::thread& t : participants) t.join();
  ASSERT_LT(acknowledged.size(), static_cast<std::size_t>(kParticipants * kVideos))
      << "killed too late to test";

  {
    SqliteDatabase db = open_study_database(dir / "study");
    SqliteStatement check(db, "PRAGMA integrity_check");
    ASSERT_TRUE(check.step());
    EXPECT_EQ(check.text(0), "ok");
    SqliteStatement rated(
        db,
        "SELECT COUNT(*) FROM assignments a JOIN participants p ON p.id = a.participant "
        "WHERE p.token = ?1 AND a.video = ?2 AND a.rated IS NOT NULL AND "
        "(SELECT COUNT(*) FROM ratings r WHERE r.participant = a.participant AND r.video = "
        "a.video) = 3");
    for (const auto& [token, video] : acknowledged) {
      rated.bind_all(token, video);
      ASSERT_TRUE(rated.step());
      EXPECT_EQ(rated.integer(0), 1) << "an acknowledged rating is missing";
      rated.reset();
    }
    // Whole or absent: no scores without the rating's time, no time without its scores.
    EXPECT_EQ(db.single_integer("SELECT COUNT(*) FROM assignments a WHERE (a.rated IS NULL) != "
                                "((SELECT COUNT(*) FROM ratings r WHERE r.participant = "
                                "a.participant AND r.video = a.video) = 0)"),
              0);
    EXPECT_EQ(db.single_integer(
                  "SELECT COUNT(*) FROM ratings GROUP BY participant, video HAVING COUNT(*) != 3 "
                  "UNION ALL SELECT 0 LIMIT 1"),
              0);
  }

  server = std::make_unique<StudyServerProcess>(dir / "study", dir / "serve-again.log");
  for (const std::string& token : tokens) {
    if (token.empty()) continue;  // killed before its start was acknowledged
    StudyClient client(server->port());
    client.token = token;
    EXPECT_EQ(run_participant(client, ParticipantRun{})["step"], "done");
  }
  SqliteDatabase db = open_study_database(dir / "study");
  const auto started = static_cast<std::int64_t>(
      std::count_if(tokens.begin(), tokens.end(), [](const std::string& t) { return !t.empty(); }));
  EXPECT_EQ(db.single_integer("SELECT COUNT(*) FROM participants WHERE status = 'finished'"),
            started);
  EXPECT_EQ(db.single_integer("SELECT COUNT(*) FROM ratings"), started * kVideos * 3);
}

}  // namespace
}  // namespace lasyn
