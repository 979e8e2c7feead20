// `lasyn prepare` on the full demo corpus, scored against what is known: the generator's ground
// truth, numpy's eigendecomposition of the dumped PCA input, and scikit-learn's GMM on the
// dumped features.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <numeric>
#include <set>
#include <sstream>

#include "core/files.hpp"
#include "corpus/demo/laugh_face.hpp"
#include "face/face_bvh.hpp"
#include "face/head_pose_features.hpp"
#include "formats/corpus_manifest.hpp"
#include "formats/htk_label.hpp"
#include "formats/htk_parameters.hpp"
#include "formats/visual_model.hpp"
#include "tests/support/command.hpp"
#include "tests/support/lasyn_program.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {

namespace fs = std::filesystem;
using testing_support::lasyn_command;
using testing_support::missing_python_modules;
using testing_support::oracle_missing;
using testing_support::run_command;
using testing_support::ScratchDir;

constexpr const char* kPython = "/usr/bin/python3";

class PrepareDemo : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir("prepare_demo");
    const auto corpus = run_command(lasyn_command("corpus --out " + corpus_dir().string()));
    ASSERT_EQ(corpus.exit_code, 0) << corpus.err;
    const auto prepare = run_command(
        lasyn_command("prepare --modality visual --corpus " + corpus_dir().string() + " --work " +
                      work_dir().string() + " --dump " + dump_dir().string()));
    ASSERT_EQ(prepare.exit_code, 0) << prepare.err;
    report_ = new std::string(prepare.out);
    summary_ = new nlohmann::json(nlohmann::json::parse(read_file(visual() / "summary.json")));
  }
  static void TearDownTestSuite() {
    delete summary_;
    delete report_;
    delete dir_;
  }

  static fs::path corpus_dir() { return dir_->path() / "corpus"; }
  static fs::path work_dir() { return dir_->path() / "work"; }
  static fs::path dump_dir() { return dir_->path() / "dump"; }
  static fs::path visual() { return work_dir() / "visual"; }

  // Runs a Python script (numpy, scikit-learn) that prints one JSON object.
  static nlohmann::json python(const std::string& name, const std::string& script) {
    const fs::path file = dir_->path() / (name + ".py");
    write_file(file, script);
    const auto r = run_command(std::string(kPython) + " " + file.string() + " " +
                               dump_dir().string() + " " + visual().string());
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return nlohmann::json::parse(r.out);
  }

  static ScratchDir* dir_;
  static std::string* report_;
  static nlohmann::json* summary_;
};

ScratchDir* PrepareDemo::dir_ = nullptr;
std::string* PrepareDemo::report_ = nullptr;
nlohmann::json* PrepareDemo::summary_ = nullptr;

TEST_F(PrepareDemo, FrameLabelsAgreeWithTheGroundTruth) {
  const nlohmann::json& truth = summary_->at("truth");
  EXPECT_GE(truth.at("agreement").get<double>(), 0.90) << *report_;
  // Every class is mostly found as itself, not just the overall count.
  const auto confusion = truth.at("confusion").get<std::vector<std::vector<double>>>();
  for (int c = 0; c < 3; ++c) {
    const double row = confusion[c][0] + confusion[c][1] + confusion[c][2];
    EXPECT_GE(confusion[c][c] / row, 0.85) << "class " << c << "\n" << *report_;
  }
  EXPECT_EQ(truth.at("frames").get<std::size_t>(), summary_->at("frames").get<std::size_t>());
}

TEST_F(PrepareDemo, SegmentBoundariesFallNearTheTrueOnes) {
  const nlohmann::json& truth = summary_->at("truth");
  EXPECT_GE(truth.at("boundaries_within_100ms").get<double>(), 0.9) << *report_;
  // The generator ramps the face between classes over 0.1-0.5 s centred on each boundary, and
  // the tight neutral cluster lets go of a frame early in the ramp: offsets of a few frames
  // are expected, offsets of a ramp's length are not.
  EXPECT_LE(truth.at("boundary_offset_seconds").at("p95").get<double>(), 0.1);
  // Neither many missed nor many spurious segments.
  const double found = truth.at("found_boundaries"), expected = truth.at("reference_boundaries");
  EXPECT_NEAR(found / expected, 1.0, 0.1);
}

TEST_F(PrepareDemo, UtterancesWithFewerThanThreeClassesAreTheTrueOnes) {
  // The generator plans 61 of its 251 laughs without all three classes, as in AV-LASYN.
  std::size_t agree = 0, total = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(corpus_dir() / "truth" / "visual")) {
    std::set<std::string> classes;
    for (const Label& l : read_labels(e.path())) classes.insert(l.name);
    std::set<std::string> found;
    for (const Label& l : read_labels(visual() / "lab" / e.path().filename())) {
      found.insert(l.name);
    }
    agree += (classes.size() == 3) == (found.size() == 3);
    ++total;
  }
  EXPECT_EQ(total, 251u);
  EXPECT_GE(static_cast<double>(agree) / total, 0.95);
  EXPECT_NEAR(summary_->at("left_out_of_training").size(), 61.0, 6.0);
}

