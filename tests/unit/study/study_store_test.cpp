#include "study/study_store.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>

#include "core/error.hpp"
#include "core/files.hpp"
#include "study/sqlite_database.hpp"
#include "study/study_export.hpp"
#include "study/study_init.hpp"
#include "study/study_schema.hpp"
#include "study/study_status.hpp"
#include "study/video_assignment.hpp"
#include "tests/support/scratch_dir.hpp"
#include "tests/support/test_stimuli.hpp"

namespace lasyn {
namespace {

using testing::HasSubstr;
using testing_support::ScratchDir;

const char* kPre =
    R"({"which": "pre", "answers": {"age": 30, "gender": "female", "audio_expert": "no",
  "image_expert": "yes", "laughter_research": "no", "listening": "headphones"}})";
const char* kPost = R"({"which": "post", "answers": {"head_motion": "never", "eyes": "often",
  "synchrony": "never", "sound": "sometimes", "comment": "Trop \"bizarre\", <i>non</i>?\nOui."}})";

class StudyStoreTest : public testing::Test {
 protected:
  // 9 laughs x 4 conditions; `design` as each test sets it up.
  void make_study() {
    testing_support::write_test_stimuli(dir_ / "stimuli", 9);
    init_study({dir_ / "stimuli", dir_ / "study", design_});
    store_ = std::make_unique<StudyStore>(dir_ / "study", [this] { return now_; });
  }

  std::int64_t start(const std::string& token = "") {
    return store_->participant(store_->start(StartRequest{}, token, "test agent"));
  }

  std::string current_video(std::int64_t p) { return store_->state(p)["video"]["id"]; }

  void watch(std::int64_t p, const std::string& video) {
    store_->record_event(p, {video, false});
    store_->record_event(p, {video, true});
  }

  RatingRequest scores(const std::string& video, int q1, int q2, int q3) {
    return {video, {{"Q1", q1}, {"Q2", q2}, {"Q3", q3}}};
  }

  // Watches and rates every video, `score` on every question.
  void rate_all(std::int64_t p, int score) {
    while (store_->state(p)["step"] == "video") {
      const std::string video = current_video(p);
      watch(p, video);
      store_->rate(p, scores(video, score, score, score));
    }
  }

  std::set<std::string> videos_of(std::int64_t p) {
    SqliteDatabase db = open_study_database(dir_ / "study");
    SqliteStatement select(db, "SELECT video FROM assignments WHERE participant = ?1");
    select.bind_all(p);
    std::set<std::string> videos;
    while (select.step()) videos.insert(select.text(0));
    return videos;
  }

  std::int64_t count(const std::string& sql) {
    return open_study_database(dir_ / "study").single_integer(sql);
  }

  ScratchDir dir_{"study_store"};
  StudyDesign design_ = default_study_design();
  double now_ = 1.8e9;
  std::unique_ptr<StudyStore> store_;
};

template <typename Call>
std::pair<int, std::string> refusal(Call call) {
  try {
    call();
  } catch (const RequestError& e) {
    return {e.status(), e.what()};
  }
  return {200, "(accepted)"};
}

TEST_F(StudyStoreTest, AParticipantGoesFromConsentToTheCompletionCode) {
  design_.videos_per_participant = 5;
  design_.training = {{"C1", "laugh_009"}};
  design_.completion_code = "CODE-1";
  make_study();
  const std::int64_t p = start();
  EXPECT_EQ(store_->state(p)["step"], "pre_questionnaire");
  store_->answer(p, parse_questionnaire_request(kPre, design_));
  EXPECT_EQ(store_->state(p)["step"], "instructions");
  store_->finish_instructions(p);
  nlohmann::json state = store_->state(p);
  EXPECT_EQ(state["step"], "video");
  EXPECT_EQ(state["practice"], true);
  EXPECT_EQ(state["position"], 1);
  EXPECT_EQ(state["total"], 1);
  EXPECT_EQ(state["video"]["ended"], false);
  rate_all(p, 2);
  state = store_->state(p);
  EXPECT_EQ(state["step"], "post_questionnaire");
  store_->answer(p, parse_questionnaire_request(kPost, design_));
  state = store_->state(p);
  EXPECT_EQ(state["step"], "done");
  EXPECT_EQ(state["completion"]["code"], "CODE-1");
  EXPECT_EQ(count("SELECT COUNT(*) FROM ratings"), 6 * 3);
  EXPECT_EQ(
      count("SELECT COUNT(*) FROM participants WHERE status = 'finished' AND finished IS NOT NULL"),
      1);
  // Every score the same on every video: straight-lining, one failure per question.
  EXPECT_EQ(count("SELECT COUNT(*) FROM quality_failures WHERE check_name = 'straightlining'"), 3);
}

