// The demo corpus as a raw optical-mocap export would give it (`lasyn corpus --as-mocap`: mm,
// z up, 120 Hz, renamed markers, a head rig, occlusion gaps, a calibration offset), imported
// back (`lasyn corpus import`), must be the same corpus to every later stage: prepare's
// transcriptions of it agree with the plan's classes on at least 97 % of frames, its PCA keeps
// the variance the original corpus's does to within half a point, and `corpus stats` counts
// and times it alike. Then the whole pipeline runs on an imported corpus that lives outside the
// run's directory (`lasyn run --quick --corpus`).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "core/files.hpp"
#include "face/face_bvh.hpp"
#include "face/marker_layout.hpp"
#include "face/marker_set.hpp"
#include "rendering/marker_binding.hpp"
#include "tests/support/command.hpp"
#include "tests/support/lasyn_program.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {

namespace fs = std::filesystem;
using testing_support::lasyn_command;
using testing_support::run_checked;
using testing_support::ScratchDir;

void lasyn(const std::string& arguments) { run_checked(lasyn_command(arguments) + " >/dev/null"); }

// `corpus import` of what `corpus --as-mocap` wrote into `raw`, by its own marker map or `map`.
std::string import_arguments(const fs::path& raw, const fs::path& out, fs::path map = {}) {
  if (map.empty()) map = raw / "marker-map.json";
  return "corpus import --motion " + (raw / "motion").string() + " --audio " +
         (raw / "audio").string() + " --labels " + (raw / "labels").string() + " --markers " +
         map.string() + " --out " + out.string();
}

void import(const fs::path& raw, const fs::path& out, const std::string& extra = "") {
  lasyn(import_arguments(raw, out) + extra);
}

// A marker set of the corpus's own, as another lab's would be: the export's map with three
// template markers dropped and three others kept under their capture names, so 27 template
// markers and 3 of the corpus's own (90 dimensions, not 99).
const std::vector<std::string> kDroppedTemplate{"BROW_L_MID", "BROW_R_MID", "CHEEK_R"};
const std::vector<std::string> kOwnTemplate{"NASOLABIAL_L", "NASOLABIAL_R", "JAW_L"};

fs::path own_marker_map(const fs::path& raw) {
  nlohmann::json map = nlohmann::json::parse(read_file(raw / "marker-map.json"));
  for (auto& [name, role] : map["markers"].items()) {
    const std::string r = role.get<std::string>();
    if (std::find(kDroppedTemplate.begin(), kDroppedTemplate.end(), r) != kDroppedTemplate.end())
      role = "drop";
    if (std::find(kOwnTemplate.begin(), kOwnTemplate.end(), r) != kOwnTemplate.end()) role = "keep";
  }
  const fs::path path = raw / "own-marker-map.json";
  write_file(path, map.dump(1));
  return path;
}

void import_own_markers(const fs::path& raw, const fs::path& out) {
  lasyn(import_arguments(raw, out, own_marker_map(raw)));
}

// The class of every 10 ms frame of an HTK label file (100 ns units).
std::vector<std::string> frame_classes(const fs::path& lab) {
  std::istringstream lines(read_file(lab));
  std::vector<std::string> classes;
  long long start = 0, end = 0;
  std::string name;
  while (lines >> start >> end >> name) classes.resize(end / 100000, name);
  return classes;
}

// The class agreement of a prepared corpus with the raw export's planned classes.
double agreement(const fs::path& raw, const fs::path& work, const char* what) {
  double agree = 0, frames = 0;
  for (const auto& entry : fs::directory_iterator(raw / "truth" / "visual")) {
    const std::vector<std::string> truth = frame_classes(entry.path());
    const std::vector<std::string> found =
        frame_classes(work / "visual" / "lab" / entry.path().filename());
    EXPECT_EQ(found.size(), truth.size()) << entry.path();
    for (std::size_t f = 0; f < std::min(truth.size(), found.size()); ++f)
      agree += found[f] == truth[f];
    frames += static_cast<double>(truth.size());
  }
  std::printf("[ figures  ] %s: %.1f %% of %.0f frames agree with the plan\n", what,
              100 * agree / frames, frames);
  return agree / frames;
}

std::vector<std::string> model_markers(const fs::path& work) {
  return nlohmann::json::parse(read_file(work / "visual" / "model.json"))["markers"];
}

double variance_kept(const fs::path& work) {
  return nlohmann::json::parse(read_file(work / "visual" / "summary.json"))["pca"]["variance_kept"];
}

// `corpus stats --json` without the lines that name the corpus.
nlohmann::json stats(const fs::path& corpus, const fs::path& json) {
  lasyn("corpus stats " + corpus.string() + " --json " + json.string());
  nlohmann::json s = nlohmann::json::parse(read_file(json));
  s.erase("corpus");  // its name, subject and place
  return s;
}

