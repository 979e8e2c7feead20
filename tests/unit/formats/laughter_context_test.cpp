#include "formats/laughter_context.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "tests/unit/formats/label_sequences.hpp"

namespace lasyn {
namespace {

using ::testing::HasSubstr;

// Labels one after the other, durations in seconds.

const ContextOptions kVisual{{"N"}, 0.0};
const ContextOptions kAudio{{"sil"}, 0.2};

std::string error_of(const std::vector<Label>& mono, const ContextOptions& options) {
  try {
    full_context_names(mono, options, "t.lab");
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return {};
}

TEST(LaughterContext, VisualSequence) {
  const auto mono = consecutive_labels({{"N", 1}, {"B", 1}, {"L", 1}, {"B", 1}, {"N", 1}});
  EXPECT_EQ(full_context_names(mono, kVisual, "t.lab"), (std::vector<std::string>{
                                                            "x^x-N+B=L@x_x/A:1_5/B:x_x&x/C:5_1",
                                                            "x^N-B+L=B@1_3/A:2_4/B:1_1&3/C:5_1",
                                                            "N^B-L+B=N@2_2/A:3_3/B:1_1&3/C:5_1",
                                                            "B^L-B+N=x@3_1/A:4_2/B:1_1&3/C:5_1",
                                                            "L^B-N+x=x@x_x/A:5_1/B:x_x&x/C:5_1",
                                                        }));
}

TEST(LaughterContext, VisualTwoBoutsAndNoPauseAtEdges) {
  // B L N L: two bouts, the first starting the utterance and the second ending it.
  const auto mono = consecutive_labels({{"B", 1}, {"L", 1}, {"N", 0.01}, {"L", 1}});
  EXPECT_EQ(full_context_names(mono, kVisual, "t.lab"), (std::vector<std::string>{
                                                            "x^x-B+L=N@1_2/A:1_4/B:1_2&2/C:4_2",
                                                            "x^B-L+N=L@2_1/A:2_3/B:1_2&2/C:4_2",
                                                            "B^L-N+L=x@x_x/A:3_2/B:x_x&x/C:4_2",
                                                            "L^N-L+x=x@1_1/A:4_1/B:2_1&1/C:4_2",
                                                        }));
}

TEST(LaughterContext, AudioShortSilenceJoinsItsBoutOnlyBetweenUnits) {
  // A long sil, a bout with a 0.1 s sil inside, a 0.5 s sil, a bout, a 0.1 s sil at the end
  // (which touches no following unit, so it is a pause).
  const auto mono = consecutive_labels({{"sil", 0.5},
                                        {"h", 0.1},
                                        {"a", 0.15},
                                        {"sil", 0.1},
                                        {"h", 0.1},
                                        {"a", 0.15},
                                        {"hin", 0.4},
                                        {"sil", 0.5},
                                        {"h", 0.1},
                                        {"a", 0.1},
                                        {"sil", 0.1}});
  EXPECT_EQ(full_context_names(mono, kAudio, "t.lab"),
            (std::vector<std::string>{
                "x^x-sil+h=a@x_x/A:1_11/B:x_x&x/C:11_2",
                "x^sil-h+a=sil@1_6/A:2_10/B:1_2&6/C:11_2",
                "sil^h-a+sil=h@2_5/A:3_9/B:1_2&6/C:11_2",
                "h^a-sil+h=a@3_4/A:4_8/B:1_2&6/C:11_2",
                "a^sil-h+a=hin@4_3/A:5_7/B:1_2&6/C:11_2",
                "sil^h-a+hin=sil@5_2/A:6_6/B:1_2&6/C:11_2",
                "h^a-hin+sil=h@6_1/A:7_5/B:1_2&6/C:11_2",
                "a^hin-sil+h=a@x_x/A:8_4/B:x_x&x/C:11_2",
                "hin^sil-h+a=sil@1_2/A:9_3/B:2_1&2/C:11_2",
                "sil^h-a+sil=x@2_1/A:10_2/B:2_1&2/C:11_2",
                "h^a-sil+x=x@x_x/A:11_1/B:x_x&x/C:11_2",
            }));
}

TEST(LaughterContext, PauseOfExactlyTheMinimumSplitsBouts) {
  const auto split =
      full_contexts(consecutive_labels({{"a", 0.1}, {"sil", 0.2}, {"a", 0.1}}), kAudio, "t.lab");
  EXPECT_FALSE(split[1].bout);
  EXPECT_EQ(split[2].utterance_bouts, 2);
  EXPECT_EQ(split[2].bout->bout_fw, 2);
  const auto joined =
      full_contexts(consecutive_labels({{"a", 0.1}, {"sil", 0.1999}, {"a", 0.1}}), kAudio, "t.lab");
  ASSERT_TRUE(joined[1].bout);
  EXPECT_EQ(joined[1].bout->position_fw, 2);
  EXPECT_EQ(joined[2].bout->bout_units, 3);
  EXPECT_EQ(joined[2].utterance_bouts, 1);
}

TEST(LaughterContext, OnlyPausesGiveNoBout) {
  const auto names =
      full_context_names(consecutive_labels({{"sil", 0.1}, {"sil", 0.05}}), kAudio, "t.lab");
  EXPECT_EQ(names, (std::vector<std::string>{"x^x-sil+sil=x@x_x/A:1_2/B:x_x&x/C:2_0",
                                             "x^sil-sil+x=x@x_x/A:2_1/B:x_x&x/C:2_0"}));
}

TEST(LaughterContext, LabelsKeepTimesAndScores) {
  auto mono = consecutive_labels({{"B", 0.3}, {"L", 0.7}});
  mono[1].score = -12.5;
  const auto labels = full_context_labels(mono, kVisual, "t.lab");
  ASSERT_EQ(labels.size(), 2u);
  EXPECT_EQ(labels[1].start, mono[1].start);
  EXPECT_EQ(labels[1].end, mono[1].end);
  EXPECT_EQ(labels[1].score, -12.5);
  EXPECT_EQ(labels[1].name, "x^B-L+x=x@2_1/A:2_1/B:1_1&2/C:2_1");
  EXPECT_EQ(context_unit(labels[1].name), "L");
}

TEST(LaughterContext, LongUtteranceHasMultiDigitFieldsThatRoundTrip) {
  std::vector<std::pair<std::string, double>> units;
  for (int i = 0; i < 23; ++i) units.push_back({i % 2 ? "a" : "h", 0.1});
  const auto names = full_context_names(consecutive_labels(units), kAudio, "t.lab");
  EXPECT_EQ(names[11], "a^h-a+h=a@12_12/A:12_12/B:1_1&23/C:23_1");
  for (const std::string& name : names)
    EXPECT_EQ(format_full_context(parse_full_context(name)), name);
}

TEST(LaughterContext, RejectsBadUnitNamesWithTheirLine) {
  EXPECT_EQ(error_of(consecutive_labels({{"B", 1}, {"a-b", 1}}), kVisual),
            "t.lab:2: unit 'a-b' contains '-', which full-context names and questions reserve");
  for (const char* bad : {"^", "+", "=", "@", "_", "/", ":", "&", ",", "{", "}", "\"", "*", "?"}) {
    EXPECT_THAT(error_of(consecutive_labels({{std::string("a") + bad, 1}}), kVisual),
                HasSubstr("t.lab:1: unit"))
        << bad;
  }
  EXPECT_THAT(error_of(consecutive_labels({{"N", 1}, {"a b", 1}}), kVisual),
              HasSubstr("t.lab:2: unit 'a b' contains whitespace"));
  EXPECT_THAT(error_of(consecutive_labels({{"N", 1}, {"N", 1}, {"x", 1}}), kVisual),
              HasSubstr("t.lab:3: unit 'x' is reserved"));
  EXPECT_THAT(error_of({{0, 1, "", std::nullopt}}, kVisual),
              HasSubstr("t.lab:1: unit '' is empty"));
  EXPECT_THAT(error_of({}, kVisual), HasSubstr("t.lab: empty transcription"));
  EXPECT_THAT(error_of({{5, 1, "a", std::nullopt}}, kVisual), HasSubstr("t.lab:1: label ends"));
  EXPECT_THAT(error_of(consecutive_labels({{"a", 1}}), {{"sil"}, -1.0}),
              HasSubstr("t.lab: minimum"));
}

TEST(LaughterContext, ParseRejectsMalformedNames) {
  const std::string good = "x^N-B+L=B@1_3/A:2_4/B:1_1&3/C:5_1";
  EXPECT_EQ(parse_full_context(good).units[2], "B");
  for (const std::string bad : {
           "",
           "B",
           "x^N-B+L=B@1_3/A:2_4/B:1_1_3/C:5_1",    // the old '_' before B3
           "x^N-x+L=B@1_3/A:2_4/B:1_1&3/C:5_1",    // no current unit
           "x^N-B+L=B@1_3/A:2_4/B:1_1&3/C:5_1x",   // N2 not a count
           "x^N-B+L=B@01_3/A:2_4/B:1_1&3/C:5_1",   // leading zero
           "x^N-B+L=B@1_3/A:2_5/B:1_1&3/C:5_1",    // U1 + U2 - 1 != N1
           "x^N-B+L=B@1_2/A:2_4/B:1_1&3/C:5_1",    // P1 + P2 - 1 != B3
           "x^N-B+L=B@1_3/A:2_4/B:1_1&3/C:5_2",    // B1 + B2 - 1 != N2
           "x^N-B+L=B@x_3/A:2_4/B:1_1&3/C:5_1",    // half a pause
           "x^N-B+L=B@0_4/A:2_4/B:1_1&3/C:5_1",    // position 0
           "x^N^B-B+L=B@1_3/A:2_4/B:1_1&3/C:5_1",  // delimiter in a unit
           "x^N-B+L=B@1_3/A:2_4/B:1_1&3/C:5_99999999999",
       }) {
    EXPECT_THROW(parse_full_context(bad), Error) << bad;
  }
  EXPECT_THAT(
      [] {
        try {
          context_unit("x^N-B+L");
        } catch (const Error& e) {
          return std::string(e.what());
        }
        return std::string();
      }(),
      HasSubstr("expected '=' after field 4"));
}

TEST(LaughterContext, FormatRejectsInconsistentFields) {
  FullContext c;
  c.units = {"x", "x", "a", "x", "x"};
  EXPECT_EQ(format_full_context(c), "x^x-a+x=x@x_x/A:1_1/B:x_x&x/C:1_0");
  c.utterance_units = 2;
  EXPECT_THROW(format_full_context(c), Error);
  c.utterance_units = 1;
  c.bout = BoutPlace{};
  EXPECT_THROW(format_full_context(c), Error);  // a bout but N2 == 0
  c.utterance_bouts = 1;
  EXPECT_EQ(format_full_context(c), "x^x-a+x=x@1_1/A:1_1/B:1_1&1/C:1_1");
}

}  // namespace
}  // namespace lasyn
