#include "formats/bvh.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/error.hpp"
#include "core/files.hpp"
#include "core/rng.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {
using testing_support::ScratchDir;

// Line numbers matter: the error tests below refer to them.
constexpr const char* kTwoJoints =
    "HIERARCHY\n"                                                                 // 1
    "ROOT Hips\n"                                                                 // 2
    "{\n"                                                                         // 3
    "\tOFFSET 1 2 3\n"                                                            // 4
    "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"  // 5
    "\tJOINT Chest\n"                                                             // 6
    "\t{\n"                                                                       // 7
    "\t\tOFFSET 0 5 0\n"                                                          // 8
    "\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"                              // 9
    "\t\tEnd Site\n"                                                              // 10
    "\t\t{\n"                                                                     // 11
    "\t\t\tOFFSET 0 3 0\n"                                                        // 12
    "\t\t}\n"                                                                     // 13
    "\t}\n"                                                                       // 14
    "}\n"                                                                         // 15
    "MOTION\n"                                                                    // 16
    "Frames: 2\n"                                                                 // 17
    "Frame Time: 0.0083333\n"                                                     // 18
    "0 1 2 3 4 5 6 7 8\n"                                                         // 19
    "-1 -2 -3 -4 -5 -6 -7 -8 -9\n";                                               // 20

Bvh parse(const std::string& text) { return parse_bvh(text, "test.bvh"); }

// kTwoJoints with exactly one occurrence of `from` replaced by `to`.
std::string variant(const std::string& from, const std::string& to) {
  std::string text = kTwoJoints;
  const std::size_t at = text.find(from);
  // Called while the test cases are built, before any test runs: a mistake here must be loud.
  if (at == std::string::npos || text.find(from, at + 1) != std::string::npos) {
    throw std::logic_error("'" + from + "' does not occur exactly once");
  }
  return text.replace(at, from.size(), to);
}

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const Error& error) {
    return error.what();
  }
  return "(no error)";
}

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

void expect_same_vector(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(same_bits(a[i], b[i])) << a[i] << " vs " << b[i];
}

void expect_same_bvh(const Bvh& a, const Bvh& b) {
  ASSERT_EQ(a.joints.size(), b.joints.size());
  for (std::size_t j = 0; j < a.joints.size(); ++j) {
    SCOPED_TRACE("joint " + std::to_string(j));
    const BvhJoint& x = a.joints[j];
    const BvhJoint& y = b.joints[j];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.parent, y.parent);
    expect_same_vector(x.offset, y.offset);
    EXPECT_EQ(x.channels, y.channels);
    ASSERT_EQ(x.end_site.has_value(), y.end_site.has_value());
    if (x.end_site) expect_same_vector(*x.end_site, *y.end_site);
    EXPECT_EQ(x.first_channel, y.first_channel);
  }
  EXPECT_TRUE(same_bits(a.frame_time, b.frame_time));
  EXPECT_EQ(a.frame_count, b.frame_count);
  ASSERT_EQ(a.motion.size(), b.motion.size());
  for (std::size_t i = 0; i < a.motion.size(); ++i) {
    ASSERT_TRUE(same_bits(a.motion[i], b.motion[i])) << "value " << i;
  }
}

using C = BvhChannel;

