#include "formats/htk_label.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "core/error.hpp"
#include "core/files.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {
using testing_support::ScratchDir;

using ::testing::HasSubstr;
using ::testing::StartsWith;

// The message of the Error that parsing `text` as "t.lab" throws.
std::string parse_error(std::string_view text) {
  try {
    parse_labels(text, "t.lab");
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for: " << text;
  return {};
}

TEST(HtkLabel, ParsesTimesNamesAndScores) {
  const auto labels = parse_labels(
      "0 3600000 sil\n"
      "3600000 8200000 x^sil-l+a=f@1_2/A:0_0_0/B:1-1-1 -1234.5\n",
      "t.lab");
  ASSERT_EQ(labels.size(), 2u);
  EXPECT_EQ(labels[0].start, 0);
  EXPECT_EQ(labels[0].end, 3600000);
  EXPECT_EQ(labels[0].name, "sil");
  EXPECT_FALSE(labels[0].score);
  EXPECT_EQ(labels[1].start, 3600000);
  EXPECT_EQ(labels[1].end, 8200000);
  EXPECT_EQ(labels[1].name, "x^sil-l+a=f@1_2/A:0_0_0/B:1-1-1");
  ASSERT_TRUE(labels[1].score);
  EXPECT_EQ(*labels[1].score, -1234.5);
}

TEST(HtkLabel, SkipsBlankLinesAcceptsCrlfTabsAndGaps) {
  const auto labels = parse_labels("\r\n  \n0\t100\ta\r\n\n\n250 300   b  \r\n", "t.lab");
  ASSERT_EQ(labels.size(), 2u);
  EXPECT_EQ(labels[0], (Label{0, 100, "a", std::nullopt}));
  EXPECT_EQ(labels[1], (Label{250, 300, "b", std::nullopt}));
}

TEST(HtkLabel, AcceptsLabelsThatTouch) {
  EXPECT_EQ(parse_labels("0 5 a\n5 9 b", "t.lab").size(), 2u);
}

TEST(HtkLabel, ReportsFileAndLine) {
  EXPECT_EQ(parse_error("0 5 a\n\nx 9 b\n"),
            "t.lab:3: start time 'x' is not an integer (HTK times are whole 100 ns units)");
}

TEST(HtkLabel, RejectsBadTimes) {
  EXPECT_THAT(parse_error("0 1.5 a"), HasSubstr("t.lab:1: end time '1.5' is not an integer"));
  EXPECT_THAT(parse_error("0 1e7 a"), HasSubstr("t.lab:1: end time '1e7' is not an integer"));
  EXPECT_EQ(parse_error("-5 10 a"), "t.lab:1: start time '-5' is negative");
  EXPECT_EQ(parse_error("0 99999999999999999999 a"),
            "t.lab:1: end time '99999999999999999999' does not fit in 64 bits");
  EXPECT_EQ(parse_error("0 9223372036854775808 a"),
            "t.lab:1: end time '9223372036854775808' does not fit in 64 bits");
}

TEST(HtkLabel, AcceptsTheLargestTime) {
  EXPECT_EQ(parse_labels("0 9223372036854775807 a", "t.lab")[0].end, INT64_MAX);
}

TEST(HtkLabel, CutsLongTokensShortInMessages) {
  EXPECT_EQ(parse_error(std::string(100, 'z') + " 10 a"),
            "t.lab:1: start time '" + std::string(40, 'z') +
                "...' is not an integer (HTK times are whole 100 ns units)");
}

TEST(HtkLabel, RejectsEmptyAndReversedSegments) {
  EXPECT_EQ(parse_error("10 10 a"), "t.lab:1: end time 10 is not after start time 10");
  EXPECT_EQ(parse_error("10 5 a"), "t.lab:1: end time 5 is not after start time 10");
}

TEST(HtkLabel, RejectsOverlapAndUnsortedLabels) {
  EXPECT_EQ(parse_error("0 10 a\n9 20 b"),
            "t.lab:2: label starts at 9, before the previous label ends at 10 (labels must be "
            "sorted and must not overlap)");
  EXPECT_THAT(parse_error("100 200 a\n0 50 b"),
              HasSubstr("t.lab:2: label starts at 0, before the previous label ends at 200"));
}

TEST(HtkLabel, RejectsMissingFields) {
  EXPECT_EQ(parse_error("0 10"), "t.lab:1: missing label name");
  EXPECT_EQ(parse_error("0"), "t.lab:1: missing end time and label name");
  EXPECT_THAT(parse_error("sil"), HasSubstr("t.lab:1: start time 'sil' is not an integer"));
}

TEST(HtkLabel, RejectsAuxiliaryLevels) {
  EXPECT_EQ(parse_error("0 10 ay 0.5 ice"),
            "t.lab:1: more than 4 fields: auxiliary label levels are not supported");
  EXPECT_EQ(parse_error("0 10 ay ice"),
            "t.lab:1: fourth field 'ice' is not a finite score (auxiliary label levels are not "
            "supported)");
  EXPECT_THAT(parse_error("0 10 ay nan"), HasSubstr("fourth field 'nan' is not a finite score"));
}

TEST(HtkLabel, RejectsAlternativesAndMasterLabelFiles) {
  EXPECT_EQ(parse_error("0 10 a\n///\n0 10 b"),
            "t.lab:2: '///' separates alternative transcriptions, which are not supported");
  EXPECT_THAT(parse_error("0 10 a\n.\n"),
              StartsWith("t.lab:2: '.' belongs to a master label file, which is not supported"));
  EXPECT_THAT(parse_error("#!MLF!#\n"), StartsWith("t.lab:1: '#!MLF!#' belongs to a master"));
}

TEST(HtkLabel, RejectsFilesWithoutLabels) {
  EXPECT_EQ(parse_error(""), "t.lab: no labels (the file is empty or blank)");
  EXPECT_EQ(parse_error("\n \r\n\t\n"), "t.lab: no labels (the file is empty or blank)");
}

TEST(HtkLabel, FormatsOneLabelPerLine) {
  const std::vector<Label> labels{{0, 50000, "sil", std::nullopt}, {60000, 70000, "a+b", -0.125}};
  EXPECT_EQ(format_labels(labels), "0 50000 sil\n60000 70000 a+b -0.125\n");
}

TEST(HtkLabel, FormatThenParseIsIdentity) {
  const std::vector<Label> labels{
      {0, 1, "a", 0.1},
      {1, 2, "b", -1e300},
      {5, 9223372036854775807, "x^y-z+w=v@1_2/A:3", std::nullopt},
  };
  EXPECT_EQ(parse_labels(format_labels(labels), "t.lab"), labels);
}

TEST(HtkLabel, FormatRejectsWhatCannotBeReadBack) {
  auto message = [](std::vector<Label> labels) {
    try {
      format_labels(labels);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message({}), "labels: no labels to write");
  EXPECT_EQ(message({{0, 1, "a b", {}}}), "labels: label 1: the name 'a b' contains whitespace");
  EXPECT_EQ(message({{0, 1, "", {}}}), "labels: label 1: the name is empty");
  EXPECT_EQ(message({{-1, 1, "a", {}}}), "labels: label 1: start time -1 is negative");
  EXPECT_EQ(message({{0, 1, "a", {}}, {0, 2, "b", {}}}),
            "labels: label 2: label starts at 0, before the previous label ends at 1 (labels must "
            "be sorted and must not overlap)");
  EXPECT_EQ(message({{0, 1, "a", std::numeric_limits<double>::infinity()}}),
            "labels: label 1: the score is not finite");
}

class HtkLabelFiles : public ::testing::Test {
 protected:
  ScratchDir dir_{"htk_label"};
};

TEST_F(HtkLabelFiles, WriteThenReadRoundTrips) {
  const std::vector<Label> labels{{0, 50000, "sil", -3.5}, {50000, 120000, "laugh", -7.25}};
  const auto path = dir_ / "sub" / "a.lab";
  write_labels(path, labels);
  EXPECT_EQ(read_file(path), "0 50000 sil -3.5\n50000 120000 laugh -7.25\n");
  EXPECT_EQ(read_labels(path), labels);
}

TEST_F(HtkLabelFiles, FailedWriteLeavesNothingBehind) {
  const auto path = dir_ / "a.lab";
  EXPECT_THROW(write_labels(path, {{0, 1, "a b", {}}}), Error);
  EXPECT_EQ(dir_.entries(), 0u);
}

TEST_F(HtkLabelFiles, ReadErrorsNameThePath) {
  const auto path = dir_ / "bad.lab";
  write_file(path, "0 10 a\n5 20 b\n");
  try {
    read_labels(path);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), StartsWith(path.string() + ":2: label starts at 5"));
  }
}