class RawMocapPipeline : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir("raw_mocap_pipeline");
    const fs::path d = dir_->path();
    lasyn("corpus --out " + (d / "original").string() + " --utterances 30");
    lasyn("corpus --as-mocap c3d --out " + (d / "raw").string() + " --utterances 30");
    import(d / "raw", d / "imported");
    import_own_markers(d / "raw", d / "own-markers");
    for (const char* corpus : {"original", "imported", "own-markers"}) {
      lasyn("prepare --modality visual --corpus " + (d / corpus).string() + " --work " +
            (d / (std::string(corpus) + "-work")).string());
    }
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path dir() { return dir_->path(); }

  static ScratchDir* dir_;
};
ScratchDir* RawMocapPipeline::dir_ = nullptr;

TEST_F(RawMocapPipeline, TranscriptionsOfTheImportAgreeWithThePlannedClasses) {
  EXPECT_GE(agreement(dir() / "raw", dir() / "imported-work", "imported raw C3D"), 0.97);
}

// The corpus's own marker set goes through prepare as the template's does: the PCA runs on its
// 90 dimensions, the model names its 30 markers, own ones included, and the classes agree.
TEST_F(RawMocapPipeline, ACorpussOwnMarkerSetIsPreparedLikeTheTemplates) {
  EXPECT_GE(agreement(dir() / "raw", dir() / "own-markers-work", "own marker set (30)"), 0.97);
  const std::vector<std::string> markers = model_markers(dir() / "own-markers-work");
  ASSERT_EQ(markers.size(), 30u);
  for (const std::string& dropped : kDroppedTemplate)
    EXPECT_EQ(std::count(markers.begin(), markers.end(), dropped), 0) << dropped;
  EXPECT_EQ(markers[27], "Face:LeftJaw");
  EXPECT_EQ(markers[29], "Face:RightNasolabial");
  const nlohmann::json model =
      nlohmann::json::parse(read_file(dir() / "own-markers-work" / "visual" / "model.json"));
  EXPECT_EQ(model["neutral"].size(), 90u);
  EXPECT_EQ(model["pca"]["eigenvalues"].size(), 90u);
  std::printf("[ figures  ] own marker set: PCA(4) keeps %.2f %% of the variance\n",
              100 * variance_kept(dir() / "own-markers-work"));
}

TEST_F(RawMocapPipeline, PcaKeepsTheOriginalsVariance) {
  const double original = variance_kept(dir() / "original-work");
  const double imported = variance_kept(dir() / "imported-work");
  std::printf(
      "[ figures  ] PCA(4) keeps %.2f %% of the original's variance, %.2f %% of the import's\n",
      100 * original, 100 * imported);
  EXPECT_NEAR(imported, original, 0.005);
}

TEST_F(RawMocapPipeline, CorpusStatsCountAndTimeTheImportAsTheOriginal) {
  const nlohmann::json original = stats(dir() / "original", dir() / "original-stats.json");
  const nlohmann::json imported = stats(dir() / "imported", dir() / "imported-stats.json");
  for (const char* key : {"utterances", "silent_utterances", "visual_seconds", "audible_seconds",
                          "phones", "bouts", "syllables", "duration_mismatches"}) {
    ASSERT_TRUE(original.contains(key)) << key;
    EXPECT_EQ(imported[key], original[key]) << key;
  }
  EXPECT_EQ(imported["utterances"], 30);
}

// A marker BVH (world space, markers as joints, no gaps) comes back as the head-frame markers
// it was made from, within the demo's own marker noise (the head frame is refitted on noisy
// skull markers). BVH says nothing of its units: read as centimetres, the export's millimetres
// make a head ten times too big, which is an error, not a corpus.
TEST_F(RawMocapPipeline, AMarkerBvhExportImportsToItsOriginalMarkers) {
  const fs::path raw = dir() / "raw-bvh", corpus = dir() / "from-bvh";
  lasyn("corpus --as-mocap bvh --out " + raw.string() + " --utterances 3");
  testing_support::expect_one_line_error(
      testing_support::run_command(lasyn_command(import_arguments(raw, corpus))),
      "the skull markers spread 10 times as far as a head's");
  EXPECT_FALSE(fs::exists(corpus));
  import(raw, corpus, " --units mm");
  double squares = 0, count = 0;
  for (const char* name : {"laugh_001", "laugh_002", "laugh_003"}) {
    const FaceMotion original =
        read_face_motion(raw / "truth" / "bvh" / (std::string(name) + ".bvh"));
    const FaceMotion imported = read_face_motion(corpus / "bvh" / (std::string(name) + ".bvh"));
    ASSERT_EQ(imported.frames(), original.frames()) << name;
    squares += (imported.markers - original.markers).squaredNorm();
    count += static_cast<double>(original.markers.size());
  }
  const double rms = std::sqrt(squares / count);
  std::printf("[ figures  ] marker BVH imported: markers RMS %.3f cm from the originals\n", rms);
  EXPECT_LT(rms, 0.1);
}

