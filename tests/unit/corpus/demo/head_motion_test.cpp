#include "corpus/demo/head_motion.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tests/unit/corpus/demo/laugh_plan_sketch.hpp"

namespace lasyn {
namespace {

using testing::PlanSketch;
using testing::sketch_plan;

std::vector<HeadPose> head_of(const LaughPlan& plan, std::uint64_t seed) {
  Rng rng(seed);
  return plan_head_motion(plan, FrameGrid::of(plan.duration), rng);
}

double mean_pitch(const std::vector<HeadPose>& head, double from, double to) {
  double sum = 0;
  int n = 0;
  for (int i = static_cast<int>(std::lround(from * 100)); i < std::lround(to * 100); ++i) {
    sum += head[i].rotation_deg.x();
    ++n;
  }
  return sum / n;
}

TEST(HeadMotion, SitsNearTheSeatAndWandersSlowly) {
  LaughPlan plan;
  plan.duration = 300.0;
  plan.visual.push_back({VisualClass::N, 0.0, plan.duration});
  const std::vector<HeadPose> head = head_of(plan, 1);
  ASSERT_EQ(head.size(), 30000u);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const HeadPose& pose : head) mean += pose.translation / head.size();
  EXPECT_LT((mean - Eigen::Vector3d(0, 160, 0)).norm(), 4.0);
  double pitch2 = 0, x2 = 0, pitch_mean = 0;
  for (const HeadPose& pose : head) pitch_mean += pose.rotation_deg.x() / head.size();
  for (const HeadPose& pose : head) {
    pitch2 += std::pow(pose.rotation_deg.x() - pitch_mean, 2) / head.size();
    x2 += std::pow(pose.translation.x() - mean.x(), 2) / head.size();
  }
  std::printf("[ figures  ] resting head wander: pitch sd %.2f deg, x sd %.2f cm\n",
              std::sqrt(pitch2), std::sqrt(x2));
  EXPECT_GT(std::sqrt(pitch2), 0.5);
  EXPECT_LT(std::sqrt(pitch2), 3.0);
  EXPECT_GT(std::sqrt(x2), 0.15);
  EXPECT_LT(std::sqrt(x2), 1.5);
}

TEST(HeadMotion, IsSmoothEvenInIntenseLaughter) {
  PlanSketch sketch;
  sketch.bout_syllables = {20, 12};
  sketch.rate = 6.0;
  sketch.pause = 0.4;
  sketch.voiceless_every = 0;
  const LaughPlan plan = sketch_plan(sketch);
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    const std::vector<HeadPose> head = head_of(plan, seed);
    for (std::size_t i = 1; i < head.size(); ++i) {
      ASSERT_LT((head[i].rotation_deg - head[i - 1].rotation_deg).cwiseAbs().maxCoeff(), 1.0);
      ASSERT_LT((head[i].translation - head[i - 1].translation).cwiseAbs().maxCoeff(), 0.1);
    }
  }
}

TEST(HeadMotion, PitchesBackAtTheOnsetAndLeansForwardInALongBout) {
  PlanSketch sketch;
  sketch.bout_syllables = {25};
  sketch.voiceless_every = 0;
  const LaughPlan plan = sketch_plan(sketch);
  const double onset = plan.bouts[0].start, end = plan.bouts[0].end;
  double back = 0, lean = 0;
  constexpr int kSeeds = 30;
  for (std::uint64_t seed = 0; seed < kSeeds; ++seed) {
    const std::vector<HeadPose> head = head_of(plan, seed);
    back +=
        (mean_pitch(head, onset + 0.1, onset + 0.6) - mean_pitch(head, onset - 0.8, onset - 0.3));
    const auto z = [&](double t) { return head[std::lround(t * 100)].translation.z(); };
    lean += z(end - 0.2) - z(onset - 0.3);
  }
  std::printf("[ figures  ] mean pitch change at onset %.2f deg, forward lean by the end %.2f cm\n",
              back / kSeeds, lean / kSeeds);
  // The nods (forward) pull this mean the other way.
  EXPECT_LT(back / kSeeds, -1.2);
  EXPECT_GT(lean / kSeeds, 0.4);
}

TEST(HeadMotion, NodsFollowTheSyllablesByAboutFiftyMilliseconds) {
  PlanSketch sketch;
  sketch.bout_syllables = {12};
  sketch.rate = 4.0;
  sketch.voiceless_every = 0;
  const LaughPlan plan = sketch_plan(sketch);
  std::vector<double> lags;
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    const std::vector<HeadPose> head = head_of(plan, seed);
    for (const PlannedSyllable& s : plan.syllables) {
      const double centre = 0.5 * (s.nucleus_start + s.nucleus_end);
      int best = -1;
      for (int i = static_cast<int>(std::lround((centre - 0.06) * 100));
           i <= std::lround((centre + 0.16) * 100); ++i) {
        if (best < 0 || head[i].rotation_deg.x() > head[best].rotation_deg.x()) best = i;
      }
      lags.push_back(best / 100.0 - centre);
    }
  }
  std::sort(lags.begin(), lags.end());
  const double median = lags[lags.size() / 2];
  std::printf("[ figures  ] nod peaks lag the nucleus centres by a median %.3f s\n", median);
  EXPECT_GT(median, 0.03);
  EXPECT_LT(median, 0.08);
}

TEST(HeadMotion, IsDeterministic) {
  const LaughPlan plan = sketch_plan({});
  const std::vector<HeadPose> a = head_of(plan, 5), b = head_of(plan, 5), c = head_of(plan, 6);
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].translation, b[i].translation);
    ASSERT_EQ(a[i].rotation_deg, b[i].rotation_deg);
  }
  EXPECT_NE(a[100].rotation_deg, c[100].rotation_deg);
}

}  // namespace
}  // namespace lasyn
