// `lasyn train` and `lasyn synth` on a small generated corpus: the same voice whatever the
// thread count, a likelihood that never falls within an EM stage, BVH that assimp reads with
// the original's frame count, synthesis closer to the originals than the neutral face, edited
// question files, and bad input reported by name without touching a previous voice.
#include <assimp/scene.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "core/files.hpp"
#include "face/face_bvh.hpp"
#include "face/marker_set.hpp"
#include "formats/question_file.hpp"
#include "tests/support/command.hpp"
#include "tests/support/file_tree.hpp"
#include "tests/support/lasyn_program.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {

namespace fs = std::filesystem;
using testing::HasSubstr;
using testing_support::expect_one_line_error;
using testing_support::lasyn_command;
using testing_support::run_command;
using testing_support::ScratchDir;
using testing_support::tree_contents;

class TrainSynthCli : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir("train_synth_cli");
    const auto c = run_command(
        lasyn_command("corpus --out " + corpus().string() + " --utterances 24 --seed 5"));
    ASSERT_EQ(c.exit_code, 0) << c.err;
    const auto p =
        run_command(lasyn_command("prepare --modality visual --corpus " + corpus().string() +
                                  " --work " + work("base").string()));
    ASSERT_EQ(p.exit_code, 0) << p.err;
    const auto t = train(work("base"), "--hold-out 0.2 --iterations 3 --threads 2");
    ASSERT_EQ(t.exit_code, 0) << t.err;
  }
  static void TearDownTestSuite() { delete dir_; }

  static fs::path corpus() { return dir_->path() / "corpus"; }
  static fs::path work(const std::string& name) { return dir_->path() / ("work_" + name); }
  static fs::path voice_dir(const std::string& name) { return work(name) / "visual" / "voice"; }

  // A copy of the prepared work directory without the voice.
  static fs::path fresh_work(const std::string& name) {
    fs::remove_all(work(name));
    fs::create_directories(work(name));
    fs::copy(work("base") / "visual", work(name) / "visual", fs::copy_options::recursive);
    fs::remove_all(voice_dir(name));
    return work(name);
  }

  static testing_support::CommandResult train(const fs::path& work, const std::string& extra) {
    return run_command(lasyn_command("train --work " + work.string() + " " + extra));
  }

  static ScratchDir* dir_;
};

ScratchDir* TrainSynthCli::dir_ = nullptr;

