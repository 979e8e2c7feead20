#include "corpus/demo/motion_curves.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace lasyn {
namespace {

const FrameGrid kGrid{400, 100.0};  // 4 s

TEST(MotionCurves, EaseIsAFlatEndedRamp) {
  EXPECT_EQ(ease(-1.0), 0.0);
  EXPECT_EQ(ease(0.0), 0.0);
  EXPECT_DOUBLE_EQ(ease(0.5), 0.5);
  EXPECT_DOUBLE_EQ(ease(0.25), 106.0 / 1024.0);
  EXPECT_DOUBLE_EQ(ease(0.75), 1.0 - 106.0 / 1024.0);
  EXPECT_EQ(ease(1.0), 1.0);
  EXPECT_EQ(ease(3.0), 1.0);
  // Slope and curvature ~0 at the ends.
  EXPECT_LT(ease(1e-2) / 1e-2, 1e-3);
  EXPECT_LT((1.0 - ease(1 - 1e-2)) / 1e-2, 1e-3);
}

TEST(MotionCurves, RampedLevelsHoldAndCrossAtTheBoundaries) {
  const std::vector<LevelSpan> spans{{0.0, 1.0, 0.0}, {1.0, 3.0, 2.0}, {3.0, 4.0, 1.0}};
  const std::vector<double> curve = ramped_levels(kGrid, spans, {0.4, 0.2});
  EXPECT_EQ(curve[50], 0.0);
  EXPECT_EQ(curve[79], 0.0);  // before the ramp's start at 0.8 s
  EXPECT_DOUBLE_EQ(curve[100], 1.0);
  EXPECT_NEAR(curve[90], 2.0 * ease(0.25), 1e-12);
  EXPECT_EQ(curve[121], 2.0);
  EXPECT_EQ(curve[250], 2.0);
  EXPECT_DOUBLE_EQ(curve[300], 1.5);
  EXPECT_EQ(curve[311], 1.0);
  EXPECT_EQ(curve[399], 1.0);
  for (int i = 80; i < 120; ++i) EXPECT_LE(curve[i], curve[i + 1]);
  for (int i = 290; i < 310; ++i) EXPECT_GE(curve[i], curve[i + 1]);
}

TEST(MotionCurves, RampsNeverOverlapInAShortSpan) {
  // A 0.2 s span between two 0.6 s ramps: both are cut to 0.2 s, so the span still reaches 1.
  const std::vector<LevelSpan> spans{{0.0, 1.0, 0.0}, {1.0, 1.2, 1.0}, {1.2, 4.0, 0.0}};
  const std::vector<double> curve = ramped_levels(kGrid, spans, {0.6, 0.6});
  EXPECT_EQ(curve[89], 0.0);
  EXPECT_NEAR(curve[100], 0.5, 1e-12);
  EXPECT_NEAR(curve[110], 1.0, 1e-12);
  EXPECT_NEAR(curve[120], 0.5, 1e-12);
  EXPECT_EQ(curve[131], 0.0);
}

TEST(MotionCurves, RampedLevelsCheckTheRampCount) {
  const std::vector<LevelSpan> spans{{0.0, 1.0, 0.0}, {1.0, 4.0, 1.0}};
  EXPECT_THROW(ramped_levels(kGrid, spans, {}), Error);
  EXPECT_EQ(ramped_levels(kGrid, {}, {}), kGrid.zeros());
  // A zero ramp is a step at the boundary.
  const std::vector<double> step = ramped_levels(kGrid, spans, {0.0});
  EXPECT_EQ(step[99], 0.0);
  EXPECT_EQ(step[100], 1.0);
}

TEST(MotionCurves, BumpPeaksAtItsCentreWithinItsSupport) {
  std::vector<double> curve = kGrid.zeros();
  add_bump(kGrid, curve, 1.0, 0.1, 0.3, 2.0);
  EXPECT_DOUBLE_EQ(curve[100], 2.0);
  EXPECT_NEAR(curve[95], 1.0, 1e-12);   // half-way up the 0.1 s rise
  EXPECT_NEAR(curve[115], 1.0, 1e-12);  // half-way down the 0.3 s fall
  EXPECT_EQ(*std::max_element(curve.begin(), curve.end()), curve[100]);
  for (int i = 0; i <= 90; ++i) EXPECT_NEAR(curve[i], 0.0, 1e-12);
  for (int i = 130; i < 400; ++i) EXPECT_NEAR(curve[i], 0.0, 1e-12);
  // Bumps add; one reaching past the end of the grid is clipped, not a crash.
  add_bump(kGrid, curve, 1.0, 0.1, 0.1, 1.0);
  EXPECT_DOUBLE_EQ(curve[100], 3.0);
  add_bump(kGrid, curve, 3.98, 0.5, 0.5, 1.0);
  add_bump(kGrid, curve, -0.2, 0.5, 0.5, 1.0);
  EXPECT_GT(curve[0], 0.0);
}

TEST(MotionCurves, PlateauRisesAndFallsAcrossItsEnds) {
  std::vector<double> curve = kGrid.zeros();
  add_plateau(kGrid, curve, 1.0, 2.0, 0.2, 3.0);
  EXPECT_EQ(curve[89], 0.0);
  EXPECT_DOUBLE_EQ(curve[100], 1.5);
  EXPECT_DOUBLE_EQ(curve[150], 3.0);
  EXPECT_DOUBLE_EQ(curve[200], 1.5);
  EXPECT_EQ(curve[211], 0.0);
}

TEST(MotionCurves, LowPassHasItsTimeConstant) {
  std::vector<double> step = kGrid.zeros();
  std::fill(step.begin() + 100, step.end(), 1.0);
  low_pass(kGrid, step, 0.5);
  EXPECT_EQ(step[99], 0.0);
  // After one time constant a one-pole filter has covered 1 - 1/e of a step.
  EXPECT_NEAR(step[149], 1 - std::exp(-1.0), 0.01);
}

TEST(MotionCurves, ZeroPhaseLowPassKeepsABumpInPlace) {
  std::vector<double> curve = kGrid.zeros();
  add_bump(kGrid, curve, 2.0, 0.2, 0.2, 1.0);
  low_pass_zero_phase(kGrid, curve, 0.1);
  const auto peak = std::max_element(curve.begin(), curve.end()) - curve.begin();
  EXPECT_NEAR(peak, 200, 1);
  EXPECT_LT(curve[200], 1.0);
  EXPECT_NEAR(curve[180], curve[220], 0.02);
}

TEST(MotionCurves, RandomDriftHasItsStationarySpread) {
  const FrameGrid long_grid{200000, 100.0};
  Rng rng(17);
  for (double tau : {0.2, 1.0}) {
    const std::vector<double> drift = random_drift(long_grid, tau, 1.5, rng);
    double sum = 0, sum2 = 0, steps2 = 0;
    for (std::size_t i = 0; i < drift.size(); ++i) {
      sum += drift[i];
      sum2 += drift[i] * drift[i];
      if (i > 0) steps2 += std::pow(drift[i] - drift[i - 1], 2);
    }
    const double n = static_cast<double>(drift.size());
    EXPECT_NEAR(std::sqrt(sum2 / n), 1.5, 0.1) << tau;
    EXPECT_NEAR(sum / n, 0.0, 0.2) << tau;
    // Slow: a frame's step is about sd / (tau * rate), for the two-pole cascade.
    EXPECT_GT(std::sqrt(steps2 / n), 0.5 * 1.5 / (tau * 100)) << tau;
    EXPECT_LT(std::sqrt(steps2 / n), 1.5 * 1.5 / (tau * 100)) << tau;
  }
  // Already stationary at the first frame (the warm-up works): its spread across draws is sd.
  double first2 = 0;
  for (int k = 0; k < 2000; ++k) {
    Rng draw(1000 + k);
    first2 += std::pow(random_drift({1, 100.0}, 0.5, 1.5, draw)[0], 2);
  }
  EXPECT_NEAR(std::sqrt(first2 / 2000), 1.5, 0.08);
}

}  // namespace
}  // namespace lasyn
