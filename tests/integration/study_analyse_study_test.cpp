// `lasyn study analyse --study`: a study made by `lasyn study init`, taken by simulated
// participants (`lasyn study simulate`), analysed from its own export, which lands beside the
// analysis; the design's screening rules apply unless --exclude says otherwise; the report says
// that its raters were simulated; a second analysis replaces the first as a whole.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/csv_table.hpp"
#include "core/files.hpp"
#include "tests/support/command.hpp"
#include "tests/support/lasyn_program.hpp"
#include "tests/support/scratch_dir.hpp"
#include "tests/support/test_stimuli.hpp"

namespace lasyn {
namespace {

namespace fs = std::filesystem;
using testing::HasSubstr;
using namespace testing_support;

constexpr int kParticipants = 16, kVideos = 20;

class StudyAnalyseStudy : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir("study_analyse_study");
    write_test_stimuli(*dir_ / "stimuli", 24);
    write_file(*dir_ / "design.json",
               nlohmann::json{{"videos_per_participant", kVideos},
                              {"quality_control", {{"trapping", {{"score", 3}}}}},
                              {"screening", "trapping,straightlining=0.15"}}
                   .dump());
    run_checked(lasyn_command("study init --stimuli " + (*dir_ / "stimuli").string() + " --out " +
                              study().string() + " --design " + (*dir_ / "design.json").string()));
    run_checked(lasyn_command("study simulate --study " + study().string() + " --participants " +
                              std::to_string(kParticipants) + " --seed 5"));
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path study() { return *dir_ / "study"; }
  static ScratchDir* dir_;
};
ScratchDir* StudyAnalyseStudy::dir_ = nullptr;

TEST_F(StudyAnalyseStudy, AnalysesTheStudysOwnExportWithItsDesignsRules) {
  const fs::path out = *dir_ / "analysis";
  const std::string printed = run_checked(
      lasyn_command("study analyse --study " + study().string() + " --out " + out.string()));
  EXPECT_THAT(printed, HasSubstr("Sixteen participants"));
  EXPECT_THAT(printed, HasSubstr(std::to_string(kParticipants * kVideos * 3) + " scores"));
  for (const char* file : {"ratings.csv", "participants.csv", "comments.csv", "quality.csv"})
    EXPECT_TRUE(fs::is_regular_file(out / "export" / file)) << file;
  const std::string html = read_file(out / "report.html");
  EXPECT_THAT(html, HasSubstr("Simulated raters"));
  EXPECT_THAT(html, HasSubstr("Rules: trapping,straightlining=0.15."));
  EXPECT_THAT(read_file(out / "figure5.svg"), HasSubstr("simulated raters"));
  const CsvTable summary(read_file(out / "participant-summary.csv"), "participant-summary.csv");
  std::map<std::string, std::string> measures;
  for (std::size_t r = 0; r < summary.rows(); ++r)
    measures[summary.text(r, "measure")] = summary.text(r, "value");
  EXPECT_EQ(measures["participants"], std::to_string(kParticipants));
  EXPECT_EQ(measures["simulated"], std::to_string(kParticipants));
  // The simulated raters pass the trapping video, so the rules exclude nobody.
  EXPECT_EQ(CsvTable(read_file(out / "screening.csv"), "screening.csv").rows(), 0u);
}

TEST_F(StudyAnalyseStudy, ExcludeOverridesTheDesignAndASecondRunReplacesTheFirst) {
  const fs::path out = *dir_ / "again";
  const std::string base = "study analyse --study " + study().string() + " --out " + out.string();
  // Every simulated rating came within 1000 s of its video's end: nothing is left, and
  // nothing is written.
  auto r = run_command(lasyn_command(base + " --exclude fast=1000"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.err, HasSubstr("no test rating is left to analyse"));
  EXPECT_FALSE(fs::exists(out));
  run_checked(lasyn_command(base + " --exclude none"));
  EXPECT_THAT(read_file(out / "report.html"), HasSubstr("Rules: none."));
  write_file(out / "stale.txt", "from before");
  // A failed analysis leaves the last one as it was; a finished one replaces it whole.
  EXPECT_NE(run_command(lasyn_command(base + " --exclude fast=1000")).exit_code, 0);
  EXPECT_TRUE(fs::is_regular_file(out / "stale.txt"));
  run_checked(lasyn_command(base));
  EXPECT_TRUE(fs::is_regular_file(out / "report.html"));
  EXPECT_FALSE(fs::exists(out / "stale.txt"));
  r = run_command(lasyn_command(base + " --participants p.csv"));
  EXPECT_THAT(r.err, HasSubstr("--participants and --design go with --ratings"));
}

}  // namespace
}  // namespace lasyn