TEST(HtkLabelDuration, AcceptsLabelsWithinTheTolerance) {
  const std::vector<Label> labels{{0, 100, "a", {}}, {100, 1050, "b", {}}};
  EXPECT_NO_THROW(check_labels_within(labels, 1000, 50, "t.wav"));
  EXPECT_NO_THROW(check_labels_within(labels, 1050, 0, "t.wav"));
  EXPECT_NO_THROW(check_labels_within(labels, 5000, 0, "t.wav"));
}

TEST(HtkLabelDuration, RejectsLabelsBeyondTheTolerance) {
  const std::vector<Label> labels{{0, 100, "a", {}}, {100, 10'050'000, "b", {}}};
  try {
    check_labels_within(labels, 10'000'000, 49'999, "t.wav");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "t.wav: label 2 ('b') ends at 10050000 (1.005 s), beyond the duration 10000000 (1 "
              "s) by more than 49999 (0.0049999 s)");
  }
}

TEST(HtkLabelDuration, RejectsNegativeArguments) {
  EXPECT_THROW(check_labels_within({}, -1, 0, "t.wav"), Error);
  EXPECT_THROW(check_labels_within({}, 0, -1, "t.wav"), Error);
}

TEST(HtkTime, ConvertsSecondsToNearestUnit) {
  EXPECT_EQ(to_htk_units(0.005), 50000);
  EXPECT_EQ(to_htk_units(1.23456789), 12345679);  // 12345678.9 rounds up
  EXPECT_EQ(to_htk_units(1.23456784), 12345678);  // 12345678.4 rounds down
  EXPECT_EQ(to_htk_units(-2.0), -20000000);
  EXPECT_EQ(to_htk_units(0.0), 0);
  EXPECT_DOUBLE_EQ(to_seconds(50000), 0.005);
  EXPECT_DOUBLE_EQ(to_seconds(-25), -2.5e-6);
  EXPECT_EQ(to_htk_units(to_seconds(123456789)), 123456789);
}

TEST(HtkTime, RejectsTimesOutOfRange) {
  EXPECT_THROW(to_htk_units(std::numeric_limits<double>::quiet_NaN()), Error);
  EXPECT_THROW(to_htk_units(std::numeric_limits<double>::infinity()), Error);
  EXPECT_THROW(to_htk_units(1e12), Error);
  EXPECT_EQ(to_htk_units(9e11), 9'000'000'000'000'000'000);
}

}  // namespace
}  // namespace lasyn
