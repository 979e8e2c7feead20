// `lasyn prepare` on small corpora: the same bytes whatever the thread count, world-space
// marker BVHs, and bad input reported by name without touching a previous result.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "core/files.hpp"
#include "face/face_bvh.hpp"
#include "face/marker_set.hpp"
#include "face/visual_segments.hpp"
#include "formats/audio_file.hpp"
#include "formats/bvh.hpp"
#include "formats/htk_label.hpp"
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

// World-space marker mocap of the same motion: a channel-free root whose children are the
// markers, each with its world position in its 3 position channels.
Bvh world_marker_bvh(const FaceMotion& motion) {
  Bvh bvh;
  bvh.frame_time = 1.0 / motion.frame_rate;
  bvh.frame_count = motion.frames();
  bvh.joints.push_back({"Markers", -1, Eigen::Vector3d::Zero(), {}, std::nullopt, 0});
  for (int i = 0; i < kMarkerCount; ++i) {
    bvh.joints.push_back({std::string(marker_set()[i].name),
                          0,
                          Eigen::Vector3d::Zero(),
                          {BvhChannel::Xposition, BvhChannel::Yposition, BvhChannel::Zposition},
                          Eigen::Vector3d::Zero(),
                          static_cast<std::size_t>(3 * i)});
  }
  for (std::size_t f = 0; f < motion.frames(); ++f) {
    for (int i = 0; i < kMarkerCount; ++i) {
      const Eigen::Vector3d head_point =
          motion.markers.row(static_cast<Eigen::Index>(f)).segment<3>(3 * i).transpose();
      const Eigen::Vector3d world = motion.head[f].to_world(head_point);
      bvh.motion.insert(bvh.motion.end(), {world.x(), world.y(), world.z()});
    }
  }
  return bvh;
}

std::vector<int> classes_of(const fs::path& lab, const FaceMotion& motion) {
  return frame_classes(read_labels(lab), static_cast<int>(motion.frames()), motion.frame_rate,
                       lab.string());
}

class PrepareCli : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir("prepare_cli");
    const auto r = run_command(lasyn_command("corpus --out " + (dir_->path() / "corpus").string() +
                                             " --utterances 16 --seed 5"));
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() { delete dir_; }

  static fs::path copy(const std::string& name) {
    const fs::path target = dir_->path() / name;
    fs::remove_all(target);
    fs::copy(dir_->path() / "corpus", target, fs::copy_options::recursive);
    return target;
  }

  static testing_support::CommandResult prepare(const fs::path& corpus, const fs::path& work,
                                                const std::string& extra = "") {
    return run_command(lasyn_command("prepare --modality visual --corpus " + corpus.string() +
                                     " --work " + work.string() + " " + extra));
  }

  static ScratchDir* dir_;
};

ScratchDir* PrepareCli::dir_ = nullptr;

TEST_F(PrepareCli, SameBytesWhateverTheThreadCount) {
  const fs::path corpus = dir_->path() / "corpus";
  const auto one = prepare(corpus, dir_->path() / "work1", "--threads 1");
  const auto two = prepare(corpus, dir_->path() / "work2", "--threads 2");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  ASSERT_EQ(two.exit_code, 0) << two.err;
  const auto a = tree_contents(dir_->path() / "work1");
  EXPECT_EQ(a.size(), 16u * 2 + 8);  // cmp and lab per utterance, and the corpus-wide files
  EXPECT_TRUE(a == tree_contents(dir_->path() / "work2"));
}

TEST_F(PrepareCli, ChosenComponentsAndVarianceTarget) {
  const fs::path corpus = dir_->path() / "corpus";
  const auto r = prepare(corpus, dir_->path() / "work_k", "--components 6");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("PCA: 6 components"));
  const auto v = prepare(corpus, dir_->path() / "work_v", "--variance 0.97");
  ASSERT_EQ(v.exit_code, 0) << v.err;
  const auto summary =
      nlohmann::json::parse(read_file(dir_->path() / "work_v" / "visual" / "summary.json"));
  const int k = summary["pca"]["components"];
  const auto cumulative = summary["pca"]["cumulative_contribution"].get<std::vector<double>>();
  EXPECT_GE(cumulative[k - 1], 0.97);
  EXPECT_LT(cumulative[k - 2], 0.97);
}

TEST_F(PrepareCli, AMissingBvhNamesTheFileAndKeepsThePreviousResult) {
  const fs::path corpus = copy("missing");
  const fs::path work = dir_->path() / "work_missing";
  ASSERT_EQ(prepare(corpus, work).exit_code, 0);
  const auto before = tree_contents(work);
  fs::remove(corpus / "bvh" / "laugh_007.bvh");
  expect_one_line_error(prepare(corpus, work), (corpus / "bvh" / "laugh_007.bvh").string());
  EXPECT_TRUE(tree_contents(work) == before);
  EXPECT_FALSE(fs::exists(work / "visual.partial"));
}

