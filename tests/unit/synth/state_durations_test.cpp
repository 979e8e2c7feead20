// State durations: hts_engine's rounding and rho rule on hand-worked cases, exact totals and no
// drift over many label-aligned segments, and the edge cases.
#include "synth/state_durations.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace lasyn {
namespace {

int total(const std::vector<int>& d) { return std::accumulate(d.begin(), d.end(), 0); }

TEST(StateDurations, DefaultRoundsHalfUpWithOneFrameMinimum) {
  EXPECT_EQ(default_state_durations({2.4, 0.3, 3.5, 1.49, 7.51}),
            (std::vector<int>{2, 1, 4, 1, 8}));
}

TEST(StateDurations, SpecifiedUsesRhoTimesVariance) {
  // rho = (20 - 14) / 6 = 1: every state gets mean + variance, no correction needed.
  EXPECT_EQ(specified_state_durations({2, 3, 4, 3, 2}, {1, 1, 2, 1, 1}, 20.0),
            (std::vector<int>{3, 4, 6, 4, 3}));
  // Fractional frames round first: 19.6 -> 20.
  EXPECT_EQ(specified_state_durations({2, 3, 4, 3, 2}, {1, 1, 2, 1, 1}, 19.6),
            (std::vector<int>{3, 4, 6, 4, 3}));
}

TEST(StateDurations, SpecifiedCorrectsRoundingTowardsRho) {
  // rho = (11 - 9) / 5 = 0.4; mean + rho * var = 1.2 2.4 3.8 2.4 1.2 -> 1 2 4 2 1 (10 frames).
  // One more frame: |rho - (d + 1 - mean) / var| is 1.6, 0.6, 0.6, 0.6, 1.6; the first of the
  // tied states (state 2) takes it.
  EXPECT_EQ(specified_state_durations({1, 2, 3, 2, 1}, {0.5, 1, 2, 1, 0.5}, 11.0),
            (std::vector<int>{1, 3, 4, 2, 1}));
  // rho = (9 - 14) / 5 = -1: 0 1 3 2 3 -> 1 1 3 2 3 (10 frames, the first state floored at 1).
  // One frame less: states at one frame cannot shrink; |rho - (d - 1 - mean) / var| is 1 for
  // states 3, 4 and 5, and the first of them gives it up.
  const std::vector<int> d = specified_state_durations({1, 2, 4, 3, 4}, {1, 1, 1, 1, 1}, 9.0);
  EXPECT_EQ(d, (std::vector<int>{1, 1, 2, 2, 3}));
}

TEST(StateDurations, TargetEqualToStatesGivesOneFrameEach) {
  EXPECT_EQ(specified_state_durations({4, 4, 4, 4, 4}, {1, 1, 1, 1, 1}, 5.2),
            (std::vector<int>(5, 1)));
}

TEST(StateDurations, TooShortTargetIsAnError) {
  EXPECT_THROW(specified_state_durations({4, 4, 4, 4, 4}, {1, 1, 1, 1, 1}, 4.4), Error);
  const std::vector<ModelDurations> models = {{{3, 3, 3, 3, 3}, {1, 1, 1, 1, 1}, 20.0},
                                              {{3, 3, 3, 3, 3}, {1, 1, 1, 1, 1}, 23.0}};
  try {
    aligned_state_durations(models);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("model 2"), std::string::npos) << e.what();
  }
}

TEST(StateDurations, ZeroVariances) {
  // All zero: the surplus is shared equally, rho = (15 - 10) / 5 = 1.
  EXPECT_EQ(specified_state_durations({2, 2, 2, 2, 2}, {0, 0, 0, 0, 0}, 15.0),
            (std::vector<int>(5, 3)));
  // Some zero: those states keep their means, rho = (14 - 10) / 2 = 2.
  EXPECT_EQ(specified_state_durations({2, 2, 2, 2, 2}, {0, 1, 0, 1, 0}, 14.0),
            (std::vector<int>{2, 4, 2, 4, 2}));
  EXPECT_THROW(specified_state_durations({2, 2}, {1, -1}, 6.0), Error);
  EXPECT_THROW(specified_state_durations({2, NAN}, {1, 1}, 6.0), Error);
}

