#include "corpus/demo/action_curves.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tests/unit/corpus/demo/laugh_plan_sketch.hpp"

namespace lasyn {
namespace {

using testing::PlanSketch;
using testing::sketch_plan;

ActionCurves curves_of(const LaughPlan& plan, std::uint64_t seed) {
  Rng rng(seed);
  return plan_action_curves(plan, FrameGrid::of(plan.duration), rng);
}

// Frames at least `margin` seconds inside a segment of class `c`.
std::vector<int> inside(const LaughPlan& plan, VisualClass c, double margin) {
  std::vector<int> frames;
  for (int i = 0; i < FrameGrid::of(plan.duration).frames; ++i) {
    const double t = i / 100.0;
    if (plan.class_at(t) == c && plan.class_at(t - margin) == c && plan.class_at(t + margin) == c) {
      frames.push_back(i);
    }
  }
  return frames;
}

LaughPlan neutral_plan(double duration) {
  LaughPlan plan;
  plan.duration = duration;
  plan.visual.push_back({VisualClass::N, 0.0, duration});
  return plan;
}

// Local maxima of `curve` above `floor`.
std::vector<int> peaks(const std::vector<double>& curve, double floor) {
  std::vector<int> found;
  for (std::size_t i = 1; i + 1 < curve.size(); ++i) {
    if (curve[i] > floor && curve[i] > curve[i - 1] && curve[i] >= curve[i + 1]) {
      found.push_back(static_cast<int>(i));
    }
  }
  return found;
}

TEST(ActionCurves, SmileHoldsThroughSmileAndLaughAndCrossesHalfAtTheBoundaries) {
  PlanSketch sketch;
  sketch.smile = 0.5;
  const LaughPlan plan = sketch_plan(sketch);
  const ActionCurves curves = curves_of(plan, 1);
  const double held = 0.5 + 0.5 * sketch.smile;
  for (int i : inside(plan, VisualClass::N, 0.31)) EXPECT_EQ(curves.smile[i], 0.0) << i;
  for (int i : inside(plan, VisualClass::B, 0.31)) EXPECT_NEAR(curves.smile[i], held, 0.15 * held);
  for (int i : inside(plan, VisualClass::L, 0.13)) {
    EXPECT_GT(curves.smile[i], 1.0 * held);
    EXPECT_LT(curves.smile[i], 1.5 * held);
  }
  // Half-way up at the N-B boundary and half-way down at the B-N one.
  const int rise = static_cast<int>(std::lround(plan.visual[1].start * 100));
  const int fall = static_cast<int>(std::lround(plan.visual.back().start * 100));
  EXPECT_NEAR(curves.smile[rise], 0.5 * held, 0.1 * held);
  EXPECT_NEAR(curves.smile[fall], 0.5 * held, 0.1 * held);
}

TEST(ActionCurves, JawOpensOnlyInAudibleLaughter) {
  PlanSketch sketch;
  sketch.bout_syllables = {8, 6};
  sketch.pause = 1.2;  // the mouth closes between the bouts
  const LaughPlan plan = sketch_plan(sketch);
  for (std::uint64_t seed : {1, 2, 3}) {
    const ActionCurves curves = curves_of(plan, seed);
    for (VisualClass c : {VisualClass::N, VisualClass::B}) {
      for (int i : inside(plan, c, 0.13)) EXPECT_EQ(curves.jaw[i], 0.0) << i;
    }
    const std::vector<int> laugh = inside(plan, VisualClass::L, 0.13);
    ASSERT_FALSE(laugh.empty());
    for (int i : laugh) {
      EXPECT_GT(curves.jaw[i], 0.45) << i;
      EXPECT_LT(curves.jaw[i], 1.3) << i;
    }
  }
}

TEST(ActionCurves, JawPulsesPeakOnNucleiAndFollowTheirKind) {
  PlanSketch sketch;
  sketch.bout_syllables = {10};
  sketch.rate = 4.5;
  const LaughPlan plan = sketch_plan(sketch);
  const ActionCurves curves = curves_of(plan, 4);
  const auto at_nucleus = [&](int j) {
    const PlannedSyllable& s = plan.syllables[j];
    return static_cast<int>(std::lround(50 * (s.nucleus_start + s.nucleus_end)));
  };
  const std::vector<int> found = peaks(curves.jaw, 0.3);
  for (std::size_t j = 0; j < plan.syllables.size(); ++j) {
    const int centre = at_nucleus(static_cast<int>(j));
    EXPECT_TRUE(
        std::any_of(found.begin(), found.end(), [&](int p) { return std::abs(p - centre) <= 2; }))
        << "syllable " << j;
  }
  // Syllable 4 is voiceless: its pulse is lower than its voiced neighbours'.
  ASSERT_FALSE(plan.syllables[4].voiced);
  EXPECT_LT(curves.jaw[at_nucleus(4)], curves.jaw[at_nucleus(3)] - 0.05);
  EXPECT_LT(curves.jaw[at_nucleus(4)], curves.jaw[at_nucleus(5)]);
  // Intensity decays across the bout, and so does the opening.
  EXPECT_GT(curves.jaw[at_nucleus(1)], curves.jaw[at_nucleus(8)] + 0.1);
}

TEST(ActionCurves, SqueezeFollowsLoudLaughter) {
  PlanSketch sketch;
  sketch.bout_syllables = {12};
  const LaughPlan plan = sketch_plan(sketch);
  const ActionCurves curves = curves_of(plan, 5);
  for (VisualClass c : {VisualClass::N, VisualClass::B}) {
    for (int i : inside(plan, c, 0.13)) EXPECT_EQ(curves.squeeze[i], 0.0) << i;
  }
  const auto mean_over = [&](int first, int last) {
    double sum = 0;
    for (int j = first; j <= last; ++j) {
      const PlannedSyllable& s = plan.syllables[j];
      sum += curves.squeeze[static_cast<int>(std::lround(50 * (s.start + s.end)))];
    }
    return sum / (last - first + 1);
  };
  EXPECT_GT(mean_over(1, 4), 0.2);
  EXPECT_GT(mean_over(1, 4), 1.5 * mean_over(7, 10));
  EXPECT_LT(*std::max_element(curves.squeeze.begin(), curves.squeeze.end()), 1.05);
}

TEST(ActionCurves, BlinksComeAtTheRestingRateAndLastTenthsOfASecond) {
  const LaughPlan plan = neutral_plan(600.0);
  const ActionCurves curves = curves_of(plan, 6);
  const std::size_t blinks = peaks(curves.blink, 0.3).size();
  std::printf("[ figures  ] %zu blinks in 10 minutes at rest\n", blinks);
  EXPECT_GE(blinks, 150u);
  EXPECT_LE(blinks, 200u);
  // Each blink is one run of raised frames 0.1-0.3 s long.
  int run = 0, runs = 0;
  for (double value : curves.blink) {
    if (value > 1e-9) {
      ++run;
      continue;
    }
    if (run > 0) {
      EXPECT_GE(run, 8);
      EXPECT_LE(run, 31);
      ++runs;
    }
    run = 0;
  }
  EXPECT_EQ(static_cast<std::size_t>(runs), blinks);
  EXPECT_LE(*std::max_element(curves.blink.begin(), curves.blink.end()), 1.0);
}

TEST(ActionCurves, BlinksClusterAroundBoutOnsets) {
  PlanSketch sketch;
  sketch.bout_syllables = {4, 4, 4, 4};
  sketch.pause = 1.5;
  const LaughPlan plan = sketch_plan(sketch);
  int near_onset = 0, onsets = 0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const std::vector<int> found = peaks(curves_of(plan, seed).blink, 0.3);
    for (const PlannedBout& bout : plan.bouts) {
      ++onsets;
      near_onset += std::any_of(found.begin(), found.end(),
                                [&](int p) { return std::abs(p / 100.0 - bout.start) < 0.3; });
    }
  }
  // At the resting rate alone a 0.6 s window would hold a blink about 17% of the time.
  std::printf("[ figures  ] a blink within 0.3 s of %d of %d bout onsets\n", near_onset, onsets);
  EXPECT_GT(near_onset, onsets / 2);
}

TEST(ActionCurves, BrowRaisesAreOccasional) {
  const LaughPlan plan = neutral_plan(600.0);
  const ActionCurves curves = curves_of(plan, 7);
  int raises = 0;
  for (std::size_t i = 1; i < curves.brow_raise.size(); ++i) {
    raises += curves.brow_raise[i] > 0.1 && curves.brow_raise[i - 1] <= 0.1;
  }
  EXPECT_GE(raises, 30);
  EXPECT_LE(raises, 75);
  EXPECT_LE(*std::max_element(curves.brow_raise.begin(), curves.brow_raise.end()), 2.0);
}

TEST(ActionCurves, AreDeterministic) {
  const LaughPlan plan = sketch_plan({});
  const ActionCurves a = curves_of(plan, 9), b = curves_of(plan, 9), c = curves_of(plan, 10);
  EXPECT_EQ(a.smile, b.smile);
  EXPECT_EQ(a.jaw, b.jaw);
  EXPECT_EQ(a.blink, b.blink);
  EXPECT_NE(a.jaw, c.jaw);
  const ActionLevels levels = a.at(300);
  EXPECT_EQ(levels.smile, a.smile[300]);
  EXPECT_EQ(levels.jaw, a.jaw[300]);
  EXPECT_EQ(levels.squeeze, a.squeeze[300]);
}

}  // namespace
}  // namespace lasyn
