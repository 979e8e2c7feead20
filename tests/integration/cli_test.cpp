// The lasyn program as a user meets it: exit codes, one-line errors naming file and line, and
// no partial outputs.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/files.hpp"
#include "formats/audio_file.hpp"
#include "tests/support/command.hpp"
#include "tests/support/lasyn_program.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {

using testing::HasSubstr;
using testing_support::expect_one_line_error;
using testing_support::lasyn_command;
using testing_support::missing_programs;
using testing_support::oracle_missing;
using testing_support::run_checked;
using testing_support::run_command;
using testing_support::ScratchDir;
using testing_support::shell_quoted;

// A corpus generated once for all the tests in this file.
class CliTest : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir("cli");
    const auto r = run_command(lasyn_command("corpus --out " + (dir_->path() / "corpus").string() +
                                             " --utterances 4 --seed 9"));
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() { delete dir_; }

  // A copy of the corpus, to break.
  static std::filesystem::path copy(const std::string& name) {
    const auto target = dir_->path() / name;
    std::filesystem::remove_all(target);
    std::filesystem::copy(dir_->path() / "corpus", target,
                          std::filesystem::copy_options::recursive);
    return target;
  }

  static ScratchDir* dir_;
};

ScratchDir* CliTest::dir_ = nullptr;

TEST_F(CliTest, VersionAndHelp) {
  EXPECT_EQ(run_command(lasyn_command("--version")).out, "lasyn " LASYN_VERSION "\n");
  const auto help = run_command(lasyn_command("corpus --help"));
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_THAT(help.out, HasSubstr("--utterances"));
  EXPECT_EQ(run_command(lasyn_command("")).exit_code, 2);
  EXPECT_EQ(run_command(lasyn_command("bogus")).exit_code, 2);
  EXPECT_EQ(run_command(lasyn_command("corpus --utterances x --out /tmp/y")).exit_code, 2);
}

TEST_F(CliTest, StatsPrintsAndWritesJson) {
  const auto json_path = dir_->path() / "stats.json";
  const auto r = run_command(lasyn_command("corpus stats " + (dir_->path() / "corpus").string() +
                                           " --json " + json_path.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("utterances  4"));
  EXPECT_THAT(r.out, HasSubstr("visual classes    from"));
  const nlohmann::json j = nlohmann::json::parse(read_file(json_path));
  EXPECT_EQ(j["utterances"], 4);
  EXPECT_GT(j["visual_seconds"]["total"].get<double>(), 8.0);
}

TEST_F(CliTest, GeneratorArgumentsAreChecked) {
  expect_one_line_error(
      run_command(lasyn_command("corpus --out " + (dir_->path() / "x").string() + " --rate 12345")),
      "unsupported audio rate 12345 Hz");
  expect_one_line_error(run_command(lasyn_command("corpus")), "--out DIR is required");
  EXPECT_FALSE(std::filesystem::exists(dir_->path() / "x" / "corpus.json"));
}

TEST_F(CliTest, TruncatedBvhIsReportedWithFileAndLine) {
  const auto corpus = copy("truncated");
  const auto bvh = corpus / "bvh" / "laugh_002.bvh";
  std::string text = read_file(bvh);
  text.resize(text.size() * 2 / 3);
  write_file(bvh, text);
  expect_one_line_error(run_command(lasyn_command("corpus stats " + corpus.string())),
                        bvh.string() + ":");
}

TEST_F(CliTest, OverlappingLabelsAreReportedWithFileAndLine) {
  const auto corpus = copy("overlap");
  const auto lab = corpus / "lab" / "laugh_001.lab";
  write_file(lab, "0 5000000 sil\n4000000 9000000 h\n");
  expect_one_line_error(run_command(lasyn_command("corpus stats " + corpus.string())),
                        lab.string() + ":2:");
}

TEST_F(CliTest, WrongSampleRateIsReported) {
  const auto corpus = copy("rate");
  const auto wav = corpus / "wav" / "laugh_003.wav";
  Audio audio = read_audio(wav);
  audio.sample_rate = 22050;
  write_wav16(wav, audio);
  const auto r = run_command(lasyn_command("corpus stats " + corpus.string()));
  expect_one_line_error(r, wav.string());
  EXPECT_THAT(r.err, HasSubstr("22050"));
  EXPECT_THAT(r.err, HasSubstr("16000"));
}

TEST_F(CliTest, StereoAudioIsMixedDownAndSaidSo) {
  if (oracle_missing(missing_programs({"sox"}))) return;
  const auto corpus = copy("stereo");
  const auto wav = corpus / "wav" / "laugh_001.wav";
  const auto stereo = corpus / "stereo.wav";
  run_checked("sox " + shell_quoted(wav.string()) + " " + shell_quoted(stereo.string()) +
              " remix 1 1");
  std::filesystem::rename(stereo, wav);
  const auto r = run_command(lasyn_command("corpus stats " + corpus.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out,
              HasSubstr("note: 1 audio files had several channels and were mixed down to mono"));
}

TEST_F(CliTest, MissingOrBrokenManifest) {
  expect_one_line_error(
      run_command(lasyn_command("corpus stats " + (dir_->path() / "nothing").string())),
      "corpus.json: cannot open");
  const auto corpus = copy("manifest");
  write_file(corpus / "corpus.json", "{\"utterances\": [{\"name\": \"laugh_001\"},]}");
  expect_one_line_error(run_command(lasyn_command("corpus stats " + corpus.string())),
                        "corpus.json: byte");
}

}  // namespace
}  // namespace lasyn