TEST_F(PrepareDemo, PcaAgreesWithNumpy) {
  if (oracle_missing(missing_python_modules({"numpy"}))) return;
  const nlohmann::json numpy = python("pca", R"(
import json, sys, numpy
x = numpy.load(sys.argv[1] + '/deformations.npy')
model = json.load(open(sys.argv[2] + '/model.json'))
centred = x - x.mean(axis=0)
values, vectors = numpy.linalg.eigh(centred.T @ centred / x.shape[0])
order = numpy.argsort(values)[::-1]
values, vectors = values[order], vectors[:, order]
ours = numpy.array(model['pca']['basis'])
rmse = [float(numpy.sqrt(numpy.mean((centred - centred @ vectors[:, :k] @ vectors[:, :k].T) ** 2)))
        for k in range(1, 16)]
features = numpy.load(sys.argv[1] + '/features.npy')
print(json.dumps({'eigenvalues': values.tolist(),
                  'abs_cos': numpy.abs(numpy.sum(vectors[:, :ours.shape[1]] * ours, axis=0)).tolist(),
                  'mean_gap': float(numpy.abs(x.mean(axis=0) - model['pca']['mean']).max()),
                  'features_gap': float(numpy.abs(centred @ ours - features).max()),
                  'rmse': rmse}))
)");
  const VisualModel model = read_visual_model(visual() / "model.json");
  const auto eigenvalues = numpy.at("eigenvalues").get<std::vector<double>>();
  ASSERT_EQ(eigenvalues.size(), 99u);
  for (int i = 0; i < 15; ++i) {
    EXPECT_NEAR(model.pca_eigenvalues[i], eigenvalues[i], 1e-6 * eigenvalues[i]) << i;
  }
  for (int i = 0; i < 99; ++i) {
    EXPECT_NEAR(model.pca_eigenvalues[i], eigenvalues[i], 1e-9 * eigenvalues[0]) << i;
  }
  for (const double c : numpy.at("abs_cos")) EXPECT_NEAR(c, 1.0, 1e-9);
  EXPECT_LT(numpy.at("mean_gap").get<double>(), 1e-12);
  EXPECT_LT(numpy.at("features_gap").get<double>(), 1e-9);
  const auto rmse = numpy.at("rmse").get<std::vector<double>>();
  const auto ours = summary_->at("pca").at("rmse_cm").get<std::vector<double>>();
  ASSERT_EQ(ours.size(), 15u);
  for (int k = 0; k < 15; ++k) {
    EXPECT_NEAR(ours[k], rmse[k], 1e-6 * rmse[k]) << k + 1;
    if (k > 0) {
      EXPECT_LT(ours[k], ours[k - 1]) << k + 1;
    }
  }
  // The paper keeps 4 components, which there explain more than 97% of the variance of the
  // real corpus. The demo's markers also carry white noise that no component explains (each
  // coordinate sigma = LaughFaceOptions::marker_noise_cm), so the bound is the paper's figure
  // for the rest of the variance: 0.97 (1 - N / T), N = 99 sigma^2 the noise's share of the
  // total variance T (the sum of numpy's eigenvalues). Measured: 96.6 % kept, bound 94.6 %.
  EXPECT_EQ(model.components(), 4);
  const double sigma = LaughFaceOptions{}.marker_noise_cm;
  const double total = std::accumulate(eigenvalues.begin(), eigenvalues.end(), 0.0);
  const double bound = 0.97 * (1 - 99 * sigma * sigma / total);
  const double kept = summary_->at("pca").at("variance_kept").get<double>();
  std::printf(
      "PCA: 4 components keep %.2f%% of the variance; the paper's 97%% less the noise: "
      "%.2f%%\n",
      100 * kept, 100 * bound);
  EXPECT_GT(kept, bound);
}

TEST_F(PrepareDemo, GmmIsAtLeastAsLikelyAsScikitLearns) {
  if (oracle_missing(missing_python_modules({"numpy", "sklearn"}))) return;
  const nlohmann::json sklearn = python("gmm", R"(
import json, sys, numpy
from sklearn.mixture import GaussianMixture
x = numpy.load(sys.argv[1] + '/features.npy')
scores = []
for seed in range(4):
    g = GaussianMixture(3, covariance_type='full', random_state=seed, init_params='k-means++',
                        tol=1e-7, max_iter=1000, reg_covar=1e-9).fit(x)
    scores.append(float(g.score(x)))
model = json.load(open(sys.argv[2] + '/model.json'))['gmm']
ours = GaussianMixture(3, covariance_type='full')
ours.weights_ = numpy.array(model['weights'])
ours.means_ = numpy.array(model['means'])
ours.covariances_ = numpy.array(model['covariances'])
ours.precisions_cholesky_ = numpy.array([numpy.linalg.cholesky(numpy.linalg.inv(c))
                                         for c in ours.covariances_])
print(json.dumps({'scores': scores, 'ours': float(ours.score(x))}))
)");
  const double ours = summary_->at("gmm").at("mean_log_likelihood");
  const auto scores = sklearn.at("scores").get<std::vector<double>>();
  EXPECT_GE(ours, *std::max_element(scores.begin(), scores.end()) - 1e-6) << sklearn.dump();
  // scikit-learn evaluates our model's likelihood to the same value.
  EXPECT_NEAR(sklearn.at("ours").get<double>(), ours, 1e-9 * std::abs(ours));
}

