// The best HSMM segmentation against enumeration of every segmentation of small chains.
#include "synth/hsmm_viterbi.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <limits>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace lasyn {
namespace {

TEST(HsmmViterbi, FindsTheBestOfEverySegmentation) {
  Rng rng(3);
  for (int trial = 0; trial < 30; ++trial) {
    const int states = rng.integer(1, 4), frames = rng.integer(states, 11);
    Eigen::MatrixXd log_b(states, frames);
    for (int s = 0; s < states; ++s)
      for (int t = 0; t < frames; ++t) log_b(s, t) = rng.normal(-5, 3);
    std::vector<DurationGaussian> dur;
    for (int s = 0; s < states; ++s) dur.push_back({rng.uniform(1, 5), rng.uniform(0.5, 4)});
    double best = -std::numeric_limits<double>::infinity();
    std::vector<int> best_durations, current;
    std::function<void(int, double)> extend = [&](int used, double score) {
      if (static_cast<int>(current.size()) == states) {
        if (used == frames && score > best) {
          best = score;
          best_durations = current;
        }
        return;
      }
      const int s = static_cast<int>(current.size());
      double segment = 0;
      for (int d = 1; used + d <= frames; ++d) {
        segment += log_b(s, used + d - 1);
        current.push_back(d);
        extend(used + d, score + segment + log_duration_density(d, dur[s]));
        current.pop_back();
      }
    };
    extend(0, 0);
    const HsmmAlignment got = hsmm_viterbi(log_b, dur);
    EXPECT_NEAR(got.log_likelihood, best, 1e-9) << trial;
    EXPECT_EQ(got.durations, best_durations) << trial;
  }
}

TEST(HsmmViterbi, RespectsTheDurationBoundAndRejectsTheImpossible) {
  const Eigen::MatrixXd flat = Eigen::MatrixXd::Zero(2, 6);
  const std::vector<DurationGaussian> dur = {{5, 1}, {1, 1}};
  EXPECT_EQ(hsmm_viterbi(flat, dur).durations, (std::vector<int>{5, 1}));
  EXPECT_EQ(hsmm_viterbi(flat, dur, 3).durations, (std::vector<int>{3, 3}));
  EXPECT_THROW(hsmm_viterbi(flat, dur, 2), Error);  // 6 frames > 2 x 2
  EXPECT_THROW(hsmm_viterbi(Eigen::MatrixXd::Zero(3, 2), {{1, 1}, {1, 1}, {1, 1}}), Error);
}

}  // namespace
}  // namespace lasyn
