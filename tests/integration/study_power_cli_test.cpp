// `lasyn study power` as a user runs it: on a stimuli directory or on a planned number of
// laughs, writing power.csv (every count x analysis x question x pair, its power within its
// Wilson interval) and power.svg, with one-line errors for what it cannot use.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>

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

TEST(StudyPowerCli, WritesTheTableAndTheCurve) {
  ScratchDir dir("study_power_cli");
  write_test_stimuli(dir / "stimuli", 40);
  const std::string printed = run_checked(lasyn_command(
      "study power --stimuli " + (dir / "stimuli").string() +
      " --participants 8,24 --replicates 12 --effects C1=3.4,C2=1.2,C3=2.6,C4=0.6 --out " +
      (dir / "power").string()));
  EXPECT_THAT(printed, HasSubstr("power.csv"));
  const CsvTable csv(read_file(dir / "power" / "power.csv"), "power.csv");
  // 2 counts x 2 analyses x 3 questions x (6 pairs + all + any).
  ASSERT_EQ(csv.rows(), 2u * 2 * 3 * 8);
  std::map<std::string, std::map<std::string, double>> power_at;  // count -> outcome -> power
  for (std::size_t r = 0; r < csv.rows(); ++r) {
    const double power = csv.number(r, "power");
    EXPECT_EQ(csv.number(r, "replicates"), 12);
    EXPECT_NEAR(power, csv.number(r, "significant") / 12, 5e-5);  // written to four places
    EXPECT_LE(csv.number(r, "low95"), power);
    EXPECT_GE(csv.number(r, "high95"), power);
    power_at[csv.text(r, "participants")][csv.text(r, "analysis") + " " + csv.text(r, "question") +
                                          " " + csv.text(r, "pair")] = power;
  }
  // Effects this far apart are found by most studies of 24 participants, and by more of them
  // than of 8.
  for (const auto& [outcome, power] : power_at["24"]) {
    EXPECT_GE(power, power_at["8"][outcome]) << outcome;
    if (outcome.ends_with(" all")) {
      EXPECT_GE(power, 0.75) << outcome;
    }
  }
  EXPECT_THAT(read_file(dir / "power" / "power.svg"), HasSubstr("<svg"));
}

TEST(StudyPowerCli, PlansOnLaughsAloneAndNamesWhatItCannotUse) {
  ScratchDir dir("study_power_cli_errors");
  const std::string out = " --out " + (dir / "power").string();
  run_checked(lasyn_command("study power --laughs 30 --participants 10 --replicates 4" + out));
  EXPECT_TRUE(fs::is_regular_file(dir / "power" / "power.csv"));
  auto r = run_command(lasyn_command("study power --participants 10" + out));
  EXPECT_THAT(r.err, HasSubstr("give either --stimuli or --laughs"));
  r = run_command(lasyn_command("study power --laughs 30 --participants 10:5:1" + out));
  EXPECT_THAT(r.err, HasSubstr("--participants"));
  r = run_command(lasyn_command("study power --laughs 30 --participants 10 --effects C1=x" + out));
  EXPECT_THAT(r.err, HasSubstr("--effects"));
  r = run_command(lasyn_command("study power --stimuli " + (dir / "nowhere").string() +
                                " --participants 10" + out));
  EXPECT_THAT(r.err, HasSubstr("nowhere"));
}

}  // namespace
}  // namespace lasyn
