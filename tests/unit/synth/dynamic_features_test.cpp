// Dynamic features: HTS's windows on a hand-worked sequence, and arbitrary windows against a
// computation over an explicitly padded copy of the statics.
#include "synth/dynamic_features.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace lasyn {
namespace {

TEST(DynamicFeatures, HtsWindowsRepeatTheEdgeFrames) {
  // Worked by hand (and what SPTK's delta prints for the same input).
  const Eigen::MatrixXd statics = (Eigen::MatrixXd(5, 1) << 1, 2, 4, 8, 16).finished();
  const Eigen::MatrixXd features = append_dynamic_features(statics);
  Eigen::MatrixXd expected(5, 3);
  expected << 1, 0.5, 1,  //
      2, 1.5, 1,          //
      4, 3, 2,            //
      8, 6, 4,            //
      16, 4, -8;
  EXPECT_EQ(features, expected);
}

TEST(DynamicFeatures, ArbitraryWindowsMatchAPaddedComputation) {
  Rng rng(3);
  const int frames = 9, d = 3;
  Eigen::MatrixXd statics(frames, d);
  for (Eigen::Index i = 0; i < statics.size(); ++i) statics(i) = rng.normal();
  const std::vector<DeltaWindow> windows = {
      {{0.2, -0.1, 0.4, 0.3, -0.7}}, {{2.0}}, {{-0.5, 0.0, 0.5}}, {{1, 2, 3, 4, 5, 6, 7}}};
  const Eigen::MatrixXd features = append_dynamic_features(statics, windows);
  ASSERT_EQ(features.rows(), frames);
  ASSERT_EQ(features.cols(), d * 4);
  const int pad = 3;  // the widest window's half width
  Eigen::MatrixXd padded(frames + 2 * pad, d);
  for (int t = 0; t < frames + 2 * pad; ++t) {
    const int source = t < pad ? 0 : (t >= frames + pad ? frames - 1 : t - pad);
    padded.row(t) = statics.row(source);
  }
  for (std::size_t w = 0; w < windows.size(); ++w) {
    const auto& c = windows[w].coefficients;
    const int half = static_cast<int>(c.size()) / 2;
    for (int t = 0; t < frames; ++t) {
      for (int j = 0; j < d; ++j) {
        double expected = 0;
        for (int k = -half; k <= half; ++k) expected += c[k + half] * padded(t + pad + k, j);
        EXPECT_NEAR(features(t, static_cast<int>(w) * d + j), expected, 1e-14)
            << "window " << w << " frame " << t << " dim " << j;
      }
    }
  }
}

TEST(DynamicFeatures, HandlesShortInputAndRejectsEvenWindows) {
  const Eigen::MatrixXd one = (Eigen::MatrixXd(1, 2) << 3, -1).finished();
  EXPECT_EQ(append_dynamic_features(one), (Eigen::MatrixXd(1, 6) << 3, -1, 0, 0, 0, 0).finished());
  EXPECT_EQ(append_dynamic_features(Eigen::MatrixXd(0, 2)).cols(), 6);
  EXPECT_THROW(append_dynamic_features(one, {{{1.0, -1.0}}}), Error);
  EXPECT_THROW(append_dynamic_features(one, {{{}}}), Error);
}

}  // namespace
}  // namespace lasyn
