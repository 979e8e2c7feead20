// HSMM forward-backward: against brute-force enumeration of every segmentation on small chains
// (log-likelihood, occupancies, duration posteriors and statistics), the duration bound, the
// infeasible and malformed inputs, and a long utterance for numerical range.
#include "synth/hsmm_forward_backward.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <numbers>
#include <string>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace lasyn {
namespace {

constexpr double kTol = 1e-10;
constexpr double kNegInf = -std::numeric_limits<double>::infinity();

struct BruteForce {
  double log_likelihood = kNegInf;
  Eigen::MatrixXd occupancy;           // S x T
  Eigen::MatrixXd duration_posterior;  // S x D
};

// The Gaussian written out again, so the reference does not share the code under test.
double gaussian_log_density(double x, double mean, double variance) {
  return -0.5 * std::log(2 * std::numbers::pi * variance) -
         (x - mean) * (x - mean) / (2 * variance);
}

// Every composition of T into S parts of 1..D frames, scored and normalised directly.
BruteForce brute_force(const Eigen::MatrixXd& log_b, const std::vector<DurationGaussian>& dur,
                       int max_d, const std::vector<std::pair<int, int>>& windows = {}) {
  const int states = static_cast<int>(log_b.rows());
  const int frames = static_cast<int>(log_b.cols());
  std::vector<std::vector<int>> segmentations;
  std::vector<double> scores;
  std::vector<int> current;
  std::function<void(int)> extend = [&](int used) {
    if (!windows.empty()) {
      const auto [lo, hi] = windows[current.size()];  // where boundary current.size() may fall
      if (used < lo || used > hi) return;
    }
    if (static_cast<int>(current.size()) == states) {
      if (used != frames) return;
      double score = 0;
      int t = 0;
      for (int s = 0; s < states; ++s) {
        score += gaussian_log_density(current[s], dur[s].mean, dur[s].variance);
        for (int k = 0; k < current[s]; ++k) score += log_b(s, t++);
      }
      segmentations.push_back(current);
      scores.push_back(score);
      return;
    }
    for (int d = 1; d <= max_d && used + d <= frames; ++d) {
      current.push_back(d);
      extend(used + d);
      current.pop_back();
    }
  };
  extend(0);

  BruteForce out;
  out.occupancy = Eigen::MatrixXd::Zero(states, frames);
  out.duration_posterior = Eigen::MatrixXd::Zero(states, max_d);
  double top = kNegInf;
  for (double x : scores) top = std::max(top, x);
  double sum = 0;
  for (double x : scores) sum += std::exp(x - top);
  out.log_likelihood = top + std::log(sum);
  for (std::size_t i = 0; i < scores.size(); ++i) {
    const double p = std::exp(scores[i] - out.log_likelihood);
    int t = 0;
    for (int s = 0; s < states; ++s) {
      out.duration_posterior(s, segmentations[i][s] - 1) += p;
      for (int k = 0; k < segmentations[i][s]; ++k) out.occupancy(s, t++) += p;
    }
  }
  return out;
}

Eigen::MatrixXd random_log_output(Rng& rng, int states, int frames) {
  Eigen::MatrixXd m(states, frames);
  for (int t = 0; t < frames; ++t) {
    for (int s = 0; s < states; ++s) m(s, t) = rng.normal(-6.0, 3.0);
  }
  return m;
}

std::vector<DurationGaussian> random_durations(Rng& rng, int states) {
  std::vector<DurationGaussian> d(states);
  for (auto& g : d) g = {rng.uniform(1.0, 5.0), rng.uniform(0.3, 4.0)};
  return d;
}

void expect_matches_brute_force(const Eigen::MatrixXd& log_b,
                                const std::vector<DurationGaussian>& dur, int max_d,
                                const std::string& what) {
  const int frames = static_cast<int>(log_b.cols());
  const int states = static_cast<int>(log_b.rows());
  const HsmmPosteriors got = hsmm_forward_backward(log_b, dur, {max_d, {}});
  const int bound = max_d == 0 ? frames : max_d;
  const BruteForce want = brute_force(log_b, dur, bound);
  ASSERT_NEAR(got.log_likelihood, want.log_likelihood, kTol) << what;
  ASSERT_EQ(got.occupancy.rows(), states) << what;
  ASSERT_EQ(got.occupancy.cols(), frames) << what;
  EXPECT_LT((got.occupancy - want.occupancy).cwiseAbs().maxCoeff(), kTol) << what;
  const int effective = std::min(bound, frames - states + 1);
  ASSERT_EQ(got.duration_posterior.cols(), effective) << what;
  // The reference has columns for durations the chain cannot reach; they must be zero there.
  EXPECT_LT(
      (got.duration_posterior - want.duration_posterior.leftCols(effective)).cwiseAbs().maxCoeff(),
      kTol)
      << what;
  if (bound > effective) {
    EXPECT_EQ(want.duration_posterior.rightCols(bound - effective).cwiseAbs().maxCoeff(), 0)
        << what;
  }
  for (int s = 0; s < states; ++s) {
    double count = 0, e1 = 0, e2 = 0;
    for (int d = 1; d <= bound; ++d) {
      count += want.duration_posterior(s, d - 1);
      e1 += d * want.duration_posterior(s, d - 1);
      e2 += d * d * want.duration_posterior(s, d - 1);
    }
    EXPECT_NEAR(got.durations[s].count, count, kTol) << what << " state " << s;
    EXPECT_NEAR(got.durations[s].sum_d, e1, kTol) << what << " state " << s;
    EXPECT_NEAR(got.durations[s].sum_d2, e2, 1e-9) << what << " state " << s;
  }
  for (int t = 0; t < frames; ++t) {
    EXPECT_NEAR(got.occupancy.col(t).sum(), 1.0, kTol) << what << " frame " << t;
  }
}

TEST(HsmmForwardBackward, MatchesBruteForceEnumeration) {
  Rng rng(20261214);
  int cases = 0;
  for (int states = 1; states <= 4; ++states) {
    for (int frames = states; frames <= 12; ++frames) {
      for (int max_d : {0, 2, 3, 5, 12}) {
        const int bound = max_d == 0 ? frames : max_d;
        if (frames > states * bound) continue;
        const Eigen::MatrixXd log_b = random_log_output(rng, states, frames);
        expect_matches_brute_force(log_b, random_durations(rng, states), max_d,
                                   "S=" + std::to_string(states) + " T=" + std::to_string(frames) +
                                       " D=" + std::to_string(max_d));
        ++cases;
      }
    }
  }
  EXPECT_GT(cases, 150);
}

TEST(HsmmForwardBackward, ImpossibleFramesMatchBruteForce) {
  // -infinity output probabilities forbid some segmentations; the rest must still be exact.
  Rng rng(7);
  Eigen::MatrixXd log_b = random_log_output(rng, 4, 11);
  log_b(0, 3) = kNegInf;  // state 1 lasts at most 3 frames
  log_b(3, 6) = kNegInf;  // state 4 starts at frame 7 or later
  log_b(2, 1) = kNegInf;  // harmless: state 3 can never be at frame 1 anyway
  expect_matches_brute_force(log_b, random_durations(rng, 4), 0, "with -inf");
  const HsmmPosteriors got = hsmm_forward_backward(log_b, random_durations(rng, 4));
  EXPECT_EQ(got.occupancy(0, 3), 0);
  EXPECT_EQ(got.occupancy(3, 6), 0);
  EXPECT_EQ(got.duration_posterior(0, 3), 0);  // state 1 lasting 4 frames
}

TEST(HsmmForwardBackward, SingleStateTakesAllFrames) {
  Rng rng(3);
  const Eigen::MatrixXd log_b = random_log_output(rng, 1, 9);
  const DurationGaussian g{4.0, 2.0};
  const HsmmPosteriors got = hsmm_forward_backward(log_b, {g});
  EXPECT_NEAR(got.log_likelihood, log_b.sum() + gaussian_log_density(9, 4.0, 2.0), kTol);
  EXPECT_EQ(got.occupancy, Eigen::MatrixXd::Ones(1, 9));
  ASSERT_EQ(got.duration_posterior.cols(), 9);
  EXPECT_NEAR(got.duration_posterior(0, 8), 1.0, kTol);
  EXPECT_NEAR(got.durations[0].mean(), 9.0, kTol);
  EXPECT_NEAR(got.durations[0].variance(), 0.0, 1e-9);
  // A bound below T leaves no segmentation.
  EXPECT_THROW(hsmm_forward_backward(log_b, {g}, {8, {}}), Error);
}

TEST(HsmmForwardBackward, BoundCutsSegmentations) {
  Rng rng(11);
  const Eigen::MatrixXd log_b = random_log_output(rng, 3, 10);
  // Long expected durations put most of the mass on stays longer than the bound.
  const std::vector<DurationGaussian> dur = {{6, 4}, {2, 1}, {5, 3}};
  const HsmmPosteriors free = hsmm_forward_backward(log_b, dur, {0, {}});
  const HsmmPosteriors same = hsmm_forward_backward(log_b, dur, {10, {}});
  const HsmmPosteriors cut = hsmm_forward_backward(log_b, dur, {4, {}});
  EXPECT_EQ(free.log_likelihood, same.log_likelihood);  // D = T is no bound at all
  EXPECT_LT(cut.log_likelihood, free.log_likelihood - 1e-3);
  EXPECT_EQ(cut.duration_posterior.cols(), 4);
  EXPECT_GT(free.duration_posterior.rightCols(4).sum(), 0.01);  // stays of 5..8 frames
  expect_matches_brute_force(log_b, dur, 4, "cut at 4");
  expect_matches_brute_force(log_b, dur, 10, "D = T");
}

TEST(HsmmForwardBackward, UniformOutputShiftOnlyShiftsLikelihood) {
  // Adding c to every log b adds T * c to every segmentation: log P moves by T * c and no
  // posterior may change (a check on the bookkeeping of segment sums at band edges).
  Rng rng(5);
  const Eigen::MatrixXd log_b = random_log_output(rng, 3, 9);
  const std::vector<DurationGaussian> dur = random_durations(rng, 3);
  const HsmmPosteriors a = hsmm_forward_backward(log_b, dur);
  const Eigen::MatrixXd shifted = log_b.array() + 2.5;
  const HsmmPosteriors b = hsmm_forward_backward(shifted, dur);
  EXPECT_NEAR(b.log_likelihood, a.log_likelihood + 9 * 2.5, kTol);
  EXPECT_LT((a.occupancy - b.occupancy).cwiseAbs().maxCoeff(), kTol);
  EXPECT_LT((a.duration_posterior - b.duration_posterior).cwiseAbs().maxCoeff(), kTol);
}

void expect_error_mentions(const Eigen::MatrixXd& log_b, const std::vector<DurationGaussian>& dur,
                           int max_d, const std::vector<std::string>& words) {
  try {
    hsmm_forward_backward(log_b, dur, {max_d, {}});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    for (const auto& w : words) {
      EXPECT_NE(std::string(e.what()).find(w), std::string::npos) << e.what();
    }
  }
}

TEST(HsmmForwardBackward, InfeasibleAndMalformedInputsAreErrors) {
  const std::vector<DurationGaussian> three(3, {2, 1});
  expect_error_mentions(Eigen::MatrixXd::Zero(3, 2), three, 0, {"2 frames", "3 states"});
  expect_error_mentions(Eigen::MatrixXd::Zero(3, 10), three, 3, {"10 frames", "3 states", "(9)"});
  expect_error_mentions(Eigen::MatrixXd::Zero(3, 0), three, 0, {"0 frames"});
  expect_error_mentions(Eigen::MatrixXd::Zero(2, 5), three, 0, {"2 rows", "3 states"});
  expect_error_mentions(Eigen::MatrixXd::Zero(0, 5), {}, 0, {"no states"});
  expect_error_mentions(Eigen::MatrixXd::Zero(3, 5), three, -1, {"negative"});
  expect_error_mentions(Eigen::MatrixXd::Zero(3, 5), {{2, 1}, {2, 0}, {2, 1}}, 0,
                        {"state 2", "variance"});
  Eigen::MatrixXd nan_b = Eigen::MatrixXd::Zero(3, 5);
  nan_b(1, 4) = std::nan("");
  expect_error_mentions(nan_b, three, 0, {"state 2", "frame 5"});
  // Feasible in length, but state 2 can never be anywhere: zero probability.
  Eigen::MatrixXd dead = Eigen::MatrixXd::Zero(3, 5);
  dead.row(1).setConstant(kNegInf);
  expect_error_mentions(dead, three, 0, {"zero probability"});
  // Exactly T = S and T = S * D are feasible, with a single segmentation.
  const HsmmPosteriors tight = hsmm_forward_backward(Eigen::MatrixXd::Zero(3, 9), three, {3, {}});
  EXPECT_NEAR(tight.log_likelihood, 3 * gaussian_log_density(3, 2, 1), kTol);
  EXPECT_NEAR(tight.occupancy(1, 4), 1.0, kTol);
}

TEST(HsmmForwardBackward, DurationStatisticsGiveTheMStep) {
  DurationStatistics total;
  total += {1.0, 3.0, 10.0};  // E[d] = 3, E[d^2] = 10 (variance 1)
  total += {1.0, 5.0, 26.0};  // E[d] = 5, E[d^2] = 26 (variance 1)
  EXPECT_DOUBLE_EQ(total.mean(), 4.0);
  EXPECT_DOUBLE_EQ(total.variance(), 18.0 - 16.0);  // within 1 plus between 1
  EXPECT_THROW(DurationStatistics{}.mean(), Error);
}

TEST(HsmmForwardBackward, LongUtteranceStaysInRange) {
  // 50 states of 30 frames each, with a frame-wide random level (log b around -60, far states
  // down to -25000, log P around -1e5: any linear-domain step would underflow) and a per-state
  // preference for the true state that per-state noise cannot overturn.
  constexpr int kStates = 50, kFrames = 1500, kMaxD = 60;
  Rng rng(99);
  Eigen::MatrixXd log_b(kStates, kFrames);
  std::vector<int> truth(kFrames);
  for (int t = 0; t < kFrames; ++t) {
    truth[t] = t / 30;
    const double level = rng.normal(-60.0, 20.0);
    for (int s = 0; s < kStates; ++s) {
      const double distance = s - truth[t];
      log_b(s, t) = level + rng.normal(0.0, 1.0) - 10.0 * distance * distance;
    }
  }
  const std::vector<DurationGaussian> dur(kStates, {30.0, 25.0});
  const auto start = std::chrono::steady_clock::now();
  const HsmmPosteriors got = hsmm_forward_backward(log_b, dur, {kMaxD, {}});
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  std::cout << "S=50 T=1500 D=60: " << ms << " ms, log P = " << got.log_likelihood << "\n";

  ASSERT_TRUE(std::isfinite(got.log_likelihood));
  EXPECT_LT(got.log_likelihood, -8e4);
  ASSERT_TRUE(got.occupancy.allFinite());
  ASSERT_TRUE(got.duration_posterior.allFinite());
  EXPECT_GE(got.occupancy.minCoeff(), 0.0);
  int agree = 0;
  for (int t = 0; t < kFrames; ++t) {
    EXPECT_NEAR(got.occupancy.col(t).sum(), 1.0, 1e-9) << "frame " << t;
    Eigen::Index best = 0;
    got.occupancy.col(t).maxCoeff(&best);
    agree += best == truth[t];
  }
  EXPECT_GT(agree, kFrames * 9 / 10);
  for (int s = 0; s < kStates; ++s) {
    EXPECT_NEAR(got.durations[s].count, 1.0, 1e-9) << "state " << s;
    EXPECT_NEAR(got.durations[s].mean(), 30.0, 3.0) << "state " << s;
  }
}

TEST(HsmmForwardBackward, BoundaryWindowsRestrictTheSegmentations) {
  Rng rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const int states = 4, frames = 13;
    const Eigen::MatrixXd log_b = random_log_output(rng, states, frames);
    const std::vector<DurationGaussian> dur = random_durations(rng, states);
    std::vector<std::pair<int, int>> windows = {{0, 0}};
    for (int b = 1; b < states; ++b) {
      const int centre = b * frames / states + rng.integer(-1, 1);
      windows.emplace_back(centre - rng.integer(0, 2), centre + rng.integer(0, 2));
    }
    windows.emplace_back(frames, frames);
    const HsmmPosteriors got = hsmm_forward_backward(log_b, dur, {0, windows});
    const BruteForce want = brute_force(log_b, dur, frames, windows);
    const BruteForce free = brute_force(log_b, dur, frames);
    ASSERT_NEAR(got.log_likelihood, want.log_likelihood, kTol) << trial;
    EXPECT_LT(got.log_likelihood, free.log_likelihood) << trial;
    EXPECT_LT((got.occupancy - want.occupancy).cwiseAbs().maxCoeff(), kTol) << trial;
    EXPECT_LT(
        (got.duration_posterior - want.duration_posterior.leftCols(got.duration_posterior.cols()))
            .cwiseAbs()
            .maxCoeff(),
        kTol)
        << trial;
  }
  EXPECT_THROW(hsmm_forward_backward(Eigen::MatrixXd::Zero(2, 6), {{2, 1}, {2, 1}}, {0, {{0, 0}}}),
               Error);
}

}  // namespace
}  // namespace lasyn