TEST_F(StudyStoreTest, ShowsTheVideosInOrderWithTheNextOneToFetch) {
  design_.videos_per_participant = 3;
  make_study();
  const std::int64_t p = start();
  store_->answer(p, parse_questionnaire_request(kPre, design_));
  store_->finish_instructions(p);
  std::vector<std::string> shown;
  for (int k = 1; k <= 3; ++k) {
    const nlohmann::json state = store_->state(p);
    EXPECT_EQ(state["position"], k);
    EXPECT_EQ(state["total"], 3);
    EXPECT_EQ(state["practice"], false);
    EXPECT_EQ(state["next"].is_object(), k < 3);
    if (!shown.empty()) {
      EXPECT_NE(state["video"]["id"], shown.back());
    }
    shown.push_back(state["video"]["id"]);
    watch(p, shown.back());
    EXPECT_EQ(store_->state(p)["video"]["ended"], true);
    store_->rate(p, scores(shown.back(), 1, 2, 3));
  }
  EXPECT_EQ(std::set<std::string>(shown.begin(), shown.end()), videos_of(p));
}

TEST_F(StudyStoreTest, RatingsAreAcceptedOnlyForTheVideoShownAfterItsEndAndOnce) {
  design_.videos_per_participant = 3;
  make_study();
  const std::int64_t p = start(), other = start();
  store_->answer(p, parse_questionnaire_request(kPre, design_));
  store_->finish_instructions(p);
  const std::string video = current_video(p);
  const std::string next = store_->state(p)["next"]["id"];
  EXPECT_EQ(refusal([&] { store_->rate(p, scores(video, 1, 1, 1)); }),
            std::pair(409, std::string("the video has not played to its end yet")));
  EXPECT_EQ(refusal([&] {
              store_->record_event(p, {video, true});
            }).second,
            "the video ended before it was played");
  EXPECT_EQ(refusal([&] {
              store_->record_event(p, {next, false});
            }).second,
            "this is not the video being shown now");
  watch(p, video);
  EXPECT_EQ(refusal([&] { store_->rate(p, scores(next, 1, 1, 1)); }).second,
            "this is not the video being shown now");
  const std::set<std::string> theirs = videos_of(other);
  std::string unassigned;
  for (const std::string& v : theirs) {
    if (!videos_of(p).count(v)) unassigned = v;
  }
  ASSERT_FALSE(unassigned.empty());
  EXPECT_EQ(refusal([&] { store_->rate(p, scores(unassigned, 1, 1, 1)); }),
            std::pair(403, std::string("this video is not one of yours")));
  EXPECT_EQ(count("SELECT COUNT(*) FROM ratings"), 0);

  store_->rate(p, scores(video, 1, 2, 3));
  store_->rate(p, scores(video, 1, 2, 3));  // a retry: acknowledged
  EXPECT_EQ(refusal([&] { store_->rate(p, scores(video, 1, 2, 4)); }).second,
            "this video is already rated, with other scores");
  EXPECT_EQ(count("SELECT COUNT(*) FROM ratings"), 3);
  EXPECT_EQ(count("SELECT SUM(score) FROM ratings"), 6);
  EXPECT_EQ(current_video(p), next);
}

