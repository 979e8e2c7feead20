// Parameter generation on a hand-built two-state voice whose durations and trajectories follow by
// hand: duration rounding and label alignment, per-state PDF choice, MSD voicing at the threshold,
// GV scaling (with GV_OFF_CONTEXT and the first label's GV PDF), and the errors.
#include "synth/voice_generation.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"

namespace lasyn {
namespace {

// Frames are 5 ms: 16 kHz, 80 samples.
constexpr std::int64_t kFrame = 50000;

// "C-a" (centre phone a) -> PDF 1, else PDF 2, for any model and state.
HtsTree centre_a_tree(int state) { return HtsTree{state, {"*"}, {{0, {true, 2}, {true, 1}}}, 1}; }

HtsPdf pdf(std::vector<float> mean, std::vector<float> variance, float msd = 1.0f) {
  return HtsPdf{std::move(mean), std::move(variance), msd};
}

HtsModel two_state_model(std::vector<HtsPdf> state2, std::vector<HtsPdf> state3) {
  HtsModel m;
  m.questions = {{"C-a", {"*-a+*"}}};
  m.trees = {centre_a_tree(2), centre_a_tree(3)};
  m.pdfs = {std::move(state2), std::move(state3)};
  return m;
}

// Static variance 1e8 with dynamic variances of 1e20 (precision 0 in hts_engine): MLPG returns the
// static means, and GV's HMM term is too weak to move the trajectory off its GV scaling.
constexpr float kStaticVar = 1e8f, kIgnored = 1e20f;

HtsVoice hand_voice() {
  HtsVoice v;
  v.sampling_frequency = 16000;
  v.frame_period = 80;
  v.num_states = 2;
  v.duration.questions = {{"C-a", {"*-a+*"}}};
  v.duration.trees = {centre_a_tree(2)};
  v.duration.pdfs = {{pdf({2.4f, 3.6f}, {1, 4}), pdf({1.5f, 2.0f}, {1, 1})}};
  const std::vector<double> statics = {1}, delta = {-0.5, 0, 0.5}, accel = {1, -2, 1};
  const std::vector<float> mcp_var = {kStaticVar, kStaticVar, kIgnored, kIgnored};
  HtsStream mcp{"MCP", 2, false, {statics, delta}, "", {}, true, {}};
  mcp.model = two_state_model({pdf({0, 2, 7, 7}, mcp_var), pdf({4, -1, 7, 7}, mcp_var)},
                              {pdf({1, 2, 7, 7}, mcp_var), pdf({6, 3, 7, 7}, mcp_var)});
  mcp.gv.questions = {{"C-a", {"*-a+*"}}};
  mcp.gv.trees = {centre_a_tree(2)};
  mcp.gv.pdfs = {{pdf({0.5f, 0.5f}, {1, 1}), pdf({2.0f, 2.0f}, {1, 1})}};
  const std::vector<float> lf0_var = {kStaticVar, kIgnored, kIgnored};
  HtsStream lf0{"LF0", 1, true, {statics, delta, accel}, "", {}, false, {}};
  lf0.model = two_state_model({pdf({5.0f, 9, 9}, lf0_var, 0.9f), pdf({6.0f, 9, 9}, lf0_var, 0.6f)},
                              {pdf({5.5f, 9, 9}, lf0_var, 0.5f), pdf({4.0f, 9, 9}, lf0_var, 0.1f)});
  v.streams = {mcp, lf0};
  return v;
}

// a: frames 0..8, b: 8..14. The first start is ignored under alignment, as by hts_engine.
std::vector<Label> hand_labels() {
  return {{kFrame, 8 * kFrame, "x-a+b", {}}, {8 * kFrame, 14 * kFrame, "a-b+x", {}}};
}

GenerationOptions no_gv() {
  GenerationOptions o;
  o.use_gv = false;
  return o;
}

TEST(VoiceGeneration, AlignedDurationsShareEachLabelsFrames) {
  // a: rho = (8 - 6) / 5 = 0.4 -> 2.8, 5.2 -> 3 5; b: rho = (6 - 3.5) / 2 -> 2.75, 3.25 -> 3 3.
  const GeneratedParameters g = generate_from_voice(hand_voice(), hand_labels(), no_gv());
  EXPECT_EQ(g.state_durations, (std::vector<int>{3, 5, 3, 3}));
  ASSERT_EQ(g.streams.size(), 2u);
  EXPECT_EQ(g.streams[0].rows(), 14);
  EXPECT_EQ(g.streams[0].cols(), 2);
  EXPECT_EQ(g.streams[1].rows(), 14);
  EXPECT_EQ(g.streams[1].cols(), 1);
}

TEST(VoiceGeneration, UnalignedDurationsFollowTheModels) {
  GenerationOptions o = no_gv();
  o.use_alignment = false;
  // Rounded means 2.4 3.6 | 1.5 2.0.
  EXPECT_EQ(generate_from_voice(hand_voice(), hand_labels(), o).state_durations,
            (std::vector<int>{2, 4, 2, 2}));
  // Speed 2: 9.5 / 2 -> 5 frames, rho = -4.5 / 7: 1.76 1.03 0.86 1.36 -> 2 1 1 1.
  o.speed = 2.0;
  EXPECT_EQ(generate_from_voice(hand_voice(), hand_labels(), o).state_durations,
            (std::vector<int>{2, 1, 1, 1}));
}

TEST(VoiceGeneration, EachStateUsesItsOwnTreesPdf) {
  const GeneratedParameters g = generate_from_voice(hand_voice(), hand_labels(), no_gv());
  // Dimension 0: a state 2 = 0, a state 3 = 1, b state 2 = 4, b state 3 = 6; the delta means (7)
  // are ignored.
  const std::vector<double> dim0 = {0, 0, 0, 1, 1, 1, 1, 1, 4, 4, 4, 6, 6, 6};
  const std::vector<double> dim1 = {2, 2, 2, 2, 2, 2, 2, 2, -1, -1, -1, 3, 3, 3};
  for (int t = 0; t < 14; ++t) {
    EXPECT_NEAR(g.streams[0](t, 0), dim0[t], 1e-9) << t;
    EXPECT_NEAR(g.streams[0](t, 1), dim1[t], 1e-9) << t;
  }
  EXPECT_EQ(g.voiced[0], std::vector<bool>(14, true));
}

TEST(VoiceGeneration, MsdStatesAreVoicedAboveTheThreshold) {
  // Weights: a 0.9 0.5, b 0.6 0.1; 0.5 is not above 0.5.
  const GeneratedParameters g = generate_from_voice(hand_voice(), hand_labels(), no_gv());
  std::vector<bool> voiced(14, false);
  for (int t : {0, 1, 2, 8, 9, 10}) voiced[t] = true;
  EXPECT_EQ(g.voiced[1], voiced);
  for (int t = 0; t < 14; ++t) {
    if (t < 3)
      EXPECT_NEAR(g.streams[1](t, 0), 5.0, 1e-9) << t;
    else if (t >= 8 && t < 11)
      EXPECT_NEAR(g.streams[1](t, 0), 6.0, 1e-9) << t;
    else
      EXPECT_EQ(g.streams[1](t, 0), kHtsUnvoiced) << t;
  }

  GenerationOptions o = no_gv();
  o.msd_threshold = 0.4;  // a's second state becomes voiced
  const GeneratedParameters lower = generate_from_voice(hand_voice(), hand_labels(), o);
  for (int t = 0; t < 14; ++t) EXPECT_EQ(lower.voiced[1][t], t < 11) << t;
  for (int t = 3; t < 8; ++t) EXPECT_NEAR(lower.streams[1](t, 0), 5.5, 1e-9) << t;
}

// hts_engine's GV first scales the frames that take part about their mean so that their
// variance becomes weight x GV mean; here its later steps move them by under 1e-6.
TEST(VoiceGeneration, GlobalVarianceScalesTheFramesOutsideGvOffContexts) {
  HtsVoice v = hand_voice();
  v.gv_off_context = {"*-b+*"};  // only a's frames 0..7 take part
  GenerationOptions o;
  o.gv_weights = {2.0, 1.0};
  const GeneratedParameters g = generate_from_voice(v, hand_labels(), o);
  // Dimension 0 over frames 0..7: 0 0 0 1 1 1 1 1, mean 5/8, variance 15/64; the first label (a)
  // picks GV mean 0.5, weight 2: target 1, ratio sqrt(64/15).
  const double mean = 5.0 / 8.0, ratio = std::sqrt(64.0 / 15.0);
  for (int t = 0; t < 8; ++t) {
    const double x = t < 3 ? 0.0 : 1.0;
    EXPECT_NEAR(g.streams[0](t, 0), mean + ratio * (x - mean), 1e-6) << t;
  }
  const std::vector<double> b_frames = {4, 4, 4, 6, 6, 6};
  for (int t = 8; t < 14; ++t) EXPECT_NEAR(g.streams[0](t, 0), b_frames[t - 8], 1e-6) << t;
  // Dimension 1 is flat (2) over frames 0..7: left as generated.
  for (int t = 0; t < 8; ++t) EXPECT_NEAR(g.streams[0](t, 1), 2.0, 1e-6) << t;
  // LF0 has no GV: untouched.
  EXPECT_NEAR(g.streams[1](0, 0), 5.0, 1e-9);
}

TEST(VoiceGeneration, TheFirstLabelChoosesTheGvPdf) {
  // b first (frames 0..6 at 3 3), then a (6..14 at 3 5): every frame takes part. b picks GV mean
  // 2 for dimension 0, whose frames are 4 4 4 6 6 6 0 0 0 1 1 1 1 1.
  const std::vector<Label> labels = {{0, 6 * kFrame, "x-b+a", {}},
                                     {6 * kFrame, 14 * kFrame, "b-a+x", {}}};
  const GeneratedParameters g = generate_from_voice(hand_voice(), labels);
  EXPECT_EQ(g.state_durations, (std::vector<int>{3, 3, 3, 5}));
  const std::vector<double> x = {4, 4, 4, 6, 6, 6, 0, 0, 0, 1, 1, 1, 1, 1};
  // Mean 35/14 = 2.5; sum of squares 3*16 + 3*36 + 5 = 161 -> variance 161/14 - 6.25 = 5.25.
  const double mean = 2.5, ratio = std::sqrt(2.0 / 5.25);
  for (int t = 0; t < 14; ++t) {
    EXPECT_NEAR(g.streams[0](t, 0), mean + ratio * (x[t] - mean), 1e-6) << t;
  }
}

TEST(VoiceGeneration, ErrorsNameTheLabel) {
  std::vector<Label> labels = hand_labels();
  labels[1].end = 9 * kFrame;  // 1 frame for 2 states
  EXPECT_THAT([&] { generate_from_voice(hand_voice(), labels); },
              testing::ThrowsMessage<Error>(testing::HasSubstr("label 2 (a-b+x)")));

  HtsVoice v = hand_voice();
  v.streams[1].model.trees[1].patterns = {"*-a+*"};  // LF0 state 3 no longer serves b
  EXPECT_THAT([&] { generate_from_voice(v, hand_labels()); },
              testing::ThrowsMessage<Error>(testing::HasSubstr("label 2 (a-b+x): stream LF0")));

  EXPECT_THROW(generate_from_voice(hand_voice(), {}), Error);
  GenerationOptions o;
  o.gv_weights = {1.0};
  EXPECT_THROW(generate_from_voice(hand_voice(), hand_labels(), o), Error);
  o.gv_weights = {};
  o.msd_threshold = std::nan("");
  EXPECT_THROW(generate_from_voice(hand_voice(), hand_labels(), o), Error);
  v = hand_voice();
  v.streams[0].model.pdfs[0][0].mean.pop_back();
  EXPECT_THROW(generate_from_voice(v, hand_labels(), no_gv()), Error);
  labels = hand_labels();
  labels[1].end = std::int64_t{1} << 50;  // far too many frames
  EXPECT_THROW(generate_from_voice(hand_voice(), labels, no_gv()), Error);
}

}  // namespace
}  // namespace lasyn
