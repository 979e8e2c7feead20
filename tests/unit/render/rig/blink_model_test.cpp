#include "render/rig/blink_model.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"

namespace lasyn {
namespace {

TEST(BlinkModel, IntervalsHaveTheMeanAndARefractoryMinimum) {
  SceneBlinks blinks;  // mean 4 s, 0.25 s per blink
  const BlinkModel model(blinks, 4000.0);
  const auto& onsets = model.onsets();
  ASSERT_GT(onsets.size(), 500u);
  const double mean = (onsets.back() - onsets.front()) / (onsets.size() - 1);
  EXPECT_NEAR(mean, 4.0, 0.4);
  for (std::size_t i = 1; i < onsets.size(); ++i) {
    EXPECT_GE(onsets[i] - onsets[i - 1], blinks.duration + BlinkModel::kRefractory - 1e-12);
  }
  EXPECT_GE(onsets.front(), 0.0);
  EXPECT_LT(onsets.back(), 4000.0);
}

TEST(BlinkModel, LidClosesFastOpensSlowAndRestsOpen) {
  SceneBlinks blinks;
  blinks.mean_interval = 2.0;
  blinks.duration = 0.3;
  const BlinkModel model(blinks, 60.0);
  ASSERT_GE(model.onsets().size(), 10u);
  const double t0 = model.onsets()[3];
  EXPECT_EQ(model.closure(t0 - 1e-6), 0.0);
  EXPECT_NEAR(model.closure(t0 + 0.1), 1.0, 1e-12);   // shut a third of the way in
  EXPECT_NEAR(model.closure(t0 + 0.05), 0.5, 1e-12);  // sin^2(pi/4)
  EXPECT_NEAR(model.closure(t0 + 0.2), 0.5, 1e-12);   // halfway through the reopening
  EXPECT_EQ(model.closure(t0 + 0.3 + 1e-6), 0.0);
  for (double t = 0; t < 60; t += 0.01) {
    const double c = model.closure(t);
    ASSERT_GE(c, 0.0);
    ASSERT_LE(c, 1.0);
  }
}

TEST(BlinkModel, SeededAndSwitchable) {
  SceneBlinks blinks;
  EXPECT_EQ(BlinkModel(blinks, 100).onsets(), BlinkModel(blinks, 100).onsets());
  SceneBlinks other = blinks;
  other.seed = 2;
  EXPECT_NE(BlinkModel(blinks, 100).onsets(), BlinkModel(other, 100).onsets());
  blinks.enabled = false;
  EXPECT_TRUE(BlinkModel(blinks, 100).onsets().empty());
  EXPECT_EQ(BlinkModel(blinks, 100).closure(1.0), 0.0);
}

TEST(BlinkModel, RejectsBadSettings) {
  SceneBlinks blinks;
  EXPECT_THROW(BlinkModel(blinks, -1), Error);
  EXPECT_THROW(BlinkModel(blinks, std::nan("")), Error);
  blinks.duration = 5.0;
  EXPECT_THROW(BlinkModel(blinks, 10), Error);
  blinks.duration = 0.0;
  EXPECT_THROW(BlinkModel(blinks, 10), Error);
}

}  // namespace
}  // namespace lasyn