TEST_F(StudyStoreTest, StepsComeInOrderAndRetriesOfAnAnswerAreAcknowledged) {
  make_study();
  const std::int64_t p = start();
  EXPECT_EQ(refusal([&] { store_->finish_instructions(p); }).second,
            "the questionnaire comes first");
  EXPECT_EQ(refusal([&] { store_->answer(p, parse_questionnaire_request(kPost, design_)); }).first,
            409);
  store_->answer(p, parse_questionnaire_request(kPre, design_));
  store_->answer(p, parse_questionnaire_request(kPre, design_));  // its acknowledgement was lost
  EXPECT_EQ(refusal([&] {
              store_->answer(p, parse_questionnaire_request(
                                    R"({"which": "pre", "answers": {"age": 31, "gender": "female",
                "audio_expert": "no", "image_expert": "yes", "laughter_research": "no", "listening": "headphones"}})",
                                    design_));
            }).first,
            409);
  store_->finish_instructions(p);
  store_->finish_instructions(p);
  EXPECT_EQ(store_->state(p)["step"], "video");
}

TEST_F(StudyStoreTest, AReturningParticipantContinuesAndAFinishedOneCannotStartAgain) {
  design_.videos_per_participant = 2;
  make_study();
  const std::string token = store_->start(StartRequest{}, "", "agent");
  const std::int64_t p = store_->participant(token);
  store_->answer(p, parse_questionnaire_request(kPre, design_));
  store_->finish_instructions(p);
  const std::string video = current_video(p);
  watch(p, video);
  // The server restarts: a new store on the same database.
  store_ = std::make_unique<StudyStore>(dir_ / "study", [this] { return now_; });
  EXPECT_EQ(store_->start(StartRequest{}, token, "agent"), token);
  EXPECT_EQ(current_video(p), video);
  EXPECT_EQ(store_->state(p)["video"]["ended"], true);
  rate_all(p, 1);
  store_->answer(p, parse_questionnaire_request(kPost, design_));
  EXPECT_EQ(store_->start(StartRequest{}, token, "agent"), token);
  EXPECT_EQ(store_->state(p)["step"], "done");
  EXPECT_EQ(count("SELECT COUNT(*) FROM participants"), 1);
  EXPECT_EQ(refusal([&] { store_->participant("00000000000000000000000000000000"); }).first, 401);
  EXPECT_EQ(refusal([&] { store_->participant("../etc"); }).first, 401);
}

TEST_F(StudyStoreTest, ParticipantsHoldTheirVideosUntilTheyAbandon) {
  design_.videos_per_participant = 18;  // half of the 36 videos
  make_study();
  const std::int64_t a = start(), b = start();
  std::set<std::string> both = videos_of(a);
  const std::set<std::string> of_b = videos_of(b);
  both.insert(of_b.begin(), of_b.end());
  EXPECT_EQ(both.size(), 36u) << "b's videos are the ones a does not hold";
  now_ += 61 * 60;   // both gone for longer than the hour of the design
  store_->state(b);  // reading does not count as coming back
  const std::int64_t c = start();
  EXPECT_EQ(count("SELECT COUNT(*) FROM participants WHERE status = 'abandoned'"), 2);
  // c's draw counted no one: it is the draw of participant 3 from an empty study.
  std::vector<AssignableVideo> pool;
  std::vector<std::string> ids;
  {
    SqliteDatabase db = open_study_database(dir_ / "study");
    SqliteStatement select(db, "SELECT id, condition, utterance FROM videos ORDER BY ordinal");
    while (select.step()) {
      ids.push_back(select.text(0));
      pool.push_back({select.text(1), select.text(2)});
    }
  }
  Rng rng = Rng(design_.seed).fork(static_cast<std::uint64_t>(c));
  std::set<std::string> fresh;
  for (const std::size_t i : draw_videos(pool, 18, design_.assignment, rng)) fresh.insert(ids[i]);
  EXPECT_EQ(videos_of(c), fresh);
  store_->answer(a, parse_questionnaire_request(kPre, design_));  // a comes back
  EXPECT_EQ(count("SELECT COUNT(*) FROM participants WHERE status = 'active'"), 2);
}

