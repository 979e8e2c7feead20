// Embedded re-estimation: the boundary windows, an E-step whose alignment the windows force
// (so every statistic is known exactly), the M-step's floors, and segmental k-means.
#include "synth/embedded_reestimation.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "synth/segmental_kmeans.hpp"

namespace lasyn {
namespace {

const ObservationLayout kLayout = {{{"A", 2, false}, {"F", 1, true}}, 1};

ModelSet one_model_per_label(int labels) {
  ModelSet set = ModelSet::empty(kLayout, 5);
  for (int m = 0; m < labels; ++m) {
    for (int k = 0; k < 5; ++k) {
      set.pdfs[0][k].push_back({Eigen::Vector2d(m, k), Eigen::Vector2d(1, 2), 1});
      set.pdfs[1][k].push_back({Eigen::VectorXd::Constant(1, 4), Eigen::VectorXd::Ones(1), 0.5});
    }
    set.durations.push_back({Eigen::VectorXd::Constant(5, 1), Eigen::VectorXd::Ones(5)});
  }
  return set;
}

ModelRef ref(int m) { return {{std::vector<int>(5, m), std::vector<int>(5, m)}, m}; }

TEST(EmbeddedReestimation, BoundaryWindows) {
  const auto w = label_boundary_windows({0, 10}, 30, 5, 2);
  ASSERT_EQ(w.size(), 11u);
  EXPECT_EQ(w[0], (std::pair<int, int>{0, 0}));
  EXPECT_EQ(w[1], (std::pair<int, int>{0, 8}));    // 0 - 2 + 1 clamped; 10 + 2 - 4
  EXPECT_EQ(w[4], (std::pair<int, int>{2, 11}));   // 0 - 2 + 4 .. 10 + 2 - 1
  EXPECT_EQ(w[5], (std::pair<int, int>{8, 12}));   // the label boundary, +-2
  EXPECT_EQ(w[9], (std::pair<int, int>{12, 30}));  // 31 clamped to the end
  EXPECT_EQ(w[10], (std::pair<int, int>{30, 30}));
}

TEST(EmbeddedReestimation, ForcedAlignmentGivesExactStatistics) {
  // Two labels of five frames each and no margin: every state holds exactly one frame.
  TrainingUtterance utt{"u", Eigen::MatrixXd(10, 3), {0, 5}};
  for (int t = 0; t < 10; ++t) utt.frames.row(t) << t, 2 * t, t % 3 == 0 ? kUnvoicedValue : 0.5 * t;
  const ModelSet set = one_model_per_label(2);
  for (unsigned threads : {1u, 2u}) {
    const ModelSetStatistics stats = accumulate_statistics(
        set, {utt, utt}, {{ref(0), ref(1)}, {ref(0), ref(1)}}, {0, 0, threads});
    ASSERT_TRUE(stats.failed.empty());
    EXPECT_EQ(stats.frames, 20);
    for (int m = 0; m < 2; ++m)
      for (int k = 0; k < 5; ++k) {
        const int t = 5 * m + k;
        const GaussianStatistics& a = stats.pdfs[0][k][m];
        EXPECT_NEAR(a.occupancy, 2, 1e-12);
        EXPECT_NEAR(a.sum(1), 2 * 2 * t, 1e-9);
        EXPECT_NEAR(a.sum_squares(0), 2 * t * t, 1e-9);
        const GaussianStatistics& f = stats.pdfs[1][k][m];
        EXPECT_NEAR(f.occupancy + f.absent, 2, 1e-12);
        EXPECT_NEAR(f.absent, t % 3 == 0 ? 2 : 0, 1e-12);
        EXPECT_NEAR(stats.durations[m][k].sum_d, 2, 1e-12);
      }
    // The likelihood of the one segmentation: Gaussians and durations N(1; 1, 1) per state.
    double want = 0;
    for (int t = 0; t < 10; ++t) {
      const int m = t / 5, k = t % 5;
      want += -0.5 * (std::log(2 * M_PI) + (t - m) * (t - m)) -
              0.5 * (std::log(4 * M_PI) + (2 * t - k) * (2 * t - k) / 2.0) +
              (t % 3 == 0 ? std::log(0.5)
                          : std::log(0.5) - 0.5 * std::log(2 * M_PI) -
                                0.5 * (0.5 * t - 4) * (0.5 * t - 4)) -
              0.5 * std::log(2 * M_PI);
    }
    EXPECT_NEAR(stats.log_likelihood, 2 * want, 1e-9);
  }
}

TEST(EmbeddedReestimation, UnalignableUtterancesAreListed) {
  TrainingUtterance shorter{"short", Eigen::MatrixXd::Zero(7, 3), {0, 4}};
  const ModelSetStatistics stats =
      accumulate_statistics(one_model_per_label(2), {shorter}, {{ref(0), ref(1)}}, {});
  ASSERT_EQ(stats.failed.size(), 1u);
  EXPECT_NE(stats.failed[0].find("short"), std::string::npos);
  EXPECT_EQ(stats.frames, 0);
}

TEST(EmbeddedReestimation, MStepFloors) {
  GaussianStatistics g{4, 1, Eigen::Vector2d(4, 8), Eigen::Vector2d(4.04, 20)};
  const StreamPdf pdf = gaussian_from_statistics(g, Eigen::Vector2d(0.1, 0.1), 0.3, true);
  EXPECT_DOUBLE_EQ(pdf.mean(0), 1);
  EXPECT_DOUBLE_EQ(pdf.variance(0), 0.1);  // 0.01 floored
  EXPECT_NEAR(pdf.variance(1), 1, 1e-12);
  EXPECT_DOUBLE_EQ(pdf.weight, 0.7);  // 0.8 clamped to 1 - 0.3

  ModelSet set = one_model_per_label(1);
  ModelSetStatistics stats = ModelSetStatistics::zero(set);
  stats.pdfs[1][2][0].absent = 3;  // MSD: only unvoiced frames
  stats.durations[0][1] = {2, 6, 20};
  const VarianceFloors floors{{Eigen::Vector2d(1, 1), Eigen::VectorXd::Ones(1)}, 1.5, 1e-3};
  reestimate(set, stats, floors);
  EXPECT_EQ(set.pdfs[0][0][0].mean, Eigen::Vector2d(0, 0));  // never visited: kept
  EXPECT_DOUBLE_EQ(set.pdfs[1][2][0].weight, 1e-3);
  EXPECT_DOUBLE_EQ(set.pdfs[1][2][0].mean(0), 4);
  EXPECT_DOUBLE_EQ(set.durations[0].mean(1), 3);
  EXPECT_DOUBLE_EQ(set.durations[0].variance(1), 1.5);  // 10 - 9 = 1, floored
  EXPECT_DOUBLE_EQ(set.durations[0].mean(0), 1);        // never visited: kept
}

TEST(SegmentalKMeans, FindsTheStatesOfCleanSegments) {
  Rng rng(2);
  std::vector<Eigen::MatrixXd> frames;
  for (int s = 0; s < 20; ++s) {
    std::vector<int> d;
    int total = 0;
    for (int k = 0; k < 5; ++k) total += d.emplace_back(rng.integer(3, 9));
    Eigen::MatrixXd m(total, 3);
    int t = 0;
    for (int k = 0; k < 5; ++k)
      for (int f = 0; f < d[k]; ++f, ++t)
        m.row(t) << rng.normal(4 * k, 0.3), rng.normal(-k, 0.3), 5 + k;
    frames.push_back(m);
  }
  std::vector<SegmentRef> segments;
  for (const auto& m : frames) segments.push_back({&m, 0, static_cast<int>(m.rows())});
  segments.push_back({&frames[0], 0, 4});  // too short for five states: not used
  const VarianceFloors floors{
      {Eigen::Vector2d::Constant(1e-3), Eigen::VectorXd::Constant(1, 1e-3)}, 0.1, 1e-4};
  const UnitInitialisation init = initialise_unit(kLayout, 5, segments, floors);
  EXPECT_EQ(init.segments, 20);
  for (std::size_t i = 1; i < init.log_likelihood.size(); ++i)
    EXPECT_GE(init.log_likelihood[i], init.log_likelihood[i - 1] - 1e-12);
  for (int k = 0; k < 5; ++k) {
    EXPECT_NEAR(init.pdfs[0][k].mean(0), 4 * k, 0.1) << k;
    EXPECT_NEAR(init.pdfs[0][k].mean(1), -k, 0.1) << k;
    EXPECT_NEAR(init.duration.mean(k), 6, 1.0) << k;
    EXPECT_DOUBLE_EQ(init.pdfs[1][k].weight, 1 - 1e-4);
  }
  EXPECT_THROW(initialise_unit(kLayout, 5, {{&frames[0], 0, 4}}, floors), Error);
}

}  // namespace
}  // namespace lasyn