TEST_F(PrepareCli, AudioAndMotionOfDifferentLengthsAreRejected) {
  const fs::path corpus = copy("desync");
  const fs::path wav = corpus / "wav" / "laugh_003.wav";
  Audio audio = read_audio(wav);
  audio.samples.resize(audio.samples.size() - static_cast<std::size_t>(audio.sample_rate / 2));
  write_wav16(wav, audio);
  const auto r = prepare(corpus, dir_->path() / "work_desync");
  expect_one_line_error(r, "laugh_003");
  EXPECT_THAT(r.err, HasSubstr("not synchronous"));
  EXPECT_FALSE(fs::exists(dir_->path() / "work_desync" / "visual"));
}

TEST_F(PrepareCli, NanMarkersNameTheFileAndLine) {
  const fs::path corpus = copy("nan");
  const fs::path bvh = corpus / "bvh" / "laugh_002.bvh";
  std::string text = read_file(bvh);
  const std::size_t motion = text.find("Frame Time");
  const std::size_t value = text.find(' ', text.find('\n', motion) + 1);
  text.replace(value + 1, text.find(' ', value + 1) - value - 1, "nan");
  write_file(bvh, text);
  expect_one_line_error(prepare(corpus, dir_->path() / "work_nan"), bvh.string() + ":");
}

TEST_F(PrepareCli, AStillFaceIsAWarningNamingTheUtterance) {
  const fs::path corpus = copy("still");
  const fs::path bvh = corpus / "bvh" / "laugh_004.bvh";
  FaceMotion motion = read_face_motion(bvh);
  for (Eigen::Index t = 1; t < motion.markers.rows(); ++t) {
    motion.markers.row(t) = motion.markers.row(0);
  }
  write_face_motion(bvh, motion);
  const fs::path work = dir_->path() / "work_still";
  const auto r = prepare(corpus, work);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("lasyn: warning: utterance laugh_004: the face never moves"));
  EXPECT_EQ(read_labels(work / "visual" / "lab" / "laugh_004.lab").size(), 1u);
  EXPECT_THAT(read_file(work / "visual" / "utterances.csv"), HasSubstr("laugh_004,"));
}

TEST_F(PrepareCli, ACorpusWithoutFacialMotionIsAnError) {
  const fs::path corpus = copy("all_still");
  for (const fs::directory_entry& e : fs::directory_iterator(corpus / "bvh")) {
    FaceMotion motion = read_face_motion(e.path());
    for (Eigen::Index t = 1; t < motion.markers.rows(); ++t) {
      motion.markers.row(t) = motion.markers.row(0);
    }
    write_face_motion(e.path(), motion);
  }
  expect_one_line_error(prepare(corpus, dir_->path() / "work_all_still"),
                        "no utterance has any facial motion");
}

TEST_F(PrepareCli, WorldSpaceMarkerMocapGivesTheSameTranscriptions) {
  const fs::path corpus = copy("world");
  for (const fs::directory_entry& e : fs::directory_iterator(corpus / "bvh")) {
    write_bvh(e.path(), world_marker_bvh(read_face_motion(e.path())));
  }
  const fs::path head_work = dir_->path() / "work_head", world_work = dir_->path() / "work_world";
  ASSERT_EQ(prepare(dir_->path() / "corpus", head_work).exit_code, 0);
  const auto r = prepare(corpus, world_work);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::size_t same = 0, frames = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(head_work / "visual" / "lab")) {
    const FaceMotion motion = read_face_motion(dir_->path() / "corpus" / "bvh" /
                                               e.path().filename().replace_extension(".bvh"));
    const std::vector<int> head = classes_of(e.path(), motion);
    const std::vector<int> world =
        classes_of(world_work / "visual" / "lab" / e.path().filename(), motion);
    for (std::size_t t = 0; t < head.size(); ++t) same += head[t] == world[t];
    frames += head.size();
  }
  // The head pose fitted to four close skull markers carries their noise (about 0.5 degrees
  // RMS with the demo's 0.03 cm), which costs a little agreement, not much.
  const double share = static_cast<double>(same) / static_cast<double>(frames);
  std::printf("[ figures  ] world-space vs head-root transcriptions: %.4f of %zu frames agree\n",
              share, frames);
  EXPECT_GE(share, 0.95);
}

TEST_F(PrepareCli, UsageErrors) {
  EXPECT_EQ(run_command(lasyn_command("prepare --work /tmp/x")).exit_code, 2);
  EXPECT_EQ(run_command(lasyn_command("prepare --corpus a --work b --components 0")).exit_code, 2);
  EXPECT_EQ(run_command(lasyn_command("prepare --corpus a --work b --variance 1.5")).exit_code, 2);
  expect_one_line_error(run_command(lasyn_command("prepare --corpus /nonexistent --work /tmp/x")),
                        "/nonexistent");
}

}  // namespace
}  // namespace lasyn