TEST_F(StudyStoreTest, GoldAndTrappingFailuresAreRecorded) {
  design_.videos_per_participant = 2;
  design_.gold = {{{"C1", "laugh_001"}, 3, 4}};
  design_.trapping = {true, 1};
  make_study();
  const std::int64_t p = start();
  store_->answer(p, parse_questionnaire_request(kPre, design_));
  store_->finish_instructions(p);
  EXPECT_EQ(store_->state(p)["total"], 4);
  int score = 0;
  while (store_->state(p)["step"] == "video") {
    const std::string video = current_video(p);
    watch(p, video);
    ++score;
    store_->rate(p, scores(video, score % 5, score % 5, 1));
  }
  SqliteDatabase db = open_study_database(dir_ / "study");
  SqliteStatement gold(db, "SELECT a.position FROM assignments a WHERE a.kind = 'gold'");
  ASSERT_TRUE(gold.step());
  EXPECT_GT(gold.integer(0), 0) << "never the first video";
  const int gold_score = static_cast<int>(gold.integer(0)) + 1;
  // Q3 (1) is always outside 3..4; Q1 and Q2 are when the gold video's score was.
  EXPECT_EQ(count("SELECT COUNT(*) FROM quality_failures WHERE check_name = 'gold'"),
            gold_score >= 3 ? 1 : 3);
  SqliteStatement trap(db, "SELECT a.position FROM assignments a WHERE a.kind = 'trapping'");
  ASSERT_TRUE(trap.step());
  EXPECT_GT(trap.integer(0), 0);
  // The trapping video asked for 1: Q3 gave it, Q1 and Q2 did unless their score was 1.
  const int trap_score = (static_cast<int>(trap.integer(0)) + 1) % 5;
  EXPECT_EQ(count("SELECT COUNT(*) FROM quality_failures WHERE check_name = 'trapping'"),
            trap_score == 1 ? 0 : 2);
}

TEST_F(StudyStoreTest, InitRefusesVideosThatAreNotWhatTheManifestSays) {
  testing_support::write_test_stimuli(dir_ / "stimuli", 9);
  write_file(dir_ / "stimuli/C2/laugh_003.mp4", "not a video: C2 laugh_00X");
  try {
    init_study({dir_ / "stimuli", dir_ / "study", design_});
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("manifest.json: C2/laugh_003.mp4 differs from the manifest (SHA-256)"));
  }
  std::filesystem::remove(dir_ / "stimuli/C2/laugh_003.mp4");
  try {
    init_study({dir_ / "stimuli", dir_ / "study", design_});
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("C2/laugh_003.mp4 is missing"));
  }
  EXPECT_FALSE(std::filesystem::exists(dir_ / "study/study.sqlite"));
}

TEST_F(StudyStoreTest, InitNeverReplacesAStudy) {
  make_study();
  const std::int64_t p = start();
  (void)p;
  try {
    init_study({dir_ / "stimuli", dir_ / "study", design_});
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("study.sqlite: already holds a study; nothing was changed"));
  }
  EXPECT_EQ(count("SELECT COUNT(*) FROM participants"), 1);
}

TEST_F(StudyStoreTest, InitChecksTheDesignAgainstTheStimuli) {
  testing_support::write_test_stimuli(dir_ / "stimuli", 9);
  design_.training = {{"C5", "laugh_001"}};
  EXPECT_THROW(init_study({dir_ / "stimuli", dir_ / "study", design_}), Error);
  design_.training.clear();
  design_.videos_per_participant = 10;
  design_.assignment.one_condition_per_laugh = true;
  EXPECT_THROW(init_study({dir_ / "stimuli", dir_ / "study", design_}), Error);
}

