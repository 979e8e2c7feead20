// Objective distances between original and synthesized frames: MCD against hand-computed
// values and SPTK's cdist, F0 errors in cents, voicing counts, pooling and input checks.
#include "synth/audio_distortion.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "tests/support/error_text.hpp"

namespace lasyn {
namespace {

using ::testing::HasSubstr;
using testing_support::error_of;

Eigen::MatrixXd random_mel_cepstra(Rng& rng, int frames, int order) {
  Eigen::MatrixXd c(frames, order + 1);
  for (Eigen::Index i = 0; i < c.size(); ++i) c(i) = rng.normal(0, 0.5);
  return c;
}

TEST(AudioDistortion, ConstantOffsetGivesTheKnownMcd) {
  Rng rng(1);
  const Eigen::MatrixXd original = random_mel_cepstra(rng, 7, 24);
  Eigen::MatrixXd synthesized = original;
  synthesized.rightCols(24).array() += 0.1;
  synthesized.col(0).array() -= 3;  // c(0) is excluded
  AudioDistortion d;
  d.add_mel_cepstra(original, synthesized);
  // (10 / ln 10) * sqrt(2 * 24 * 0.1^2) = 4.342945 * 0.692820
  EXPECT_NEAR(d.mcd_db(), 3.00888043, 1e-8);
  EXPECT_EQ(d.mcd_frames, 7u);
}

TEST(AudioDistortion, McdMatchesSptkCdist) {
  Eigen::MatrixXd a(3, 5), b(3, 5);
  a << 1.5, 0.3, -0.2, 0.05, 0.01,  //
      -2.0, 1.1, 0.4, -0.3, 0.2,    //
      0.7, -0.5, 0.25, 0.1, -0.15;
  b << 9.0, 0.1, -0.1, 0.0, 0.03,  //
      -2.5, 0.8, 0.6, -0.1, 0.1,   //
      0.7, -0.5, 0.25, 0.1, -0.15;
  // `cdist -m 4 -o 0 -f` prints 1.4126259 2.605767 0 for these frames, and 1.3394643 without -f.
  AudioDistortion all;
  all.add_mel_cepstra(a, b);
  EXPECT_NEAR(all.mcd_db(), 1.3394643, 1e-5);
  AudioDistortion second;
  second.add_mel_cepstra(a, b, {false, true, false});
  EXPECT_NEAR(second.mcd_db(), 2.605767, 1e-5);
  EXPECT_EQ(second.mcd_frames, 1u);
}

TEST(AudioDistortion, MaskChoosesTheFramesAveraged) {
  Eigen::MatrixXd original = Eigen::MatrixXd::Zero(4, 3), synthesized = original;
  synthesized(0, 1) = 1;  // sqrt(2) * 4.3429448 = 6.1418
  synthesized(1, 2) = 5;  // excluded by the mask
  synthesized(2, 1) = 3;
  synthesized(2, 2) = 4;  // sqrt(2 * 25) * 4.3429448 = 30.7093
  AudioDistortion d;
  d.add_mel_cepstra(original, synthesized, {true, false, true, true});
  EXPECT_EQ(d.mcd_frames, 3u);
  EXPECT_NEAR(d.mcd_db(), (6.14185 + 30.70926 + 0) / 3, 1e-4);
}

TEST(AudioDistortion, F0ErrorsAreInCents) {
  AudioDistortion octave;
  octave.add_f0(std::vector<double>{200, 100}, std::vector<double>{100, 200});
  EXPECT_NEAR(octave.f0_rmse_cents(), 1200, 1e-9);
  EXPECT_EQ(octave.f0_frames, 2u);

  // Errors of 100 cents (a semitone), 0 and 701.955 (a just fifth, 3 / 2).
  AudioDistortion mixed;
  mixed.add_f0(std::vector<double>{440, 300, 300},
               std::vector<double>{440 / std::exp2(1.0 / 12), 300, 200});
  EXPECT_NEAR(mixed.f0_rmse_cents(), std::sqrt((100.0 * 100 + 701.955 * 701.955) / 3), 1e-3);
}

TEST(AudioDistortion, VoicingErrorsAreCountedByDirection) {
  const std::vector<double> original = {0, 150, 150, 0, 200, 0, 180};
  const std::vector<double> synthesized = {0, 0, 150, 120, 200, 130, 0};
  AudioDistortion d;
  d.add_f0(original, synthesized);
  EXPECT_EQ(d.voicing_frames, 7u);
  EXPECT_EQ(d.voiced_to_unvoiced, 2u);  // frames 1 and 6
  EXPECT_EQ(d.unvoiced_to_voiced, 2u);  // frames 3 and 5
  EXPECT_NEAR(d.voicing_error(), 4.0 / 7, 1e-12);
  EXPECT_EQ(d.f0_frames, 2u);  // frames 2 and 4, both exact
  EXPECT_EQ(d.f0_rmse_cents(), 0);

  AudioDistortion masked;
  masked.add_f0(original, synthesized, {true, true, true, false, true, false, false});
  EXPECT_EQ(masked.voicing_frames, 4u);
  EXPECT_EQ(masked.voiced_to_unvoiced, 1u);
  EXPECT_EQ(masked.unvoiced_to_voiced, 0u);
  EXPECT_NEAR(masked.voicing_error(), 0.25, 1e-12);

  EXPECT_EQ(voiced_in_both(original, synthesized),
            (std::vector<bool>{false, false, true, false, true, false, false}));
}

TEST(AudioDistortion, PoolingTwoUtterancesEqualsAddingTheirConcatenation) {
  Rng rng(7);
  const Eigen::MatrixXd a1 = random_mel_cepstra(rng, 5, 12), b1 = random_mel_cepstra(rng, 5, 12);
  const Eigen::MatrixXd a2 = random_mel_cepstra(rng, 20, 12), b2 = random_mel_cepstra(rng, 20, 12);
  std::vector<double> f1(5), g1(5), f2(20), g2(20);
  for (auto* track : {&f1, &g1, &f2, &g2}) {
    for (double& f : *track) f = rng.chance(0.3) ? 0 : rng.uniform(100, 400);
  }
  AudioDistortion first, second;
  first.add_mel_cepstra(a1, b1);
  first.add_f0(f1, g1);
  second.add_mel_cepstra(a2, b2);
  second.add_f0(f2, g2);
  AudioDistortion pooled = first;
  pooled += second;

  Eigen::MatrixXd a(25, 13), b(25, 13);
  a << a1, a2;
  b << b1, b2;
  std::vector<double> f = f1, g = g1;
  f.insert(f.end(), f2.begin(), f2.end());
  g.insert(g.end(), g2.begin(), g2.end());
  AudioDistortion whole;
  whole.add_mel_cepstra(a, b);
  whole.add_f0(f, g);

  EXPECT_EQ(pooled.mcd_frames, 25u);
  EXPECT_NEAR(pooled.mcd_db(), whole.mcd_db(), 1e-12);
  EXPECT_EQ(pooled.f0_frames, whole.f0_frames);
  EXPECT_NEAR(pooled.f0_rmse_cents(), whole.f0_rmse_cents(), 1e-9);
  EXPECT_EQ(pooled.voiced_to_unvoiced, whole.voiced_to_unvoiced);
  EXPECT_EQ(pooled.unvoiced_to_voiced, whole.unvoiced_to_voiced);
  EXPECT_NEAR(pooled.voicing_error(), whole.voicing_error(), 1e-15);
  // Frames are pooled, not utterance means averaged.
  EXPECT_GT(std::abs(pooled.mcd_db() - (first.mcd_db() + second.mcd_db()) / 2), 1e-3);
}

TEST(AudioDistortion, NoFramesGiveNotANumber) {
  AudioDistortion d;
  d.add_f0(std::vector<double>{0, 100}, std::vector<double>{120, 0});
  EXPECT_TRUE(std::isnan(d.mcd_db()));
  EXPECT_TRUE(std::isnan(d.f0_rmse_cents()));
  EXPECT_EQ(d.voicing_error(), 1);
}

TEST(AudioDistortion, BadInputIsRejectedAndLeavesTheAccumulatorUnchanged) {
  const Eigen::MatrixXd c = Eigen::MatrixXd::Zero(4, 3);
  AudioDistortion d;
  EXPECT_THAT(error_of([&] { d.add_mel_cepstra(c, Eigen::MatrixXd::Zero(5, 3)); }),
              HasSubstr("4x3 and 5x3 differ in shape"));
  EXPECT_THAT(error_of([&] { d.add_mel_cepstra(c, Eigen::MatrixXd::Zero(4, 2)); }),
              HasSubstr("differ in shape"));
  EXPECT_THAT(error_of([&] { d.add_mel_cepstra(c.leftCols(1), c.leftCols(1)); }),
              HasSubstr("no c(1)"));
  EXPECT_THAT(error_of([&] {
                d.add_mel_cepstra(c, c, {true, false});
              }),
              HasSubstr("mask has 2 entries for 4 frames"));
  Eigen::MatrixXd bad = c;
  bad(3, 2) = std::nan("");
  EXPECT_THAT(error_of([&] { d.add_mel_cepstra(c, bad); }), HasSubstr("synthesized"));
  EXPECT_THAT(error_of([&] {
                d.add_f0(std::vector<double>{100, 0}, std::vector<double>{100});
              }),
              HasSubstr("2 and 1 frames differ"));
  EXPECT_THAT(error_of([&] {
                d.add_f0(std::vector<double>{100, -1}, std::vector<double>{1, 1});
              }),
              HasSubstr("original F0 of frame 1 is -1"));
  EXPECT_THAT(error_of([&] {
                d.add_f0(std::vector<double>{100, 1}, std::vector<double>{INFINITY, 1});
              }),
              HasSubstr("synthesized F0 of frame 0"));
  EXPECT_THAT(error_of([&] { d.add_f0(std::vector<double>{1}, std::vector<double>{1}, {}); }),
              HasSubstr("mask has 0 entries for 1 frames"));
  EXPECT_THROW(voiced_in_both(std::vector<double>{1}, std::vector<double>{}), Error);
  EXPECT_EQ(d.mcd_frames, 0u);
  EXPECT_EQ(d.voicing_frames, 0u);
  EXPECT_EQ(d.mcd_sum, 0);
}

}  // namespace
}  // namespace lasyn