TEST_F(PrepareDemo, EmNeverLowersTheLikelihood) {
  const std::string csv = read_file(visual() / "gmm_log_likelihood.csv");
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  double previous = -INFINITY;
  int iterations = 0;
  while (std::getline(lines, line)) {
    const double value = std::stod(line.substr(line.find(',') + 1));
    EXPECT_GE(value, previous - 1e-12 * std::abs(value)) << line;
    previous = value;
    ++iterations;
  }
  EXPECT_GT(iterations, 2);
  EXPECT_DOUBLE_EQ(previous, summary_->at("gmm").at("mean_log_likelihood").get<double>());
}

TEST_F(PrepareDemo, ObservationsGoBackToTheMarkersAndHeadPose) {
  const VisualModel model = read_visual_model(visual() / "model.json");
  const int k = model.components();
  const std::vector<double> rmse = summary_->at("pca").at("rmse_cm");
  for (const std::string name : {"laugh_001", "laugh_128", "laugh_251"}) {
    const FaceMotion motion = read_face_motion(corpus_dir() / "bvh" / (name + ".bvh"));
    const HtkParameters cmp = read_htk_parameters(visual() / "cmp" / (name + ".cmp"));
    ASSERT_EQ(cmp.dimension, 3 * (k + 6));
    ASSERT_EQ(cmp.frames(), motion.frames());
    EXPECT_EQ(cmp.sample_period, 100000);
    double squared = 0, rotation_gap = 0, translation_gap = 0;
    for (std::size_t t = 0; t < cmp.frames(); ++t) {
      const float* row = &cmp.data[t * cmp.dimension];
      Eigen::VectorXd scores(k);
      for (int j = 0; j < k; ++j) scores[j] = row[j];
      const Eigen::VectorXd face = model.neutral + model.pca_mean + model.pca_basis * scores;
      squared += (face - motion.markers.row(t).transpose()).squaredNorm();
      HeadPoseVector head;
      for (int j = 0; j < 6; ++j) head[j] = row[3 * k + j];
      const HeadPose pose = head_pose_from_features(head, model.head_reference);
      translation_gap =
          std::max(translation_gap, (pose.translation - motion.head[t].translation).norm());
      rotation_gap = std::max(
          rotation_gap,
          Eigen::AngleAxisd(pose.rotation().transpose() * motion.head[t].rotation()).angle());
    }
    const double utterance_rmse = std::sqrt(squared / (99.0 * cmp.frames()));
    EXPECT_LT(utterance_rmse, 3 * rmse[k - 1]) << name;
    // The cmp holds float32: a few 1e-6 relative.
    EXPECT_LT(translation_gap, 1e-4) << name;
    EXPECT_LT(rotation_gap * 180 / M_PI, 1e-4) << name;
  }
}

TEST_F(PrepareDemo, EveryUtteranceHasItsTranscriptionAndObservations) {
  const CorpusManifest manifest = read_corpus_manifest(corpus_dir());
  for (const CorpusUtterance& u : manifest.utterances) {
    const std::vector<Label> labels = read_labels(visual() / "lab" / (u.name + ".lab"));
    const FaceMotion motion = read_face_motion(corpus_dir() / u.bvh);
    ASSERT_FALSE(labels.empty());
    EXPECT_EQ(labels.front().start, 0);
    EXPECT_EQ(labels.back().end, to_htk_units(motion.duration())) << u.name;
    for (std::size_t i = 1; i < labels.size(); ++i) {
      EXPECT_EQ(labels[i].start, labels[i - 1].end);
      EXPECT_NE(labels[i].name, labels[i - 1].name);
      EXPECT_GE(labels[i].end - labels[i].start, to_htk_units(0.1));
    }
    EXPECT_TRUE(fs::exists(visual() / "cmp" / (u.name + ".cmp")));
  }
  for (const char* file : {"pca.csv", "utterances.csv", "pca_contribution.svg", "pca_rmse.svg",
                           "clusters.svg", "model.json"}) {
    EXPECT_GT(fs::file_size(visual() / file), 100u) << file;
  }
  EXPECT_THAT(*report_, testing::HasSubstr("against truth/visual"));
}

}  // namespace
}  // namespace lasyn