TEST_F(TrainSynthCli, SameVoiceWhateverTheThreadCountAndLikelihoodNeverFalls) {
  const fs::path one = fresh_work("one");
  const auto r = train(one, "--hold-out 0.2 --iterations 3 --threads 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("voice training"));
  EXPECT_THAT(r.err, HasSubstr("clustered iteration 3"));  // progress
  EXPECT_TRUE(tree_contents(voice_dir("one")) == tree_contents(voice_dir("base")));

  const auto summary = nlohmann::json::parse(read_file(voice_dir("base") / "summary.json"));
  ASSERT_EQ(summary["stages"].size(), 2u);
  for (const auto& stage : summary["stages"]) {
    const auto ll = stage["log_likelihood"].get<std::vector<double>>();
    ASSERT_EQ(ll.size(), 4u);
    for (std::size_t i = 1; i < ll.size(); ++i) EXPECT_GE(ll[i], ll[i - 1] - 1e-9) << stage["name"];
  }
  // 24 utterances, 20% of the trainable ones held out, none of them in training.
  const auto train_set = summary["training"].get<std::vector<std::string>>();
  const auto held = summary["held_out"].get<std::vector<std::string>>();
  EXPECT_FALSE(held.empty());
  for (const std::string& h : held)
    EXPECT_EQ(std::count(train_set.begin(), train_set.end(), h), 0) << h;
  for (const char* file :
       {"voice.htsvoice", "questions.hed", "split.csv", "training.csv", "log_likelihood.svg",
        "lists/mono.list", "lists/full.list", "train.scp", "full/laugh_001.lab"})
    EXPECT_TRUE(fs::exists(voice_dir("base") / file)) << file;
}

TEST_F(TrainSynthCli, SynthesizesBvhForEveryUtteranceAndScoresIt) {
  const fs::path out = dir_->path() / "synth";
  const auto r = run_command(lasyn_command("synth --work " + work("base").string() + " --out " +
                                           out.string() + " --all --corpus " + corpus().string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("24 utterances"));
  EXPECT_THAT(r.out, HasSubstr("held-out"));
  for (int u = 1; u <= 24; ++u) {
    char name[32];
    std::snprintf(name, sizeof name, "laugh_%03d", u);
    const FaceMotion synthesized = read_face_motion(out / (std::string(name) + ".bvh"));
    const FaceMotion original = read_face_motion(corpus() / "bvh" / (std::string(name) + ".bvh"));
    EXPECT_EQ(synthesized.frames(), original.frames()) << name;
  }
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile((out / "laugh_002.bvh").string(), 0);
  ASSERT_NE(scene, nullptr) << importer.GetErrorString();
  ASSERT_EQ(scene->mNumAnimations, 1u);
  EXPECT_EQ(scene->mAnimations[0]->mNumChannels, 34u);  // the head and 33 markers

  // Per held-out utterance the synthesis is far closer to the original face than the neutral
  // face is (scores.csv columns: synth marker RMSE 4th, neutral marker RMSE 10th).
  const std::string csv = read_file(out / "scores.csv");
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_EQ(std::count(header.begin(), header.end(), ','), 21) << header;  // 22 named columns
  EXPECT_EQ(header.find(",synth_movement_rotation_rmse_deg,synth_largest_jump_cm,neutral_"), 126u)
      << header;
  int held_out = 0;
  std::size_t pos = csv.find('\n') + 1;
  while (pos < csv.size()) {
    const std::string line = csv.substr(pos, csv.find('\n', pos) - pos);
    pos += line.size() + 1;
    std::vector<std::string> cells;
    for (std::size_t a = 0, b; a <= line.size(); a = b + 1) {
      b = line.find(',', a);
      if (b == std::string::npos) b = line.size();
      cells.push_back(line.substr(a, b - a));
    }
    ASSERT_EQ(cells.size(), 22u) << line;
    if (cells[1] != "held-out") continue;
    ++held_out;
    EXPECT_LT(std::stod(cells[3]), 0.6 * std::stod(cells[9])) << line;
  }
  EXPECT_GT(held_out, 0);

  // Marker by marker, named: the lips move most in a laugh, so the neutral face misses them
  // by more than it misses the nose bridge, which is rigid with the skull.
  const std::string by_marker = read_file(out / "marker_scores.csv");
  EXPECT_EQ(by_marker.substr(0, by_marker.find('\n')),
            "set,marker,synth_rmse_cm,neutral_rmse_cm,class_mean_rmse_cm");
  EXPECT_EQ(std::count(by_marker.begin(), by_marker.end(), '\n'), 1 + 2 * kMarkerCount);
  const auto neutral_error = [&](const std::string& marker) {
    const std::size_t at = by_marker.find("held-out," + marker + ",");
    EXPECT_NE(at, std::string::npos) << marker;
    std::istringstream cells(by_marker.substr(at, by_marker.find('\n', at) - at));
    std::string cell;
    for (int c = 0; c < 4; ++c) std::getline(cells, cell, ',');
    return std::stod(cell);
  };
  EXPECT_GT(neutral_error("LOWER_LIP_C"), 5 * neutral_error("NOSE_BRIDGE"));
}

TEST_F(TrainSynthCli, AnEditedQuestionFileIsUsed) {
  const fs::path w = fresh_work("questions");
  const fs::path q = dir_->path() / "few.hed";
  write_file(q, "# only the centre unit\nQS \"C-L\" {*-L+*}\nQS \"C-N\" {*-N+*}\n");
  const auto r = train(w, "--iterations 1 --questions " + q.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("questions: 2 (given)"));
  EXPECT_EQ(read_question_file(voice_dir("questions") / "questions.hed").size(), 2u);
  const auto summary = nlohmann::json::parse(read_file(voice_dir("questions") / "summary.json"));
  for (const auto& leaves : summary["tree_leaves"]["FACE"]) EXPECT_LE(leaves.get<int>(), 3);
}

TEST_F(TrainSynthCli, BadInputNamesTheFileAndKeepsThePreviousVoice) {
  const fs::path w = fresh_work("bad");
  ASSERT_EQ(train(w, "--iterations 1").exit_code, 0);
  const auto before = tree_contents(voice_dir("bad"));
  const fs::path q = dir_->path() / "bad.hed";
  write_file(q, "QS \"C-L\" {*-L+*}\nQS C-N {*-N+*}\n");
  expect_one_line_error(train(w, "--questions " + q.string()), q.string() + ":2");
  EXPECT_TRUE(tree_contents(voice_dir("bad")) == before);
  EXPECT_FALSE(fs::exists(voice_dir("bad").string() + ".partial"));

  expect_one_line_error(train(w, "--modality audio"), (w / "audio" / "model.json").string());
  const fs::path unprepared = dir_->path() / "unprepared";
  fs::create_directories(unprepared);
  expect_one_line_error(train(unprepared, ""), (unprepared / "visual" / "model.json").string());
  expect_one_line_error(
      run_command(lasyn_command("synth --work " + unprepared.string() + " --out " +
                                (dir_->path() / "x").string() + " --all")),
      "model.json");
  expect_one_line_error(
      run_command(lasyn_command("synth --work " + w.string() + " --out " +
                                (dir_->path() / "x").string() + " --utterance nosuch")),
      "nosuch");
  const auto usage = run_command(lasyn_command("synth --work " + w.string() + " --out x"));
  EXPECT_EQ(usage.exit_code, 2);
}

}  // namespace
}  // namespace lasyn
