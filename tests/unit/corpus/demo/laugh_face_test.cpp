#include "corpus/demo/laugh_face.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "face/marker_set.hpp"
#include "tests/unit/corpus/demo/laugh_plan_sketch.hpp"

namespace lasyn {
namespace {

using testing::PlanSketch;
using testing::sketch_plan;

int marker(std::string_view name) { return *marker_index(name); }

double coordinate(const FaceMotion& motion, int frame, std::string_view name, int axis) {
  return motion.markers(frame, 3 * marker(name) + axis);
}

// Vertical distance between the lips' midpoints: 2.4 cm with the mouth closed.
double lip_gap(const FaceMotion& motion, int frame) {
  return coordinate(motion, frame, "UPPER_LIP_C", 1) - coordinate(motion, frame, "LOWER_LIP_C", 1);
}

double corner_height(const FaceMotion& motion, int frame) {
  return 0.5 * (coordinate(motion, frame, "MOUTH_CORNER_L", 1) +
                coordinate(motion, frame, "MOUTH_CORNER_R", 1));
}

Eigen::RowVectorXd deformation(const FaceMotion& motion, int frame) {
  return motion.markers.row(frame) - neutral_template().transpose();
}

VisualClass class_of(const LaughPlan& plan, int frame) { return plan.class_at(frame / 100.0); }

FaceMotion synthesize(const LaughPlan& plan, std::uint64_t seed, double noise = 0.03) {
  Rng rng(seed);
  return synthesize_laugh_face(plan, rng, LaughFaceOptions{noise});
}

LaughPlan neutral_plan(double duration) {
  LaughPlan plan;
  plan.name = "neutral";
  plan.duration = duration;
  plan.smile = 0.8;
  plan.visual.push_back({VisualClass::N, 0.0, duration});
  return plan;
}

// The sketches the class-structure tests run on: every kind of utterance and visual sequence
// plan_laugh produces, including a laugh without a smile before it (N-L) and one whose two
// bouts are separated by a closed-mouth smile.
std::vector<LaughPlan> sketches() {
  std::vector<LaughPlan> plans;
  plans.push_back(sketch_plan({}));
  PlanSketch two_bouts;
  two_bouts.bout_syllables = {9, 5};
  two_bouts.pause = 1.1;
  plans.push_back(sketch_plan(two_bouts));
  PlanSketch no_neutral;
  no_neutral.neutral_before = no_neutral.neutral_after = 0;
  no_neutral.bout_syllables = {6, 7};
  no_neutral.pause = 0.5;
  no_neutral.rate = 4.2;
  plans.push_back(sketch_plan(no_neutral));
  PlanSketch smile_only;
  smile_only.bout_syllables = {};
  smile_only.smile_before = 3.0;
  smile_only.smile = 0.5;
  plans.push_back(sketch_plan(smile_only));
  PlanSketch sudden;
  sudden.smile_before = 0;
  sudden.bout_syllables = {12};
  sudden.rate = 5.8;
  sudden.smile = 0.7;
  plans.push_back(sketch_plan(sudden));
  return plans;
}

std::array<double, 3> class_rms(const LaughPlan& plan, const FaceMotion& motion) {
  std::array<double, 3> sum{}, count{};
  for (int i = 0; i < static_cast<int>(motion.frames()); ++i) {
    const int c = static_cast<int>(class_of(plan, i));
    sum[c] += deformation(motion, i).squaredNorm() / (3.0 * kMarkerCount);
    count[c] += 1;
  }
  std::array<double, 3> rms{};
  for (int c = 0; c < 3; ++c) rms[c] = count[c] > 0 ? std::sqrt(sum[c] / count[c]) : 0.0;
  return rms;
}

struct Utterance {
  const LaughPlan* plan;
  const FaceMotion* motion;
};

// Nearest class mean, the means taken from the plan's own segments (pooled over `utterances`):
// a stand-in for the GMM the prepare stage clusters with. Returns the labels per utterance.
std::vector<std::vector<VisualClass>> nearest_mean_labels(
    const std::vector<Utterance>& utterances) {
  std::array<Eigen::RowVectorXd, 3> mean;
  std::array<double, 3> count{};
  for (auto& m : mean) m = Eigen::RowVectorXd::Zero(3 * kMarkerCount);
  for (const Utterance& u : utterances) {
    for (int i = 0; i < static_cast<int>(u.motion->frames()); ++i) {
      const int c = static_cast<int>(class_of(*u.plan, i));
      mean[c] += deformation(*u.motion, i);
      count[c] += 1;
    }
  }
  for (int c = 0; c < 3; ++c) mean[c] /= std::max(1.0, count[c]);
  std::vector<std::vector<VisualClass>> labels;
  for (const Utterance& u : utterances) {
    labels.emplace_back();
    for (int i = 0; i < static_cast<int>(u.motion->frames()); ++i) {
      const Eigen::RowVectorXd d = deformation(*u.motion, i);
      int best = -1;
      for (int c = 0; c < 3; ++c) {
        if (count[c] == 0) continue;
        if (best < 0 || (d - mean[c]).squaredNorm() < (d - mean[best]).squaredNorm()) best = c;
      }
      labels.back().push_back(static_cast<VisualClass>(best));
    }
  }
  return labels;
}

double agreement(const std::vector<Utterance>& utterances,
                 const std::vector<std::vector<VisualClass>>& labels) {
  double agree = 0, total = 0;
  for (std::size_t k = 0; k < utterances.size(); ++k) {
    for (std::size_t i = 0; i < labels[k].size(); ++i) {
      agree += labels[k][i] == class_of(*utterances[k].plan, static_cast<int>(i));
      total += 1;
    }
  }
  return agree / total;
}

// The share of the plan's class boundaries that the labels reproduce within `tolerance`
// seconds: a change between the same two classes.
double boundaries_found(const LaughPlan& plan, const std::vector<VisualClass>& labels,
                        double tolerance) {
  int found = 0, total = 0;
  for (std::size_t k = 1; k < plan.visual.size(); ++k) {
    const double b = plan.visual[k].start;
    bool hit = false;
    for (std::size_t i = 1; i < labels.size(); ++i) {
      if (std::abs(i / 100.0 - b) > tolerance + 1e-9) continue;
      hit |= labels[i - 1] == plan.visual[k - 1].visual_class &&
             labels[i] == plan.visual[k].visual_class;
    }
    found += hit;
    ++total;
  }
  return total > 0 ? static_cast<double>(found) / total : 1.0;
}

TEST(LaughFace, FrameCountIsTheRoundedDuration) {
  for (double duration : {0.0, 0.01, 0.004, 2.0, 3.005, 7.37, 12.994}) {
    const FaceMotion motion = synthesize(neutral_plan(duration), 1);
    const auto expected = static_cast<std::size_t>(std::lround(duration * 100));
    EXPECT_EQ(motion.frames(), expected) << duration;
    EXPECT_EQ(static_cast<std::size_t>(motion.markers.rows()), expected);
    EXPECT_EQ(motion.markers.cols(), 99);
    EXPECT_DOUBLE_EQ(motion.frame_rate, 100.0);
  }
  const LaughPlan plan = sketch_plan({});
  EXPECT_EQ(synthesize(plan, 2).frames(),
            static_cast<std::size_t>(std::lround(plan.duration * 100)));
}

TEST(LaughFace, IsDeterministicAndConsumesOneDraw) {
  const LaughPlan plan = sketch_plan({});
  const FaceMotion a = synthesize(plan, 42), b = synthesize(plan, 42), c = synthesize(plan, 43);
  EXPECT_EQ(a.markers, b.markers);
  for (std::size_t i = 0; i < a.frames(); ++i) {
    ASSERT_EQ(a.head[i].translation, b.head[i].translation);
    ASSERT_EQ(a.head[i].rotation_deg, b.head[i].rotation_deg);
  }
  EXPECT_GT((a.markers - c.markers).cwiseAbs().maxCoeff(), 0.01);

  Rng used(5), reference(5);
  synthesize_laugh_face(plan, used);
  reference.next_u64();
  EXPECT_EQ(used.next_u64(), reference.next_u64());
}

TEST(LaughFace, NoiseIsTheRequestedIndependentJitter) {
  // A still face: away from the eyes and brows (blinks, brow raises) markers move by noise alone,
  // so frame-to-frame differences have a standard deviation of sqrt(2) sigma.
  const LaughPlan plan = neutral_plan(30.0);
  std::vector<int> still;
  for (int m = 0; m < kMarkerCount; ++m) {
    const FaceRegion r = marker_set()[m].region;
    if (r != FaceRegion::Brow && r != FaceRegion::UnderEye) still.push_back(m);
  }
  for (double sigma : {0.02, 0.03, 0.04}) {
    const FaceMotion motion = synthesize(plan, 11, sigma);
    double sum = 0, sum2 = 0, n = 0;
    for (std::size_t i = 1; i < motion.frames(); ++i) {
      for (int m : still) {
        for (int d = 0; d < 3; ++d) {
          const double diff = motion.markers(i, 3 * m + d) - motion.markers(i - 1, 3 * m + d);
          sum += diff;
          sum2 += diff * diff;
          n += 1;
        }
      }
    }
    const double sd = std::sqrt(sum2 / n - (sum / n) * (sum / n));
    std::printf(
        "[ figures  ] noise sigma %.3f cm: frame-difference sd %.5f cm = %.4f sqrt(2) sigma\n",
        sigma, sd, sd / (std::sqrt(2.0) * sigma));
    EXPECT_NEAR(sd / (std::sqrt(2.0) * sigma), 1.0, 0.02) << sigma;
  }
}

TEST(LaughFace, NeutralFaceIsTheTemplateSlightlyDisplacedPerUtterance) {
  const LaughPlan plan = neutral_plan(5.0);
  const FaceMotion a = synthesize(plan, 3, 0.0), b = synthesize(plan, 4, 0.0);
  const int mouth = marker("LOWER_LIP_C"), forehead = marker("FOREHEAD_C");
  double offset2 = 0, n = 0;
  for (int m = 0; m < kMarkerCount; ++m) {
    if (marker_set()[m].stable || marker_set()[m].region == FaceRegion::Brow ||
        marker_set()[m].region == FaceRegion::UnderEye) {
      continue;
    }
    offset2 += deformation(a, 0).segment<3>(3 * m).squaredNorm();
    n += 3;
  }
  const double rms = std::sqrt(offset2 / n);
  EXPECT_GT(rms, 0.01);
  EXPECT_LT(rms, 0.04);
  EXPECT_GT(std::abs(a.markers(0, 3 * mouth + 1) - b.markers(0, 3 * mouth + 1)), 1e-4);
  EXPECT_EQ(a.markers(0, 3 * forehead + 1), neutral_template()[3 * forehead + 1]);
}

TEST(LaughFace, MotionIsFinite) {
  std::vector<LaughPlan> plans = sketches();
  Rng rng(9);
  for (int k = 0; k < 6; ++k) {
    Rng utterance = rng.fork(k);
    plans.push_back(plan_laugh("p", static_cast<UtteranceKind>(k % 3), utterance));
  }
  for (const LaughPlan& plan : plans) {
    const FaceMotion motion = synthesize(plan, 21);
    EXPECT_TRUE(motion.markers.allFinite());
    for (const HeadPose& pose : motion.head) {
      ASSERT_TRUE(pose.translation.allFinite() && pose.rotation_deg.allFinite());
    }
  }
}

TEST(LaughFace, HeadPoseIsSmoothAndNearTheSeat) {
  double max_turn = 0, max_move = 0;
  for (const LaughPlan& plan : sketches()) {
    const FaceMotion motion = synthesize(plan, 8);
    for (std::size_t i = 0; i < motion.frames(); ++i) {
      EXPECT_LT((motion.head[i].translation - Eigen::Vector3d(0, 160, 0)).norm(), 8.0);
      EXPECT_LT(motion.head[i].rotation_deg.cwiseAbs().maxCoeff(), 20.0);
      if (i == 0) continue;
      max_turn = std::max(
          max_turn,
          (motion.head[i].rotation_deg - motion.head[i - 1].rotation_deg).cwiseAbs().maxCoeff());
      max_move = std::max(
          max_move,
          (motion.head[i].translation - motion.head[i - 1].translation).cwiseAbs().maxCoeff());
    }
  }
  std::printf("[ figures  ] head: max per-frame rotation change %.3f deg, translation %.4f cm\n",
              max_turn, max_move);
  EXPECT_LT(max_turn, 1.2);
  EXPECT_LT(max_move, 0.15);
}

TEST(LaughFace, DeformationGrowsFromNeutralToSmileToLaugh) {
  const LaughPlan plan = sketch_plan({});
  for (double noise : {0.0, 0.03}) {
    const std::array<double, 3> rms = class_rms(plan, synthesize(plan, 5, noise));
    std::printf("[ figures  ] noise %.2f: RMS deformation N %.4f B %.4f L %.4f cm\n", noise, rms[0],
                rms[1], rms[2]);
    EXPECT_GT(rms[1], 2.5 * rms[0]);
    EXPECT_GT(rms[2], 1.8 * rms[1]);
    EXPECT_LT(rms[0], 0.06);
  }
}

TEST(LaughFace, MouthStaysClosedInSmileAndOpensInLaughter) {
  const LaughPlan plan = sketch_plan({});
  const FaceMotion motion = synthesize(plan, 6, 0.0);
  const double closed = neutral_template()[3 * marker("UPPER_LIP_C") + 1] -
                        neutral_template()[3 * marker("LOWER_LIP_C") + 1];
  const double rest_corner = 0.5 * (neutral_template()[3 * marker("MOUTH_CORNER_L") + 1] +
                                    neutral_template()[3 * marker("MOUTH_CORNER_R") + 1]);
  const double rest_cheek = neutral_template()[3 * marker("CHEEK_L") + 1];
  double min_open = 1e9, mean_open = 0, n_open = 0, laugh_corner = 0, laugh_cheek = 0;
  for (std::size_t i = 0; i < motion.frames(); ++i) {
    const int f = static_cast<int>(i);
    const double t = f / 100.0;
    const VisualClass c = class_of(plan, f);
    // Away from the ramps: 0.3 s inside each segment.
    if (plan.class_at(t - 0.3) != c || plan.class_at(t + 0.3) != c) continue;
    if (c == VisualClass::B) {
      EXPECT_LT(std::abs(lip_gap(motion, f) - closed), 0.2) << t;
      EXPECT_GT(corner_height(motion, f) - rest_corner, 0.3) << t;
    } else if (c == VisualClass::L) {
      min_open = std::min(min_open, lip_gap(motion, f) - closed);
      mean_open += lip_gap(motion, f) - closed;
      laugh_corner += corner_height(motion, f) - rest_corner;
      laugh_cheek += coordinate(motion, f, "CHEEK_L", 1) - rest_cheek;
      n_open += 1;
    } else {
      EXPECT_LT(std::abs(corner_height(motion, f) - rest_corner), 0.12) << t;
    }
  }
  std::printf("[ figures  ] lip gap above closed in L: min %.3f mean %.3f cm\n", min_open,
              mean_open / n_open);
  EXPECT_GT(min_open, 0.7);
  EXPECT_GT(mean_open / n_open, 1.0);
  // The open mouth still smiles: the jaw takes the corners down less than the smile lifts them,
  // and the cheeks stay up.
  EXPECT_GT(laugh_corner / n_open, 0.05);
  EXPECT_GT(laugh_cheek / n_open, 0.3);
}

TEST(LaughFace, JawPulsesPeakOnTheSyllableNuclei) {
  PlanSketch sketch;
  sketch.bout_syllables = {10, 6};
  sketch.pause = 0.5;
  const LaughPlan plan = sketch_plan(sketch);
  const FaceMotion motion = synthesize(plan, 7, 0.0);
  // Maxima standing at least 0.05 cm above the lowest point within 100 ms on both sides: the
  // mouth opening again, not a ripple of its slow waver.
  std::vector<double> peaks;
  const int frames = static_cast<int>(motion.frames());
  for (int i = 10; i + 10 < frames; ++i) {
    const double g = lip_gap(motion, i);
    if (!(g > lip_gap(motion, i - 1) && g >= lip_gap(motion, i + 1))) continue;
    double left = g, right = g;
    for (int k = 1; k <= 10; ++k) {
      left = std::min(left, lip_gap(motion, i - k));
      right = std::min(right, lip_gap(motion, i + k));
    }
    if (g - std::max(left, right) >= 0.05) peaks.push_back(i / 100.0);
  }
  int hits = 0;
  for (const PlannedSyllable& s : plan.syllables) {
    const double centre = 0.5 * (s.nucleus_start + s.nucleus_end);
    hits += std::any_of(peaks.begin(), peaks.end(),
                        [&](double p) { return std::abs(p - centre) <= 0.06 + 1e-9; });
  }
  std::printf("[ figures  ] lip-gap maxima within 60 ms of %d of %zu nuclei\n", hits,
              plan.syllables.size());
  EXPECT_GE(hits, static_cast<int>(0.9 * plan.syllables.size()));
  // And while the syllables sound, no more maxima than syllables: the pulses are the syllables'.
  for (const PlannedBout& bout : plan.bouts) {
    const double from = plan.syllables[bout.first_syllable].start;
    const double to = plan.syllables[bout.first_syllable + bout.syllable_count - 1].end;
    EXPECT_EQ(
        std::count_if(peaks.begin(), peaks.end(), [&](double p) { return p >= from && p <= to; }),
        bout.syllable_count);
  }
}

TEST(LaughFace, NearestClassMeanRecoversThePlannedClasses) {
  const std::vector<LaughPlan> plans = sketches();
  for (double noise : {0.0, 0.03}) {
    for (std::size_t k = 0; k < plans.size(); ++k) {
      const FaceMotion motion = synthesize(plans[k], 100 + k, noise);
      const std::vector<Utterance> one{{&plans[k], &motion}};
      const auto labels = nearest_mean_labels(one);
      const double share = agreement(one, labels);
      const double found = boundaries_found(plans[k], labels[0], 0.1);
      std::printf(
          "[ figures  ] sketch %zu noise %.2f: agreement %.4f, boundaries within 100 ms %.2f\n", k,
          noise, share, found);
      // Boundaries are the GMM test's business: nearest means, blind to the classes' spreads,
      // call the first frames of a laugh bursting out of a neutral face (N-L) a smile.
      EXPECT_GE(share, 0.95) << k;
    }
  }
}

// `count` utterances as plan_corpus_kinds and plan_laugh draw them, with their motion.
std::pair<std::vector<LaughPlan>, std::vector<FaceMotion>> planned_corpus(int count,
                                                                          std::uint64_t seed) {
  Rng rng(seed);
  const std::vector<UtteranceKind> kinds = plan_corpus_kinds(count, rng);
  std::vector<LaughPlan> plans;
  std::vector<FaceMotion> motions;
  for (std::size_t k = 0; k < kinds.size(); ++k) {
    Rng plan_rng = rng.fork(k), face_rng = rng.fork(1000 + k);
    plans.push_back(plan_laugh("u" + std::to_string(k), kinds[k], plan_rng));
    motions.push_back(synthesize_laugh_face(plans.back(), face_rng));
  }
  return {std::move(plans), std::move(motions)};
}

TEST(LaughFace, PooledClassMeansSeparateAPlannedCorpus) {
  auto [plans, motions] = planned_corpus(40, 2024);
  std::vector<Utterance> utterances;
  for (std::size_t k = 0; k < plans.size(); ++k) utterances.push_back({&plans[k], &motions[k]});
  const auto labels = nearest_mean_labels(utterances);
  double found = 0;
  for (std::size_t k = 0; k < plans.size(); ++k)
    found += boundaries_found(plans[k], labels[k], 0.1);
  const double share = agreement(utterances, labels);
  std::printf(
      "[ figures  ] 40 planned utterances, pooled class means: agreement %.4f, "
      "boundaries within 100 ms %.3f\n",
      share, found / plans.size());
  EXPECT_GE(share, 0.93);
  EXPECT_GE(found / plans.size(), 0.9);
}

// The clustering of the prepare stage, written out independently: the deformations projected
// on their first four principal components, then a three-component full-covariance Gaussian
// mixture fitted by EM. EM starts from the plan's classes, so the test asks whether the planned
// classes are where the mixture's likelihood settles, and how closely.
std::vector<VisualClass> pca_gmm_labels(const Eigen::MatrixXd& deformations,
                                        const std::vector<VisualClass>& start) {
  const Eigen::RowVectorXd mean = deformations.colwise().mean();
  const Eigen::MatrixXd centred = deformations.rowwise() - mean;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> pca(centred.transpose() * centred);
  const Eigen::MatrixXd scores = centred * pca.eigenvectors().rightCols(4);
  const Eigen::Index n = scores.rows();
  Eigen::MatrixXd responsibility = Eigen::MatrixXd::Zero(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) responsibility(i, static_cast<int>(start[i])) = 1;
  for (int iteration = 0; iteration < 60; ++iteration) {
    std::array<Eigen::RowVector4d, 3> mu;
    std::array<Eigen::Matrix4d, 3> inverse;
    std::array<double, 3> log_scale{};
    for (int k = 0; k < 3; ++k) {
      const double nk = responsibility.col(k).sum();
      mu[k] = responsibility.col(k).transpose() * scores / nk;
      const Eigen::MatrixXd d = scores.rowwise() - mu[k];
      const Eigen::Matrix4d cov = d.transpose() * responsibility.col(k).asDiagonal() * d / nk +
                                  1e-8 * Eigen::Matrix4d::Identity();
      inverse[k] = cov.inverse();
      log_scale[k] = std::log(nk / n) - 0.5 * std::log(cov.determinant());
    }
    for (Eigen::Index i = 0; i < n; ++i) {
      std::array<double, 3> log_p{};
      for (int k = 0; k < 3; ++k) {
        const Eigen::RowVector4d d = scores.row(i) - mu[k];
        log_p[k] = log_scale[k] - 0.5 * d * inverse[k] * d.transpose();
      }
      const double top = *std::max_element(log_p.begin(), log_p.end());
      double sum = 0;
      for (int k = 0; k < 3; ++k) sum += responsibility(i, k) = std::exp(log_p[k] - top);
      responsibility.row(i) /= sum;
    }
  }
  std::vector<VisualClass> labels(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    Eigen::Index best;
    responsibility.row(i).maxCoeff(&best);
    labels[i] = static_cast<VisualClass>(best);
  }
  return labels;
}

TEST(LaughFace, PcaGmmClusteringRecoversThePlannedClasses) {
  // Forty utterances as plan_laugh draws them, then the hand-built sketches.
  auto [plans, motions] = planned_corpus(40, 77);
  const std::size_t planned_count = plans.size();
  for (const LaughPlan& sketch : sketches()) {
    plans.push_back(sketch);
    motions.push_back(synthesize(sketch, 300 + plans.size()));
  }
  Eigen::Index frames = 0;
  for (const FaceMotion& motion : motions) frames += static_cast<Eigen::Index>(motion.frames());
  Eigen::MatrixXd deformations(frames, 3 * kMarkerCount);
  std::vector<VisualClass> planned;
  Eigen::Index row = 0;
  for (std::size_t k = 0; k < plans.size(); ++k) {
    for (int i = 0; i < static_cast<int>(motions[k].frames()); ++i) {
      deformations.row(row++) = deformation(motions[k], i);
      planned.push_back(class_of(plans[k], i));
    }
  }
  const std::vector<VisualClass> labels = pca_gmm_labels(deformations, planned);
  double agree = 0, found = 0;
  for (std::size_t i = 0; i < labels.size(); ++i) agree += labels[i] == planned[i];
  std::size_t offset = 0;
  for (std::size_t k = 0; k < plans.size(); ++k) {
    const std::vector<VisualClass> own(labels.begin() + offset,
                                       labels.begin() + offset + motions[k].frames());
    const double share = boundaries_found(plans[k], own, 0.1);
    if (k < planned_count) {
      found += share;
    } else {
      EXPECT_EQ(share, 1.0) << "sketch " << k - planned_count;
    }
    offset += motions[k].frames();
  }
  std::printf(
      "[ figures  ] PCA(4) + GMM(3), 40 planned utterances and %zu sketches: agreement %.4f, "
      "boundaries of the planned ones within 100 ms %.3f\n",
      plans.size() - planned_count, agree / labels.size(), found / planned_count);
  EXPECT_GE(agree / labels.size(), 0.95);
  EXPECT_GE(found / planned_count, 0.95);
}

TEST(LaughFace, SmileComesBeforeTheSoundAndOutlastsIt) {
  const LaughPlan plan = sketch_plan({});
  const FaceMotion motion = synthesize(plan, 12);
  const double rest = corner_height(motion, 0);
  double peak = 0;
  for (std::size_t i = 0; i < motion.frames(); ++i) {
    peak = std::max(peak, corner_height(motion, static_cast<int>(i)) - rest);
  }
  int first = -1, last = -1;
  for (int i = 0; i < static_cast<int>(motion.frames()); ++i) {
    if (corner_height(motion, i) - rest < 0.5 * peak) continue;
    if (first < 0) first = i;
    last = i;
  }
  const double onset = plan.syllables.front().start, offset = plan.syllables.back().end;
  std::printf("[ figures  ] smile half-height from %.2f s to %.2f s; sound from %.2f s to %.2f s\n",
              first / 100.0, last / 100.0, onset, offset);
  EXPECT_LT(first / 100.0, onset - 0.3);
  EXPECT_GT(last / 100.0, offset + 1.0);
  // Where the plan says the smile begins and ends: the N-B boundaries.
  EXPECT_NEAR(first / 100.0, plan.visual[1].start, 0.1);
  EXPECT_NEAR(last / 100.0, plan.visual.back().start, 0.1);
}

TEST(LaughFace, SkullMarkersStayRigid) {
  const LaughPlan plan = sketch_plan({});
  const FaceMotion noisy = synthesize(plan, 13), bare = synthesize(plan, 13, 0.0);
  const Eigen::VectorXd rest = neutral_template();
  for (int m = 0; m < kMarkerCount; ++m) {
    if (!marker_set()[m].stable) continue;
    double sum2 = 0, n = 0, bare_max = 0;
    for (int i = 0; i < static_cast<int>(noisy.frames()); ++i) {
      if (class_of(plan, i) == VisualClass::N) continue;
      for (int d = 0; d < 3; ++d) {
        sum2 += std::pow(noisy.markers(i, 3 * m + d) - rest[3 * m + d], 2);
        n += 1;
        bare_max = std::max(bare_max, std::abs(bare.markers(i, 3 * m + d) - rest[3 * m + d]));
      }
    }
    EXPECT_LT(std::sqrt(sum2 / n), 0.035) << marker_set()[m].name;
    EXPECT_EQ(bare_max, 0.0) << marker_set()[m].name;
  }
}

TEST(LaughFace, RejectsBrokenPlans) {
  const LaughPlan good = sketch_plan({});
  const auto expect_error = [](const LaughPlan& plan, double noise = 0.03) {
    Rng rng(1);
    EXPECT_THROW(synthesize_laugh_face(plan, rng, LaughFaceOptions{noise}), Error);
  };
  LaughPlan plan = good;
  plan.duration = std::nan("");
  expect_error(plan);
  plan = good;
  plan.duration = -1;
  expect_error(plan);
  plan = good;
  plan.duration = 1e9;
  expect_error(plan);
  plan = good;
  plan.smile = std::nan("");
  expect_error(plan);
  plan = good;
  plan.visual[2].start += 0.05;
  expect_error(plan);
  plan = good;
  plan.syllables[3].intensity = -0.5;
  expect_error(plan);
  plan = good;
  plan.syllables[1].nucleus_end = plan.syllables[1].nucleus_start - 0.1;
  expect_error(plan);
  plan = good;
  plan.bouts[0].inhale_end = plan.duration + 5;
  expect_error(plan);
  expect_error(good, -0.01);
  std::string message;
  try {
    plan = good;
    plan.visual[1].end = std::nan("");
    Rng rng(1);
    synthesize_laugh_face(plan, rng);
  } catch (const Error& e) {
    message = e.what();
  }
  EXPECT_NE(message.find("laugh plan 'sketch': visual segment 1 end"), std::string::npos)
      << message;
}

}  // namespace
}  // namespace lasyn