TEST_F(StudyStoreTest, TheDatabaseHasItsSchemaVersionAndWal) {
  make_study();
  SqliteDatabase db = open_study_database(dir_ / "study");
  EXPECT_EQ(db.single_integer("PRAGMA user_version"), kStudySchemaVersion);
  {
    SqliteStatement mode(db, "PRAGMA journal_mode");
    mode.step();
    EXPECT_EQ(mode.text(0), "wal");
  }
  db.execute("PRAGMA user_version = 99");
  EXPECT_THROW(open_study_database(dir_ / "study"), Error);
}

TEST_F(StudyStoreTest, ExportWritesLongRatingsAndTheAnswersAsGiven) {
  design_.videos_per_participant = 2;
  design_.training = {{"C1", "laugh_009"}};
  make_study();
  const std::int64_t p = start(), q = start();
  for (const std::int64_t who : {p, q}) {
    store_->answer(who, parse_questionnaire_request(kPre, design_));
    store_->finish_instructions(who);
  }
  rate_all(p, 3);
  store_->answer(p, parse_questionnaire_request(kPost, design_));
  const StudyExportResult r = export_study(dir_ / "study", dir_ / "export");
  EXPECT_EQ(r.participants, 2u);
  EXPECT_EQ(r.ratings, 2u * 3);
  EXPECT_EQ(r.training_ratings, 3u);
  EXPECT_EQ(r.comments, 1u);
  const std::string ratings = read_file(dir_ / "export/ratings.csv");
  EXPECT_THAT(ratings, testing::StartsWith(
                           "participant,video,condition,utterance,kind,question,score,shown,rated,"
                           "seconds_to_rate,plays,ended,position\n"));
  EXPECT_THAT(
      ratings,
      HasSubstr(",test,Q1,3,2027-01-15T08:00:00.000Z,2027-01-15T08:00:00.000Z,0.000,1,true,2\n"));
  EXPECT_THAT(read_file(dir_ / "export/comments.csv"),
              HasSubstr("1,post,comment,\"Trop \"\"bizarre\"\", <i>non</i>?\nOui.\"\n"));
  const std::string participants = read_file(dir_ / "export/participants.csv");
  EXPECT_THAT(participants, HasSubstr(",pre_age,pre_gender,"));
  EXPECT_THAT(participants, HasSubstr("1,finished,"));
  EXPECT_THAT(participants, HasSubstr("2,active,"));
  EXPECT_THAT(participants, HasSubstr("test agent"));
  EXPECT_THAT(participants,
              HasSubstr(",30,female,no,yes,no,headphones,never,often,never,sometimes"));
  EXPECT_THAT(participants, testing::Not(HasSubstr("Trop")));
}

TEST_F(StudyStoreTest, StatusCountsParticipantsAndRatings) {
  design_.videos_per_participant = 4;
  make_study();
  const std::int64_t p = start();
  start();
  store_->answer(p, parse_questionnaire_request(kPre, design_));
  store_->finish_instructions(p);
  rate_all(p, 1);
  store_->answer(p, parse_questionnaire_request(kPost, design_));
  const std::string status = study_status(dir_ / "study", now_);
  EXPECT_THAT(status, HasSubstr("36 videos, 4 per participant (balanced assignment)"));
  EXPECT_THAT(status, HasSubstr("participants: 2 started, 1 finished, 1 active, 0 abandoned"));
  EXPECT_THAT(status, HasSubstr("rated videos per condition: C1 1 C2 1 C3 1 C4 1"));
  EXPECT_THAT(status, HasSubstr("ratings per video: least 0 (32 videos"));
  EXPECT_THAT(status, HasSubstr("most 1 ("));
  EXPECT_THAT(study_status(dir_ / "study", now_ + 7200), HasSubstr("0 active, 1 abandoned"));
}

}  // namespace
}  // namespace lasyn