// The template markers a corpus lacks are filled in for the avatar from the markers it has:
// dropping three of the demo's (an inner-brow's neighbour on each side and a cheek) and
// renaming three others, the filled markers' offsets are measured against the ones the three
// real markers give, over the 30 original laughs, on the template as the avatar's layout.
TEST_F(RawMocapPipeline, TheAvatarFillsTheTemplateMarkersACorpusLacks) {
  std::vector<int> carried;
  std::vector<std::string> names;
  for (int m = 0; m < kMarkerCount; ++m) {
    const std::string name(marker_set()[m].name);
    if (std::find(kDroppedTemplate.begin(), kDroppedTemplate.end(), name) != kDroppedTemplate.end())
      continue;
    const bool own =
        std::find(kOwnTemplate.begin(), kOwnTemplate.end(), name) != kOwnTemplate.end();
    carried.push_back(m);
    names.push_back(own ? "Own:" + name : name);
  }
  const auto column_points = [](const Eigen::MatrixXd& markers, Eigen::Index f,
                                const std::vector<int>& which) {
    Eigen::Matrix3Xd p(3, static_cast<Eigen::Index>(which.size()));
    for (std::size_t i = 0; i < which.size(); ++i)
      p.col(static_cast<Eigen::Index>(i)) = markers.row(f).segment<3>(3 * which[i]).transpose();
    return p;
  };
  std::vector<int> all(kMarkerCount);
  std::iota(all.begin(), all.end(), 0);
  std::map<std::string, std::pair<double, double>> by_marker;  // squared error, squared motion
  double count = 0;
  for (const auto& entry : fs::directory_iterator(dir() / "original" / "bvh")) {
    const FaceMotion m = read_face_motion(entry.path());
    const Eigen::Matrix3Xd full_neutral = column_points(m.markers, 0, all);
    const Eigen::Matrix3Xd neutral = column_points(m.markers, 0, carried);
    const MarkerBinding full(template_layout(), full_neutral, template_layout().rest);
    const MarkerBinding part(marker_layout(names, neutral), neutral, template_layout().rest);
    for (Eigen::Index f = 0; f < m.markers.rows(); f += 5) {
      const Eigen::Matrix3Xd truth = full.offsets(column_points(m.markers, f, all));
      const Eigen::Matrix3Xd filled = part.offsets(column_points(m.markers, f, carried));
      for (const std::string& name : kDroppedTemplate) {
        const int t = *marker_index(name);
        by_marker[name].first += (filled.col(t) - truth.col(t)).squaredNorm();
        by_marker[name].second += truth.col(t).squaredNorm();
      }
      ++count;
    }
  }
  // Pooled, the filled markers must be much nearer their real offsets than standing still. Marker
  // by marker it is the cheek, which the smile moves, that counts: the mid-brows barely move in
  // these laughs, and their 0.03 cm of noise per coordinate is most of what they do.
  double error = 0, motion = 0;
  for (const auto& [name, squares] : by_marker) {
    std::printf(
        "[ figures  ] filled-in %s: %.3f cm RMS from the real one, which moves %.3f cm "
        "RMS\n",
        name.c_str(), std::sqrt(squares.first / count), std::sqrt(squares.second / count));
    error += squares.first, motion += squares.second;
  }
  EXPECT_LT(std::sqrt(error), 0.6 * std::sqrt(motion));
  EXPECT_LT(by_marker["CHEEK_R"].first, 0.25 * by_marker["CHEEK_R"].second);
}

// With the corpus's own marker set, too: synthesis writes its markers, and the avatar, bound to
// them, performs them in the stimuli.
TEST_F(RawMocapPipeline, TheWholePipelineRunsOnAnImportedCorpusElsewhere) {
  const fs::path raw = dir() / "raw-small", corpus = dir() / "elsewhere" / "imported";
  lasyn("corpus --as-mocap trc --out " + raw.string() + " --utterances 8");
  import_own_markers(raw, corpus);
  const fs::path out = dir() / "run";
  lasyn("run --quick --corpus " + corpus.string() + " --out " + out.string());
  EXPECT_TRUE(fs::is_regular_file(out / "report.html"));
  EXPECT_TRUE(fs::is_regular_file(out / "stimuli" / "manifest.json"));
  EXPECT_FALSE(fs::exists(out / "corpus"));  // the corpus stayed where it is
  EXPECT_EQ(model_markers(out / "work").size(), 30u);
  const FaceMotion synthesized =
      read_face_motion(out / "work" / "synth" / "visual" / "laugh_001.bvh");
  EXPECT_EQ(synthesized.layout.names, model_markers(out / "work"));
  EXPECT_TRUE(fs::is_regular_file(out / "stimuli" / "C3" / "laugh_001.mp4"));
}

}  // namespace
}  // namespace lasyn
