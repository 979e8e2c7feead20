// `lasyn study simulate`: synthetic participants through a real `lasyn study serve` over HTTP
// on loopback, and through the study's database in process, then `lasyn study export`. The
// exported means per condition are those the rating model expects, every participant
// finished, marked as simulated, and passed the trapping, gold and straight-lining checks; the
// same seed gives the same ratings by either path; bad options change nothing.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <tuple>

#include "analysis/rating_model.hpp"
#include "analysis/study_simulation.hpp"
#include "core/csv_table.hpp"
#include "core/files.hpp"
#include "tests/support/command.hpp"
#include "tests/support/lasyn_program.hpp"
#include "tests/support/scratch_dir.hpp"
#include "tests/support/study_server_process.hpp"
#include "tests/support/test_stimuli.hpp"

namespace lasyn {
namespace {

namespace fs = std::filesystem;
using namespace testing_support;

constexpr int kVideos = 20;

// 40 laughs x C1..C4; a training video, a gold video and the trapping video.
class StudySimulate : public testing::Test {
 protected:
  void SetUp() override {
    write_test_stimuli(dir_ / "stimuli", 40);
    write_file(
        dir_ / "design.json",
        nlohmann::json{
            {"videos_per_participant", kVideos},
            {"training", {{{"condition", "C1"}, {"utterance", "laugh_040"}}}},
            {"quality_control",
             {{"trapping", {{"score", 3}}},
              {"gold",
               {{{"condition", "C4"}, {"utterance", "laugh_039"}, {"low", 0}, {"high", 1}}}}}}}
            .dump());
  }

  fs::path init(const std::string& name) {
    run_checked(lasyn_command("study init --stimuli " + (dir_ / "stimuli").string() + " --out " +
                              (dir_ / name).string() + " --design " +
                              (dir_ / "design.json").string()));
    return dir_ / name;
  }

  CsvTable exported(const fs::path& study, const std::string& file) {
    const fs::path out = dir_ / (study.filename().string() + "-export");
    fs::remove_all(out);
    run_checked(lasyn_command("study export --study " + study.string() + " --out " + out.string()));
    return CsvTable(read_file(out / file), file);
  }