TEST(StateDurations, LabelTimesBecomeFractionalFrames) {
  // 48 kHz, 240-sample (5 ms) frames: 1.2345678 s is frame 246.91356.
  EXPECT_NEAR(label_time_to_frame(12345678, 48000, 240), 246.91356, 1e-9);
  const std::vector<std::optional<double>> ends = label_end_frames(
      {{0, 500000}, {std::nullopt, std::nullopt}, {1200000, 1700000}, {}}, 16000, 80);
  ASSERT_EQ(ends.size(), 4u);
  EXPECT_DOUBLE_EQ(*ends[0], 10.0);
  EXPECT_DOUBLE_EQ(*ends[1], 24.0);  // taken from the next label's start
  EXPECT_DOUBLE_EQ(*ends[2], 34.0);
  EXPECT_FALSE(ends[3].has_value());
}

TEST(StateDurations, AlignedSegmentsNeverDrift) {
  Rng rng(5);
  std::vector<ModelDurations> models;
  std::vector<double> ends;
  double time = 0.0;
  for (int i = 0; i < 300; ++i) {
    ModelDurations m;
    for (int s = 0; s < 5; ++s) {
      m.means.push_back(rng.uniform(0.5, 8.0));
      m.variances.push_back(rng.uniform(0.0, 4.0));
    }
    time += rng.uniform(250000.0, 1500000.0);  // 25..150 ms in 100 ns
    m.end_frame = label_time_to_frame(std::floor(time), 48000, 240);
    ends.push_back(*m.end_frame);
    models.push_back(m);
  }
  const std::vector<int> d = aligned_state_durations(models);
  ASSERT_EQ(d.size(), 1500u);
  long long frames = 0;
  for (int i = 0; i < 300; ++i) {
    for (int s = 0; s < 5; ++s) {
      ASSERT_GE(d[5 * i + s], 1);
      frames += d[5 * i + s];
    }
    ASSERT_EQ(frames, static_cast<long long>(std::floor(ends[i] + 0.5))) << "model " << i;
  }
}

TEST(StateDurations, ModelsWithoutTimesMergeIntoTheNextTimedOne) {
  const std::vector<double> means = {2, 2, 2, 2, 2}, vars = {1, 1, 1, 1, 1};
  // Two untimed-then-timed models share 30 frames over 10 states: rho = (30 - 20) / 10 = 1.
  const std::vector<int> merged =
      aligned_state_durations({{means, vars, std::nullopt}, {means, vars, 30.0}});
  EXPECT_EQ(merged, std::vector<int>(10, 3));
  // A last model without an end time takes its default durations.
  const std::vector<int> tail =
      aligned_state_durations({{means, vars, 15.0}, {{1.6, 2.5, 0.2, 3, 1}, vars, std::nullopt}});
  EXPECT_EQ(tail, (std::vector<int>{3, 3, 3, 3, 3, 2, 3, 1, 3, 1}));
}

TEST(StateDurations, UnalignedUsesDefaultsOrTheSpeed) {
  const std::vector<ModelDurations> models = {{{2.2, 3.4, 1.0}, {1, 1, 1}, 99.0},
                                              {{4.0, 0.2, 5.6}, {1, 1, 1}, std::nullopt}};
  EXPECT_EQ(unaligned_state_durations(models), (std::vector<int>{2, 3, 1, 4, 1, 6}));
  // Speed 2: 16.4 / 2 = 8.2 -> 8 frames, rho = (8 - 16.4) / 6 = -1.4.
  const std::vector<int> fast = unaligned_state_durations(models, 2.0);
  EXPECT_EQ(total(fast), 8);
  for (int x : fast) EXPECT_GE(x, 1);
  EXPECT_THROW(unaligned_state_durations(models, 0.0), Error);
}

}  // namespace
}  // namespace lasyn
