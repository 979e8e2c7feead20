// The Slurm side of sharded stimuli batches, on a real single-node cluster: that job arrays and
// dependencies behave as ci/slurm relies on, and that ci/slurm/submit-stimuli runs every shard
// once with its I/N, passes the arguments through intact and merges last, once, only after
// every shard succeeded. A fake lasyn records its calls, so this tests the scripts and not the
// renderer.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "tests/support/command.hpp"
#include "tests/support/lasyn_program.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/scratch_dir.hpp"
#include "tests/support/slurm_cluster.hpp"

namespace lasyn::testing_support {
namespace {

using ::testing::_;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::Pair;
using ::testing::UnorderedElementsAre;

const std::string kSubmit = (lasyn_source_dir() / "ci" / "slurm" / "submit-stimuli").string();
constexpr std::chrono::seconds kJobTimeout(120);

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    lines.push_back(text.substr(start, end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return lines;
}

void write_script(const fs::path& path, const std::string& text) {
  write_file(path, "#!/bin/bash\nset -euo pipefail\n" + text);
  fs::permissions(path, fs::perms::owner_all, fs::perm_options::add);
}

// One cluster for the whole suite: starting one takes a few seconds.
class SlurmTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!SlurmCluster::unavailable_reason().empty()) return;
    scratch_ = std::make_unique<ScratchDir>("slurm");
    try {
      cluster_ = std::make_unique<SlurmCluster>(scratch_->path() / "cluster");
    } catch (const std::exception& e) {
      startup_error_ = e.what();
    }
  }
  static void TearDownTestSuite() {
    cluster_.reset();
    scratch_.reset();
  }

  void SetUp() override {
    if (oracle_missing(SlurmCluster::unavailable_reason())) return;
    ASSERT_TRUE(cluster_) << "the Slurm cluster did not start: " << startup_error_;
    work_ = scratch_->path() / ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::create_directories(work_);
  }
  void TearDown() override {
    if (HasFailure() && cluster_) std::cerr << cluster_->configuration() << cluster_->logs();
  }

  // ci/slurm/submit-stimuli run in the work directory, polling squeue often so the test is quick.
  CommandResult submit(const std::string& arguments) const {
    const std::string cpus = cluster_->cpus() < 2 ? " --sbatch=--cpus-per-task=1" : "";
    return cluster_->run("sh -c " + shell_quoted("cd " + shell_quoted(work_.string()) +
                                                 " && SUBMIT_STIMULI_POLL=0.2 " + kSubmit + cpus +
                                                 " " + arguments));
  }

  // A fake lasyn that records each call in calls/JOB.args, one argument a line, with beside it
  // how many calls had finished when it started (JOB.before); it fails on `failing_shard`.
  fs::path fake_lasyn(const std::string& failing_shard = "") const {
    const fs::path calls = work_ / "calls";
    fs::create_directories(calls);
    const fs::path fake = work_ / "fake-lasyn";
    write_script(fake,
                 "calls=" + shell_quoted(calls.string()) +
                     "\n"
                     "find \"$calls\" -name '*.args' | wc -l > \"$calls/$SLURM_JOB_ID.before\"\n"
                     "printf '%s\\n' \"$@\" > \"$calls/$SLURM_JOB_ID.tmp\"\n"
                     "mv \"$calls/$SLURM_JOB_ID.tmp\" \"$calls/$SLURM_JOB_ID.args\"\n"
                     "if [ \"${*: -1}\" = " +
                     shell_quoted(failing_shard) + " ]; then exit 3; fi\n");
    return fake;
  }

  // The calls the fake lasyn recorded: arguments -> calls finished before it started.
  std::vector<std::pair<std::string, std::string>> recorded_calls() const {
    std::vector<std::pair<std::string, std::string>> calls;
    for (const auto& entry : fs::directory_iterator(work_ / "calls")) {
      if (entry.path().extension() != ".args") continue;
      fs::path before = entry.path();
      before.replace_extension(".before");
      calls.emplace_back(read_file(entry.path()), read_file(before));
    }
    std::sort(calls.begin(), calls.end());
    return calls;
  }

  static std::unique_ptr<ScratchDir> scratch_;
  static std::unique_ptr<SlurmCluster> cluster_;
  static std::string startup_error_;
  fs::path work_;
};

std::unique_ptr<ScratchDir> SlurmTest::scratch_;
std::unique_ptr<SlurmCluster> SlurmTest::cluster_;
std::string SlurmTest::startup_error_;

// Arguments that break if any layer re-splits or re-expands them.
const std::string kStimuliArguments =
    "--corpus corpus --scene 'two words' --out 'stim dir' --seed '$HOME' --label \"it's\"";
const std::string kRecordedArguments =
    "stimuli\n--corpus\ncorpus\n--scene\ntwo words\n--out\nstim dir\n--seed\n$HOME\n--label\n"
    "it's\n";

