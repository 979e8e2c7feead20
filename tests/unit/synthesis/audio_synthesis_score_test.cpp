// The audio synthesis scores on hand-worked frames: statics out of observation frames (LZERO
// log F0 becomes unvoiced), the per-phone baseline (means of mel-cepstra and log F0, majority
// voicing, the mean of all frames for an unseen phone), the laughter mask without pause units,
// and the distortion over masked frames.
#include "synthesis/audio_synthesis_score.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "synth/audio_features.hpp"

namespace lasyn {
namespace {

constexpr double kDbPerNeper = 10 / std::numbers::ln10;

std::vector<Label> phones(const std::vector<std::string>& names) {
  std::vector<Label> labels;
  for (std::size_t i = 0; i < names.size(); ++i)
    labels.push_back({static_cast<std::int64_t>(i) * 100000,
                      static_cast<std::int64_t>(i + 1) * 100000, names[i], std::nullopt});
  return labels;
}

// One row per frame of 2 coefficients; f0 in Hz.
AudioTrack track(const std::vector<std::vector<double>>& rows, const std::vector<double>& f0) {
  AudioTrack t;
  t.mel_cepstrum.resize(static_cast<Eigen::Index>(rows.size()), 2);
  for (std::size_t i = 0; i < rows.size(); ++i)
    t.mel_cepstrum.row(static_cast<Eigen::Index>(i)) << rows[i][0], rows[i][1];
  t.f0 = f0;
  return t;
}

TEST(AudioSynthesisScore, TrackFromObservationsTakesStaticsAndExpLf0) {
  const ObservationLayout layout = audio_layout(2);  // MCP 3 x 3 columns, then LF0 at 9
  Eigen::MatrixXd frames = Eigen::MatrixXd::Constant(3, layout.width(), 7.0);
  frames.leftCols(3) << 1, 2, 3, 4, 5, 6, 7, 8, 9;
  frames(0, 9) = std::log(150.0);
  frames(1, 9) = kUnvoicedValue;
  frames(2, 9) = -2e9;  // below -1e9: LZERO too
  const AudioTrack t = audio_track_from_observations(frames, layout);
  ASSERT_EQ(t.mel_cepstrum.rows(), 3);
  ASSERT_EQ(t.mel_cepstrum.cols(), 3);
  EXPECT_TRUE(t.mel_cepstrum == frames.leftCols(3));
  ASSERT_EQ(t.f0.size(), 3u);
  EXPECT_NEAR(t.f0[0], 150.0, 1e-12);
  EXPECT_EQ(t.f0[1], 0.0);
  EXPECT_EQ(t.f0[2], 0.0);
}

TEST(AudioSynthesisScore, BaselineIsThePhoneMeans) {
  PhoneBaseline baseline;
  // Utterance 1: a = frames 0-2 (voiced at 100 and 400 Hz, one unvoiced), b = frames 3-4
  // (one voiced at 200 Hz of two: no majority, so unvoiced).
  baseline.add(track({{1, 10}, {2, 20}, {3, 30}, {5, -1}, {7, -3}}, {100, 0, 400, 200, 0}), {0, 3},
               phones({"a", "b"}));
  // Utterance 2: b = frames 0-1 (both voiced), c = frames 2-3 (voiced at 300 Hz).
  baseline.add(track({{9, 1}, {11, 3}, {-4, 4}, {-6, 6}}, {250, 160, 300, 300}), {0, 2},
               phones({"b", "c"}));
  // Predict a (frames 0-1), d never seen (frames 2-4), b (5), c (6-7).
  const AudioTrack p = baseline.predict(8, {0, 2, 5, 6}, phones({"a", "d", "b", "c"}));
  ASSERT_EQ(p.mel_cepstrum.rows(), 8);
  ASSERT_EQ(p.mel_cepstrum.cols(), 2);
  ASSERT_EQ(p.f0.size(), 8u);
  const auto expect_frame = [&](int t, double c0, double c1, double f0) {
    EXPECT_NEAR(p.mel_cepstrum(t, 0), c0, 1e-12) << t;
    EXPECT_NEAR(p.mel_cepstrum(t, 1), c1, 1e-12) << t;
    EXPECT_NEAR(p.f0[static_cast<std::size_t>(t)], f0, 1e-9) << t;
  };
  // a: mean (2, 20); voiced 2 of 3, F0 = exp(mean(ln 100, ln 400)) = 200.
  expect_frame(0, 2, 20, 200);
  expect_frame(1, 2, 20, 200);
  // All 9 frames: c0 sum 28, c1 sum 70; voiced 7 of 9, log-mean of 100 400 200 250 160 300 300.
  const double all_f0 = std::exp((std::log(100.0) + std::log(400.0) + std::log(200.0) +
                                  std::log(250.0) + std::log(160.0) + 2 * std::log(300.0)) /
                                 7);
  for (int t = 2; t < 5; ++t) expect_frame(t, 28.0 / 9, 70.0 / 9, all_f0);
  // b over both utterances: (5 + 7 + 9 + 11) / 4 = 8, (-1 - 3 + 1 + 3) / 4 = 0; voiced 3 of 4,
  // F0 = (200 * 250 * 160)^(1/3) = 200.
  expect_frame(5, 8, 0, 200);
  // c: (-5, 5), 300 Hz.
  expect_frame(6, -5, 5, 300);
  expect_frame(7, -5, 5, 300);
}

TEST(AudioSynthesisScore, BaselineVoicingNeedsAStrictMajority) {
  PhoneBaseline baseline;
  baseline.add(track({{1, 1}, {3, 3}, {0, 0}}, {120, 0, 0}), {0, 2}, phones({"x", "y"}));
  const AudioTrack p = baseline.predict(3, {0, 1}, phones({"x", "y"}));
  EXPECT_EQ(p.f0[0], 0.0);  // x: 1 of 2 voiced
  EXPECT_EQ(p.f0[1], 0.0);  // y: 0 of 1
  EXPECT_EQ(p.f0[2], 0.0);
  EXPECT_NEAR(p.mel_cepstrum(0, 0), 2.0, 1e-12);
  EXPECT_NEAR(p.mel_cepstrum(2, 1), 0.0, 1e-12);
}

TEST(AudioSynthesisScore, BaselineWithoutTrainingThrows) {
  const PhoneBaseline empty;
  EXPECT_THROW(empty.predict(3, {0}, phones({"a"})), Error);
}

TEST(AudioSynthesisScore, LaughterFramesLeaveOutPauseUnits) {
  VoiceData data;
  data.context.pause_units = {"sil", "pau"};
  data.context.min_pause_seconds = 0.2;
  // sil 0-1, ha 2-4, pau 5 (short, still a pause unit), ha 6-7, sil 8-9.
  const std::vector<bool> mask =
      laughter_frames(10, {0, 2, 5, 6, 8}, phones({"sil", "ha", "pau", "ha", "sil"}), data);
  const std::vector<bool> expected = {false, false, true, true,  true,
                                      false, true,  true, false, false};
  EXPECT_EQ(mask, expected);
  // Labels past the last frame are cut off; none at all leaves nothing to score.
  EXPECT_EQ(laughter_frames(4, {0, 3, 6}, phones({"ha", "sil", "ha"}), data),
            (std::vector<bool>{true, true, true, false}));
  EXPECT_EQ(laughter_frames(2, {}, {}, data), (std::vector<bool>{false, false}));
}

TEST(AudioSynthesisScore, DistortionOverMaskedFrames) {
  // Frame 0: c1 off by 0.1 (c0's 5 ignored), both voiced an octave apart (1200 cents).
  // Frame 1: identical spectra, original voiced, synthesis not. Frame 2: masked out, wildly off.
  // Frame 3: c1 off by 0.3, original unvoiced, synthesis voiced.
  const AudioTrack original = track({{0, 1.0}, {1, 2}, {0, 0}, {0, -1}}, {200, 150, 100, 0});
  const AudioTrack synthesized = track({{5, 1.1}, {1, 2}, {9, 9}, {0, -0.7}}, {100, 0, 400, 120});
  const AudioDistortion d = audio_distortion(original, synthesized, {true, true, false, true});
  EXPECT_EQ(d.mcd_frames, 3u);
  // MCD = (10 / ln 10) sqrt(2 sum dc^2): frames 0.1 sqrt 2, 0, 0.3 sqrt 2 (in nepers).
  EXPECT_NEAR(d.mcd_db(), kDbPerNeper * std::sqrt(2.0) * 0.4 / 3, 1e-12);
  EXPECT_EQ(d.f0_frames, 1u);
  EXPECT_NEAR(d.f0_rmse_cents(), 1200, 1e-9);
  EXPECT_EQ(d.voicing_frames, 3u);
  EXPECT_EQ(d.voiced_to_unvoiced, 1u);
  EXPECT_EQ(d.unvoiced_to_voiced, 1u);
  EXPECT_NEAR(d.voicing_error(), 2.0 / 3, 1e-15);

  EXPECT_THROW(audio_distortion(original, synthesized, {true, true}), Error);
  AudioTrack shorter = synthesized;
  shorter.f0.pop_back();
  EXPECT_THROW(audio_distortion(original, shorter, {true, true, false, true}), Error);
}

}  // namespace
}  // namespace lasyn