  ScratchDir dir_{"study_simulate"};
};

// (participant, condition, utterance, kind, question) -> score: what a study's ratings are,
// whatever its random video ids.
using Ratings =
    std::map<std::tuple<std::string, std::string, std::string, std::string, std::string>,
             std::string>;

Ratings ratings_of(const CsvTable& csv) {
  Ratings ratings;
  for (std::size_t r = 0; r < csv.rows(); ++r)
    ratings[{csv.text(r, "participant"), csv.text(r, "condition"), csv.text(r, "utterance"),
             csv.text(r, "kind"), csv.text(r, "question")}] = csv.text(r, "score");
  return ratings;
}

TEST_F(StudySimulate, OverHttpParticipantsRateWithTheModelsMeansAndPassTheChecks) {
  const fs::path study = init("study");
  constexpr int kParticipants = 60;
  {
    StudyServerProcess server(study, dir_ / "serve.log");
    const std::string summary = run_checked(
        lasyn_command("study simulate --study " + study.string() + " --url " + server.url() +
                      " --participants " + std::to_string(kParticipants) + " --seed 3"));
    EXPECT_THAT(summary, testing::HasSubstr("simulated 60 participants (1200 ratings"));
    EXPECT_THAT(server.log(), testing::HasSubstr("participant 60: finished"));
  }

  const CsvTable participants = exported(study, "participants.csv");
  ASSERT_EQ(participants.rows(), std::size_t(kParticipants));
  for (std::size_t r = 0; r < participants.rows(); ++r) {
    EXPECT_EQ(participants.text(r, "status"), "finished");
    EXPECT_EQ(participants.text(r, "user_agent"), kSimulatedUserAgent);
    EXPECT_EQ(participants.text(r, "quality_failures"), "");  // the checks failed: none
    EXPECT_EQ(participants.text(r, "rated"), participants.text(r, "videos"));
    const double age = participants.number(r, "pre_age");
    EXPECT_TRUE(age >= 18 && age <= 70) << age;
  }
  EXPECT_EQ(exported(study, "quality.csv").rows(), 0u);

  const CsvTable ratings = exported(study, "ratings.csv");
  std::map<std::string, std::pair<double, int>> by_condition;  // test videos: sum, count
  std::map<std::string, int> by_kind;
  for (std::size_t r = 0; r < ratings.rows(); ++r) {
    ++by_kind[ratings.text(r, "kind")];
    if (ratings.text(r, "kind") == "trapping") {
      EXPECT_EQ(ratings.text(r, "score"), "3");
    }
    if (ratings.text(r, "kind") == "gold") {
      EXPECT_LE(ratings.number(r, "score"), 1);
    }
    if (ratings.text(r, "kind") != "test") continue;
    auto& [sum, count] = by_condition[ratings.text(r, "condition")];
    sum += ratings.number(r, "score");
    ++count;
  }
  EXPECT_EQ(by_kind["test"], kParticipants * kVideos * 3);
  EXPECT_EQ(by_kind["gold"], kParticipants * 3);
  EXPECT_EQ(by_kind["trapping"], kParticipants * 3);
  // Each condition's mean over 300 ratings by 60 participants of 40 videos has an sd of about
  // 0.1 (participants 0.5 / sqrt 60, videos 0.4 / sqrt 40, noise): 0.3 is three of them.
  const RatingModel model;
  std::map<std::string, double> means;
  for (const auto& [condition, sum_count] : by_condition) {
    means[condition] = sum_count.first / sum_count.second;
    EXPECT_NEAR(
        means[condition],
        expected_score(model.effects.at(condition), model, default_study_design().questions[0]),
        0.3)
        << condition;
  }
  EXPECT_GT(means["C1"], means["C3"]);
  EXPECT_GT(means["C3"], means["C2"]);
  EXPECT_GT(means["C2"], means["C4"]);
}

TEST_F(StudySimulate, InProcessTheSameSeedRatesAsOverHttp) {
  const fs::path over_http = init("http"), in_process = init("process");
  const std::string options = " --participants 4 --seed 8 --effects C1=3,C2=2,C3=1,C4=0.5";
  {
    StudyServerProcess server(over_http, dir_ / "serve.log");
    run_checked(lasyn_command("study simulate --study " + over_http.string() + " --url " +
                              server.url() + options));
  }
  run_checked(lasyn_command("study simulate --study " + in_process.string() + options));
  const Ratings http = ratings_of(exported(over_http, "ratings.csv"));
  EXPECT_EQ(http.size(), std::size_t(4 * (kVideos + 2) * 3));
  EXPECT_EQ(ratings_of(exported(in_process, "ratings.csv")), http);
  EXPECT_EQ(ratings_of(exported(in_process, "training-ratings.csv")),
            ratings_of(exported(over_http, "training-ratings.csv")));
}

TEST_F(StudySimulate, BadOptionsAreOneLineErrorsAndAddNoParticipant) {
  const fs::path study = init("study");
  const auto simulate = [&](const std::string& options) {
    return run_command(lasyn_command("study simulate --study " + study.string() + options));
  };
  expect_one_line_error(simulate(" --participants 2 --effects C1=2,C2=1"),
                        "--effects C1=2,C2=1: no effect for condition C3");
  expect_one_line_error(simulate(" --participants 2 --effects C1=2,C2=1,C3=1,C4=x"),
                        "--effects: \"C4=x\": the effect is not a finite number");
  expect_one_line_error(simulate(" --participants 0"), "--participants 0: expected at least 1");
  expect_one_line_error(simulate(" --participants 2 --noise-sd=-1"), "--noise-sd -1");
  expect_one_line_error(simulate(" --participants 2 --url http://127.0.0.1:1"),
                        "--url http://127.0.0.1:1: no study answers there");
  expect_one_line_error(simulate(" --participants 2 --url nonsense"), "--url nonsense");
  EXPECT_EQ(exported(study, "participants.csv").rows(), 0u);
}

}  // namespace
}  // namespace lasyn