TEST_F(SlurmTest, ArrayTasksRunOnceEachAndTheDependentJobAfterThemAll) {
  const std::string out = shell_quoted(work_.string());
  write_script(
      work_ / "task.sh",
      "out=" + out +
          "\n"
          "echo \"$SLURM_ARRAY_TASK_ID\" >> \"$out/runs\"\n"
          "echo \"$SLURM_ARRAY_TASK_ID $SLURM_ARRAY_TASK_COUNT $(date +%s%N)\" "
          "> \"$out/task.tmp.$SLURM_ARRAY_TASK_ID\"\n"
          "mv \"$out/task.tmp.$SLURM_ARRAY_TASK_ID\" \"$out/task.$SLURM_ARRAY_TASK_ID\"\n");
  write_script(work_ / "after.sh", "out=" + out +
                                       "\n"
                                       "echo \"$(date +%s%N)\" > \"$out/after.started\"\n"
                                       "cat \"$out\"/task.[0-9]* > \"$out/after.saw\"\n");
  const std::string logs = " --output=" + out + "/%x-%A_%a.out ";
  const CommandResult array = cluster_->run("sbatch --parsable --cpus-per-task=1 --array=1-3" +
                                            logs + shell_quoted((work_ / "task.sh").string()));
  ASSERT_EQ(array.exit_code, 0) << array.err;
  const std::string array_id = lines_of(array.out).at(0);
  const CommandResult after =
      cluster_->run("sbatch --parsable --cpus-per-task=1 --dependency=afterok:" + array_id + logs +
                    shell_quoted((work_ / "after.sh").string()));
  ASSERT_EQ(after.exit_code, 0) << after.err;
  const std::string after_id = lines_of(after.out).at(0);

  EXPECT_THAT(cluster_->wait_for_jobs(array_id + "," + after_id, kJobTimeout),
              UnorderedElementsAre(array_id + "_1 COMPLETED", array_id + "_2 COMPLETED",
                                   array_id + "_3 COMPLETED", after_id + " COMPLETED"));
  EXPECT_THAT(lines_of(read_file(work_ / "runs")), UnorderedElementsAre("1", "2", "3"));
  long long last_task_end = 0;
  for (int task = 1; task <= 3; ++task) {
    const std::string line = read_file(work_ / ("task." + std::to_string(task)));
    EXPECT_EQ(line.substr(0, 4), std::to_string(task) + " 3 ") << line;
    last_task_end = std::max(last_task_end, std::stoll(line.substr(4)));
  }
  // The dependent job started after the tasks ended and saw all three results.
  EXPECT_GE(std::stoll(read_file(work_ / "after.started")), last_task_end);
  EXPECT_EQ(lines_of(read_file(work_ / "after.saw")).size(), 3u) << read_file(work_ / "after.saw");
}

TEST_F(SlurmTest, SubmitStimuliRunsEveryShardThenTheMergeOnce) {
  const fs::path fake = fake_lasyn();
  const CommandResult r = submit("--shards 3 --lasyn " + shell_quoted(fake.string()) +
                                 " --wait -- " + kStimuliArguments);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const std::vector<std::string> ids = lines_of(r.out);
  ASSERT_EQ(ids.size(), 1u) << r.out;  // "ARRAY MERGE"
  const std::string array_id = ids[0].substr(0, ids[0].find(' '));
  const std::string merge_id = ids[0].substr(ids[0].find(' ') + 1);
  EXPECT_THAT(r.err, HasSubstr("all 3 shards and the merge completed"));

  // Each shard once with its I/N, and the merge last: all three shards had finished before it.
  EXPECT_THAT(recorded_calls(),
              UnorderedElementsAre(Pair(kRecordedArguments + "--shard\n1/3\n", _),
                                   Pair(kRecordedArguments + "--shard\n2/3\n", _),
                                   Pair(kRecordedArguments + "--shard\n3/3\n", _),
                                   Pair(kRecordedArguments + "--merge\n", "3\n")));
  // The scripts' default output files, named after the job and task ids.
  for (int task = 1; task <= 3; ++task) {
    EXPECT_TRUE(
        fs::exists(work_ / ("stimuli-shard-" + array_id + "_" + std::to_string(task) + ".out")));
  }
  EXPECT_TRUE(fs::exists(work_ / ("stimuli-merge-" + merge_id + ".out")));
}

TEST_F(SlurmTest, SubmitStimuliWaitFailsAndSkipsTheMergeWhenAShardFails) {
  const fs::path fake = fake_lasyn("2/3");
  const CommandResult r = submit("--shards 3 --lasyn " + shell_quoted(fake.string()) +
                                 " --wait -- " + kStimuliArguments);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_THAT(r.err, HasSubstr("shard 2/3"));
  EXPECT_THAT(r.err, HasSubstr("FAILED"));
  EXPECT_THAT(r.err, HasSubstr("CANCELLED"));  // the merge, whose dependency can never be met
  const auto calls = recorded_calls();
  ASSERT_EQ(calls.size(), 3u);
  for (const auto& call : calls) EXPECT_THAT(call.first, Not(HasSubstr("--merge")));
}

// Usage errors come before any sbatch, so they need no cluster.
TEST(SubmitStimuliUsage, RejectsBadCommandLinesWithStatusTwo) {
  for (const std::string arguments :
       {"", "--shards", "--shards 0 -- --out x", "--shards x -- --out x", "--shards 2",
        "--shards 2 --", "--shards 2 --frobnicate -- --out x", "--shards 2 -- --out x --merge",
        "--shards 2 -- --shard 1/2", "--shards 2 --lasyn /nonexistent/lasyn -- --out x",
        "--shards 2 --partition= -- --out x"}) {
    const CommandResult r = run_command(kSubmit + " " + arguments);
    EXPECT_EQ(r.exit_code, 2) << arguments;
    EXPECT_THAT(r.err, HasSubstr("usage: ci/slurm/submit-stimuli")) << arguments;
    EXPECT_EQ(r.out, "") << arguments;
  }
}

}  // namespace
}  // namespace lasyn::testing_support