TEST(BvhParse, ReadsHierarchyAndMotion) {
  const Bvh bvh = parse(kTwoJoints);
  ASSERT_EQ(bvh.joints.size(), 2u);
  const BvhJoint& hips = bvh.joints[0];
  EXPECT_EQ(hips.name, "Hips");
  EXPECT_EQ(hips.parent, -1);
  EXPECT_EQ(hips.offset, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(hips.channels, (std::vector<C>{C::Xposition, C::Yposition, C::Zposition, C::Zrotation,
                                           C::Xrotation, C::Yrotation}));
  EXPECT_FALSE(hips.end_site.has_value());
  EXPECT_EQ(hips.first_channel, 0u);
  const BvhJoint& chest = bvh.joints[1];
  EXPECT_EQ(chest.name, "Chest");
  EXPECT_EQ(chest.parent, 0);
  EXPECT_EQ(chest.offset, Eigen::Vector3d(0, 5, 0));
  EXPECT_EQ(chest.channels, (std::vector<C>{C::Zrotation, C::Xrotation, C::Yrotation}));
  ASSERT_TRUE(chest.end_site.has_value());
  EXPECT_EQ(*chest.end_site, Eigen::Vector3d(0, 3, 0));
  EXPECT_EQ(chest.first_channel, 6u);

  EXPECT_EQ(bvh.channel_count(), 9u);
  EXPECT_EQ(bvh.frame_count, 2u);
  EXPECT_EQ(bvh.frame_time, 0.0083333);
  EXPECT_THAT(bvh.frame(0), testing::ElementsAre(0, 1, 2, 3, 4, 5, 6, 7, 8));
  EXPECT_THAT(bvh.frame(1), testing::ElementsAre(-1, -2, -3, -4, -5, -6, -7, -8, -9));
  EXPECT_EQ(bvh.find_joint("Chest"), 1);
  EXPECT_EQ(bvh.find_joint("Head"), std::nullopt);
}

TEST(BvhParse, ToleratesLayoutVariations) {
  // CRLF, tabs and spaces, braces against names or sharing lines, blank lines, trailing blanks,
  // a leading '+' and a bare leading '.' in numbers.
  const std::string text =
      "\r\n  HIERARCHY  \r\nROOT Hips{\r\n   OFFSET\t1 2 +3\t \r\n"
      "CHANNELS 6 Xposition Yposition Zposition\r\n Zrotation Xrotation Yrotation\r\n\r\n"
      "\tJOINT Chest {  OFFSET 0 5 0 CHANNELS 3 Zrotation Xrotation Yrotation\r\n"
      "End Site{OFFSET 0 3 0}}\r\n}\r\n\r\nMOTION\r\nFrames:\t2\r\nFrame  Time:   .0083333 \r\n"
      "\r\n0 1 2 3 4 5 6 7 8  \r\n\r\n\t-1 -2 -3 -4 -5 -6 -7 -8 -9\r\n\r\n   \r\n";
  expect_same_bvh(parse(text), parse(kTwoJoints));
}

TEST(BvhParse, ReadsMultipleRootsUnusualOrdersAndJointsWithoutChannels) {
  const Bvh bvh = parse(
      "HIERARCHY\nROOT A\n{\n OFFSET 0 0 0\n CHANNELS 3 Yrotation Xposition Zrotation\n"
      " JOINT B\n {\n  OFFSET 1 0 0\n  CHANNELS 0\n }\n JOINT C\n {\n  OFFSET 0 1 0\n }\n}\n"
      "ROOT D\n{\n OFFSET 5 5 5\n CHANNELS 1 Zposition\n End Site\n {\n  OFFSET 0 0 1\n }\n}\n"
      "MOTION\nFrames: 1\nFrame Time: 0.04\n10 20 30 40\n");
  ASSERT_EQ(bvh.joints.size(), 4u);
  EXPECT_EQ(bvh.joints[0].channels, (std::vector<C>{C::Yrotation, C::Xposition, C::Zrotation}));
  EXPECT_EQ(bvh.joints[1].parent, 0);
  EXPECT_TRUE(bvh.joints[1].channels.empty());
  EXPECT_EQ(bvh.joints[2].parent, 0);
  EXPECT_TRUE(bvh.joints[2].channels.empty());
  EXPECT_EQ(bvh.joints[3].name, "D");
  EXPECT_EQ(bvh.joints[3].parent, -1);
  EXPECT_EQ(bvh.joints[3].first_channel, 3u);
  EXPECT_EQ(bvh.joints[3].end_site, Eigen::Vector3d(0, 0, 1));
  EXPECT_THAT(bvh.frame(0), testing::ElementsAre(10, 20, 30, 40));
}

TEST(BvhParse, ZeroFramesNeedNoFrameLines) {
  const std::string header = variant("Frames: 2", "Frames: 0");
  const Bvh bvh = parse(header.substr(0, header.find("0 1 2 3")));
  EXPECT_EQ(bvh.frame_count, 0u);
  EXPECT_TRUE(bvh.motion.empty());
}

TEST(BvhParse, DeepNestingDoesNotRecurse) {
  constexpr int kDepth = 100000;
  std::string text = "HIERARCHY\n";
  for (int i = 0; i < kDepth; ++i) {
    text += (i == 0 ? "ROOT j" : "JOINT j") + std::to_string(i) +
            "{OFFSET 0 1 0 CHANNELS 1 Xrotation\n";
  }
  text += std::string(kDepth, '}') + "\nMOTION\nFrames: 1\nFrame Time: 1\n";
  for (int i = 0; i < kDepth; ++i) text += "0 ";
  const Bvh bvh = parse(text);
  ASSERT_EQ(bvh.joints.size(), static_cast<std::size_t>(kDepth));
  EXPECT_EQ(bvh.joints.back().parent, kDepth - 2);
  expect_same_bvh(parse(format_bvh(bvh)), bvh);
}

struct ErrorCase {
  const char* name;
  std::string text;
  std::string message;
};

void PrintTo(const ErrorCase& c, std::ostream* out) { *out << c.name; }

class BvhParseError : public testing::TestWithParam<ErrorCase> {};

TEST_P(BvhParseError, NamesFileLineAndProblem) {
  EXPECT_EQ(error_of(GetParam().text), GetParam().message);
}

const std::string kBaseText = kTwoJoints;

INSTANTIATE_TEST_SUITE_P(
    Malformed, BvhParseError,
    testing::Values(
        ErrorCase{"empty", "", "test.bvh:1: empty file"},
        ErrorCase{"blank", "\n \n\t\n", "test.bvh:3: empty file"},
        ErrorCase{"no_header", variant("HIERARCHY", "HIERARCHIE"),
                  "test.bvh:1: expected HIERARCHY, found 'HIERARCHIE'"},
        ErrorCase{"unknown_keyword", variant("\t\tCHANNELS 3", "\t\tCHANNEL 3"),
                  "test.bvh:9: unknown keyword 'CHANNEL' in joint 'Chest'"},
        ErrorCase{"unknown_top_level", variant("MOTION", "JOINT X"),
                  "test.bvh:16: expected ROOT or MOTION, found 'JOINT'"},
        ErrorCase{"missing_open_brace", variant("Chest\n\t{\n", "Chest\n"),
                  "test.bvh:7: expected '{' after JOINT 'Chest', found 'OFFSET'"},
        ErrorCase{"missing_close_brace", variant("\t}\n}\n", "}\n"),
                  "test.bvh:15: missing '}' of joint 'Hips' opened at line 2"},
        ErrorCase{"missing_close_brace_at_end", kBaseText.substr(0, kBaseText.find("\t}\n}")),
                  "test.bvh:13: missing '}' of joint 'Chest' opened at line 6"},
        ErrorCase{"unclosed_end_site", kBaseText.substr(0, kBaseText.find("\t\t}\n")),
                  "test.bvh:12: missing '}' of the End Site of joint 'Chest' opened at line 10"},
        ErrorCase{"stray_close_brace", variant("}\nMOTION", "}\n}\nMOTION"),
                  "test.bvh:16: expected ROOT or MOTION, found '}'"},
        ErrorCase{"end_without_site", variant("End Site", "End Sight"),
                  "test.bvh:10: expected 'Site' after 'End', found 'Sight'"},
        ErrorCase{"duplicate_channel",
                  variant("3 Zrotation Xrotation Yrotation", "3 Zrotation Xrotation Zrotation"),
                  "test.bvh:9: duplicate channel 'Zrotation' in joint 'Chest'"},
        ErrorCase{"unknown_channel",
                  variant("3 Zrotation Xrotation Yrotation", "3 Zrotation Wrotation Yrotation"),
                  "test.bvh:9: unknown channel 'Wrotation' in joint 'Chest'"},
        ErrorCase{"too_many_channels", variant("CHANNELS 3", "CHANNELS 7"),
                  "test.bvh:9: CHANNELS of joint 'Chest' needs a count from 0 to 6, found '7'"},
        ErrorCase{"channel_count_garbage", variant("CHANNELS 3", "CHANNELS three"),
                  "test.bvh:9: CHANNELS of joint 'Chest' needs a count from 0 to 6, found 'three'"},
        ErrorCase{"second_channels", variant("\t\tEnd Site", "\t\tCHANNELS 0\n\t\tEnd Site"),
                  "test.bvh:10: second CHANNELS in joint 'Chest'"},
        ErrorCase{"few_channel_values",
                  variant("-1 -2 -3 -4 -5 -6 -7 -8 -9", "-1 -2 -3 -4 -5 -6 -7 -8"),
                  "test.bvh:20: expected 9 channel values, found 8"},
        ErrorCase{"many_channel_values", variant("0 1 2 3 4 5 6 7 8", "0 1 2 3 4 5 6 7 8 9 10"),
                  "test.bvh:19: expected 9 channel values, found 11"},
        ErrorCase{"truncated", variant("Frames: 2", "Frames: 3"),
                  "test.bvh:20: truncated: Frames: declares 3 frames but only 2 follow"},
        ErrorCase{
            "huge_frame_count", variant("Frames: 2", "Frames: 1000000000000"),
            "test.bvh:20: truncated: Frames: declares 1000000000000 frames but only 2 follow"},
        ErrorCase{"tiny_file_huge_frame_count",
                  "HIERARCHY ROOT a{OFFSET 0 0 0 CHANNELS 1 Xposition}\nMOTION Frames: "
                  "1000000000000 Frame Time: 1\n1\n",
                  "test.bvh:3: truncated: Frames: declares 1000000000000 frames but only 1 follow"},
        ErrorCase{"incomplete_surplus_line", kBaseText + "\n1 2 3\n",
                  "test.bvh:22: expected 9 channel values, found 3"},
        ErrorCase{"nan_value", variant("0 1 2 3", "0 1 nan 3"),
                  "test.bvh:19: invalid channel value 'nan' (column 3)"},
        ErrorCase{"inf_value", variant("-5 -6", "-5 -inf"),
                  "test.bvh:20: invalid channel value '-inf' (column 6)"},
        ErrorCase{"garbage_value", variant("0 1 2 3", "0 1.5x 2 3"),
                  "test.bvh:19: invalid channel value '1.5x' (column 2)"},
        ErrorCase{"huge_value", variant("0 1 2 3", "0 1e999 2 3"),
                  "test.bvh:19: invalid channel value '1e999' (column 2)"},
        ErrorCase{"nan_offset", variant("OFFSET 1 2 3", "OFFSET 1 nan 3"),
                  "test.bvh:4: expected a number for the OFFSET of joint 'Hips', found 'nan'"},
        ErrorCase{
            "short_offset", variant("OFFSET 0 5 0", "OFFSET 0 5"),
            "test.bvh:9: expected a number for the OFFSET of joint 'Chest', found 'CHANNELS'"},
        ErrorCase{"zero_frame_time", variant("Frame Time: 0.0083333", "Frame Time: 0"),
                  "test.bvh:18: Frame Time must be positive, found '0'"},
        ErrorCase{"negative_frame_time", variant("Frame Time: 0.0083333", "Frame Time: -0.01"),
                  "test.bvh:18: Frame Time must be positive, found '-0.01'"},
        ErrorCase{"nan_frame_time", variant("Frame Time: 0.0083333", "Frame Time: nan"),
                  "test.bvh:18: Frame Time: needs a number, found 'nan'"},
        ErrorCase{"inf_frame_time", variant("Frame Time: 0.0083333", "Frame Time: inf"),
                  "test.bvh:18: Frame Time: needs a number, found 'inf'"},
        ErrorCase{"missing_frame_time", variant("Frame Time: 0.0083333", "Frame Time:"),
                  "test.bvh:18: Frame Time: has no value"},
        ErrorCase{"missing_frame_count", variant("Frames: 2", "Frames:"),
                  "test.bvh:17: Frames: has no value"},
        ErrorCase{"trailing_after_frame_time",
                  variant("Frame Time: 0.0083333", "Frame Time: 0.01 0.02"),
                  "test.bvh:18: unexpected '0.02' after the frame time"},
        ErrorCase{"negative_frame_count", variant("Frames: 2", "Frames: -1"),
                  "test.bvh:17: negative frame count -1"},
        ErrorCase{"fractional_frame_count", variant("Frames: 2", "Frames: 2.5"),
                  "test.bvh:17: Frames: needs a whole number, found '2.5'"},
        ErrorCase{"overflowing_frame_count", variant("Frames: 2", "Frames: 99999999999999999999"),
                  "test.bvh:17: Frames: needs a whole number, found '99999999999999999999'"},
        ErrorCase{"missing_frames", variant("Frames: 2", "Frame: 2"),
                  "test.bvh:17: expected 'Frames:' after MOTION, found 'Frame:'"},
        ErrorCase{"missing_motion", kBaseText.substr(0, kBaseText.find("MOTION")),
                  "test.bvh:15: missing MOTION section"},
        ErrorCase{"no_root", "HIERARCHY\nMOTION\nFrames: 0\nFrame Time: 1\n",
                  "test.bvh:2: HIERARCHY has no ROOT"},
        ErrorCase{"joint_without_name", variant("JOINT Chest", "JOINT"),
                  "test.bvh:6: JOINT with no name"},
        ErrorCase{"root_without_name", variant("ROOT Hips\n{", "ROOT {"),
                  "test.bvh:2: ROOT with no name"},
        ErrorCase{"name_at_end", "HIERARCHY\nROOT", "test.bvh:2: ROOT with no name"},
        ErrorCase{"duplicate_joint_name", variant("JOINT Chest", "JOINT Hips"),
                  "test.bvh:6: duplicate joint name 'Hips' (first at line 2)"},
        ErrorCase{"joint_without_offset", variant("\t\tOFFSET 0 5 0\n", ""),
                  "test.bvh:13: joint 'Chest' has no OFFSET"},
        ErrorCase{"second_offset",
                  variant("\t\tOFFSET 0 5 0\n", "\t\tOFFSET 0 5 0\n\t\tOFFSET 0 5 0\n"),
                  "test.bvh:9: second OFFSET in joint 'Chest'"},
        ErrorCase{"end_site_without_offset", variant("\t\t\tOFFSET 0 3 0\n", ""),
                  "test.bvh:12: the End Site of joint 'Chest' has no OFFSET"},
        ErrorCase{"end_site_with_joint", variant("\t\t\tOFFSET 0 3 0\n", "\t\t\tJOINT X\n"),
                  "test.bvh:12: unknown keyword 'JOINT' in the End Site of joint 'Chest'"},
        ErrorCase{"second_end_site", variant("\t}\n}", "\t\tEnd Site { OFFSET 0 0 0 }\n\t}\n}"),
                  "test.bvh:14: second End Site in joint 'Chest'"},
        ErrorCase{"frames_without_channels",
                  "HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\n}\nMOTION\nFrames: 1\nFrame Time: 1\n\n",
                  "test.bvh:8: Frames: 1 but the hierarchy has no channels"}),
    [](const testing::TestParamInfo<ErrorCase>& info) { return std::string(info.param.name); });

// Like assimp, complete frame lines beyond the declared count are checked, counted and ignored.
TEST(BvhParse, CountsAndIgnoresSurplusFrames) {
  const Bvh bvh = parse_bvh(kBaseText + "9 8 7 6 5 4 3 2 1\n\n9 8 7 6 5 4 3 2 1\n", "test.bvh");
  EXPECT_EQ(bvh.frame_count, 2u);
  EXPECT_EQ(bvh.motion.size(), 2u * 9u);
  EXPECT_EQ(bvh.surplus_frames, 2u);
  EXPECT_EQ(parse_bvh(kBaseText, "test.bvh").surplus_frames, 0u);
}

TEST(BvhFormat, WritesTheConventionalLayout) {
  EXPECT_EQ(format_bvh(parse(kTwoJoints)),
            "HIERARCHY\n"
            "ROOT Hips\n"
            "{\n"
            "\tOFFSET 1 2 3\n"
            "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
            "\tJOINT Chest\n"
            "\t{\n"
            "\t\tOFFSET 0 5 0\n"
            "\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
            "\t\tEnd Site\n"
            "\t\t{\n"
            "\t\t\tOFFSET 0 3 0\n"
            "\t\t}\n"
            "\t}\n"
            "}\n"
            "MOTION\n"
            "Frames: 2\n"
            "Frame Time: 0.0083333\n"
            "0 1 2 3 4 5 6 7 8\n"
            "-1 -2 -3 -4 -5 -6 -7 -8 -9\n");
}

// Any finite double, from its bits: subnormals, -0, huge and tiny magnitudes all occur.
double random_double(Rng& rng) {
  if (rng.chance(0.5)) return rng.uniform(-200.0, 200.0);
  while (true) {
    const double value = std::bit_cast<double>(rng.next_u64());
    if (std::isfinite(value)) return value;
  }
}

Eigen::Vector3d random_vector(Rng& rng) {
  return {random_double(rng), random_double(rng), random_double(rng)};
}

std::vector<BvhChannel> random_channels(Rng& rng) {
  std::vector<BvhChannel> all = {C::Xposition, C::Yposition, C::Zposition,
                                 C::Xrotation, C::Yrotation, C::Zrotation};
  for (std::size_t i = all.size() - 1; i > 0; --i) {
    std::swap(all[i], all[static_cast<std::size_t>(rng.integer(0, static_cast<int>(i)))]);
  }
  all.resize(static_cast<std::size_t>(rng.integer(0, 6)));
  return all;
}

// A random Bvh in the joint order parse_bvh produces: each joint's parent is the root of a new
// tree or one of the joints still open above it.
Bvh random_bvh(Rng& rng) {
  Bvh bvh;
  std::vector<int> open;
  const int joints = rng.integer(1, 30);
  std::size_t column = 0;
  for (int j = 0; j < joints; ++j) {
    if (j > 0) open.resize(static_cast<std::size_t>(rng.integer(0, static_cast<int>(open.size()))));
    BvhJoint joint;
    joint.name = "j" + std::to_string(j) + (rng.chance(0.5) ? "_L:x.y#" : "");
    joint.parent = open.empty() ? -1 : open.back();
    joint.offset = random_vector(rng);
    joint.channels = random_channels(rng);
    if (rng.chance(0.3)) joint.end_site = random_vector(rng);
    joint.first_channel = column;
    column += joint.channels.size();
    bvh.joints.push_back(std::move(joint));
    open.push_back(j);
  }
  bvh.frame_time = rng.chance(0.5) ? 0.01 : rng.uniform(1e-6, 1.0);
  bvh.frame_count = column == 0 ? 0 : static_cast<std::size_t>(rng.integer(0, 12));
  for (std::size_t i = 0; i < bvh.frame_count * column; ++i)
    bvh.motion.push_back(random_double(rng));
  return bvh;
}

TEST(BvhFormat, RoundTripsRandomHierarchiesExactly) {
  Rng rng(20240611);
  for (int trial = 0; trial < 300; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const Bvh original = random_bvh(rng);
    const std::string text = format_bvh(original);
    const Bvh parsed = parse(text);
    expect_same_bvh(parsed, original);
    EXPECT_EQ(format_bvh(parsed), text);
    if (testing::Test::HasFailure()) break;
  }
}

std::string format_error_of(const Bvh& bvh) {
  try {
    format_bvh(bvh);
  } catch (const Error& error) {
    return error.what();
  }
  return "(no error)";
}

TEST(BvhFormat, RefusesWhatCouldNotBeReadBack) {
  const Bvh good = parse(kTwoJoints);
  Bvh bad = good;
  bad.joints[1].name = "Hips";
  EXPECT_EQ(format_error_of(bad), "format_bvh: duplicate joint name 'Hips'");
  bad = good;
  bad.joints[1].name = "Left Arm";
  EXPECT_EQ(format_error_of(bad), "format_bvh: joint name 'Left Arm' is not a single word");
  bad = good;
  bad.motion.pop_back();
  EXPECT_EQ(format_error_of(bad),
            "format_bvh: 17 motion values do not make 2 frames of 9 channels");
  bad = good;
  bad.motion[3] = std::nan("");
  EXPECT_EQ(format_error_of(bad), "format_bvh: non-finite motion value");
  bad = good;
  bad.frame_time = 0;
  EXPECT_EQ(format_error_of(bad), "format_bvh: frame time 0 is not positive");
  bad = good;
  bad.joints[1].first_channel = 3;
  EXPECT_EQ(format_error_of(bad), "format_bvh: joint 'Chest' has first_channel 3 instead of 6");
  bad = good;
  bad.joints[1].parent = 1;
  EXPECT_EQ(format_error_of(bad), "format_bvh: joint 'Chest' has an invalid parent");

  // Joint 2's parent (0) was closed when root 1 began: not the order a file lists joints in.
  bad = good;
  bad.joints[1].parent = -1;
  bad.joints.push_back(BvhJoint{"Late", 0, Eigen::Vector3d::Zero(), {}, std::nullopt, 9});
  EXPECT_EQ(format_error_of(bad), "format_bvh: joint 'Late' does not follow its parent's subtree");
}

TEST(BvhFile, WritesAtomicallyAndReadsBack) {
  const ScratchDir directory("bvh");
  const std::filesystem::path path = directory / "sub" / "motion.bvh";
  const Bvh bvh = parse(kTwoJoints);
  write_bvh(path, bvh);
  expect_same_bvh(read_bvh(path), bvh);
  EXPECT_EQ(read_file(path), format_bvh(bvh));

  Bvh bad = bvh;
  bad.motion.clear();
  EXPECT_THROW(write_bvh(path, bad), Error);
  expect_same_bvh(read_bvh(path), bvh);  // untouched by the failed write
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& entry :
       std::filesystem::directory_iterator(path.parent_path())) {
    ++entries;
  }
  EXPECT_EQ(entries, 1u);  // no temporary left behind
}

TEST(BvhFile, ReadErrorsNameThePath) {
  const ScratchDir dir("bvh_bad");
  const std::filesystem::path path = dir / "bad.bvh";
  write_file(path, variant("Frames: 2", "Frames: -2"));
  try {
    read_bvh(path);
    ADD_FAILURE() << "no error";
  } catch (const Error& error) {
    EXPECT_EQ(std::string(error.what()), path.string() + ":17: negative frame count -2");
  }
}

TEST(Bvh, FrameAccessIsChecked) {
  Bvh bvh = parse(kTwoJoints);
  bvh.frame(1)[0] = 42;
  EXPECT_EQ(bvh.motion[9], 42);
  EXPECT_THROW(bvh.frame(2), Error);
  bvh.motion.resize(9);  // inconsistent with frame_count: frame 1 has no data
  EXPECT_THROW(std::as_const(bvh).frame(1), Error);
}

TEST(Bvh, ChannelNames) {
  EXPECT_EQ(channel_name(C::Xposition), "Xposition");
  EXPECT_EQ(channel_name(C::Zposition), "Zposition");
  EXPECT_EQ(channel_name(C::Yrotation), "Yrotation");
}

}  // namespace
}  // namespace lasyn
