#include "formats/live_link_face_csv.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/files.hpp"
#include "core/rng.hpp"
#include "tests/support/error_text.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {

using testing_support::error_of;
using testing_support::ScratchDir;

constexpr const char* kHeader =
    "Timecode,BlendShapeCount,EyeBlinkLeft,EyeLookDownLeft,EyeLookInLeft,EyeLookOutLeft,"
    "EyeLookUpLeft,EyeSquintLeft,EyeWideLeft,EyeBlinkRight,EyeLookDownRight,EyeLookInRight,"
    "EyeLookOutRight,EyeLookUpRight,EyeSquintRight,EyeWideRight,JawForward,JawRight,JawLeft,"
    "JawOpen,MouthClose,MouthFunnel,MouthPucker,MouthRight,MouthLeft,MouthSmileLeft,"
    "MouthSmileRight,MouthFrownLeft,MouthFrownRight,MouthDimpleLeft,MouthDimpleRight,"
    "MouthStretchLeft,MouthStretchRight,MouthRollLower,MouthRollUpper,MouthShrugLower,"
    "MouthShrugUpper,MouthPressLeft,MouthPressRight,MouthLowerDownLeft,MouthLowerDownRight,"
    "MouthUpperUpLeft,MouthUpperUpRight,BrowDownLeft,BrowDownRight,BrowInnerUp,BrowOuterUpLeft,"
    "BrowOuterUpRight,CheekPuff,CheekSquintLeft,CheekSquintRight,NoseSneerLeft,NoseSneerRight,"
    "TongueOut,HeadYaw,HeadPitch,HeadRoll,LeftEyeYaw,LeftEyePitch,LeftEyeRoll,RightEyeYaw,"
    "RightEyePitch,RightEyeRoll";

std::vector<LiveLinkFaceFrame> random_frames(std::size_t count, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<LiveLinkFaceFrame> frames(count);
  for (auto& frame : frames) {
    for (double& w : frame.shapes) w = rng.uniform();
    for (double& a : frame.angles) a = rng.uniform(-0.3, 0.3);
  }
  return frames;
}

std::string timecode(std::int64_t frame, int numerator, int denominator = 1) {
  return format_live_link_timecode(live_link_timecode(frame, {numerator, denominator}));
}

std::string first_line_of(const std::string& text) { return text.substr(0, text.find('\n')); }

std::string zero_values() {
  std::string values;
  for (int i = 0; i < 61; ++i) values += ",0";
  return values;
}

TEST(LiveLinkFaceCsv, HeaderIsExactlyLiveLinkFaces) {
  const std::string text = format_live_link_face_csv(random_frames(1, 1), {60, 1});
  EXPECT_EQ(first_line_of(text), kHeader);
}

TEST(LiveLinkFaceCsv, RowsStartWithTimecodeAndCount) {
  std::vector<LiveLinkFaceFrame> frames(2);
  frames[1].shapes[17] = 0.25;  // JawOpen
  frames[1].angles[0] = -0.125;
  const std::string text = format_live_link_face_csv(frames, {30, 1});
  const std::string zeros52 = [] {
    std::string s;
    for (int i = 0; i < 52; ++i) s += ",0";
    return s;
  }();
  std::string second = "00:00:00:01.000,61";
  for (int i = 0; i < 52; ++i) second += i == 17 ? ",0.25" : ",0";
  second += ",-0.125,0,0,0,0,0,0,0,0";
  EXPECT_EQ(text, std::string(kHeader) + "\n00:00:00:00.000,61" + zeros52 + ",0,0,0,0,0,0,0,0,0\n" +
                      second + "\n");
}

TEST(LiveLinkFaceCsv, TimecodesAtWholeRates) {
  EXPECT_EQ(timecode(0, 30), "00:00:00:00.000");
  EXPECT_EQ(timecode(29, 30), "00:00:00:29.000");
  EXPECT_EQ(timecode(30, 30), "00:00:01:00.000");
  EXPECT_EQ(timecode(30 * 3661 + 7, 30), "01:01:01:07.000");
  EXPECT_EQ(timecode(24, 25), "00:00:00:24.000");
  EXPECT_EQ(timecode(25 * 60, 25), "00:01:00:00.000");
  EXPECT_EQ(timecode(59, 60), "00:00:00:59.000");
  EXPECT_EQ(timecode(60 * 59 + 47, 60), "00:00:59:47.000");
  EXPECT_EQ(timecode(60 * 3600 * 100, 60), "100:00:00:00.000");
  // A rate below one frame a second: frame 1 at 2 s.
  EXPECT_EQ(timecode(1, 1, 2), "00:00:02:00.000");
}

// 29.97 is 30000/1001: the wall clock, with the fraction of a frame past the second.
TEST(LiveLinkFaceCsv, TimecodesAtNtscRateAreTheWallClock) {
  EXPECT_EQ(timecode(29, 30000, 1001), "00:00:00:29.000");    // 0.9676 s: 29 frames in
  EXPECT_EQ(timecode(30, 30000, 1001), "00:00:01:00.029");    // 1.001 s: 0.02997 frames in
  EXPECT_EQ(timecode(1000, 30000, 1001), "00:00:33:10.989");  // 33.3667 s: 10.989 frames in
  // 17982 frames take 599.9994 s, 17983 600.0328 s: the clock, not the frame count, sets SS.
  EXPECT_EQ(timecode(17982, 30000, 1001), "00:09:59:29.952");
  EXPECT_EQ(timecode(17983, 30000, 1001), "00:10:00:00.982");
}

TEST(LiveLinkFaceCsv, RoundTripsEveryValueBitForBit) {
  ScratchDir dir("live_link_face_csv");
  const auto frames = random_frames(200, 7);
  for (const LiveLinkFrameRate rate : {LiveLinkFrameRate{30, 1}, LiveLinkFrameRate{25, 1},
                                       LiveLinkFrameRate{30000, 1001}, LiveLinkFrameRate{60, 1}}) {
    const auto path = dir / "take.csv";
    write_live_link_face_csv(path, frames, rate);
    const LiveLinkFaceRecording read = read_live_link_face_csv(path);
    ASSERT_EQ(read.frames.size(), frames.size());
    EXPECT_EQ(read.frames, frames);
    for (std::size_t i = 0; i < frames.size(); ++i) {
      EXPECT_EQ(read.timecodes[i], live_link_timecode(static_cast<std::int64_t>(i), rate)) << i;
    }
    EXPECT_EQ(dir.entries(), 1u);  // no temporary file left behind
  }
}

TEST(LiveLinkFaceCsv, ReadsColumnsByNameInAnyOrderIgnoringOthers) {
  // The columns reversed, an extra one, CRLF line ends, a count of 52 and a short timecode.
  std::vector<std::string> names = {"Timecode", "BlendShapeCount"};
  for (auto name : kLiveLinkShapeNames) names.emplace_back(name);
  for (auto name : kLiveLinkAngleNames) names.emplace_back(name);
  names.emplace_back("Confidence");
  std::vector<std::string> values = {"12:27:47:47.169", "52"};
  for (int i = 0; i < 61; ++i) values.push_back(std::to_string(i) + ".5");
  values.emplace_back("high");
  std::string header, row;
  for (std::size_t i = names.size(); i-- > 0;) {
    header += names[i] + (i ? "," : "\r\n");
    row += values[i] + (i ? "," : "\r\n");
  }
  const auto recording = parse_live_link_face_csv(header + row + row, "take.csv");
  ASSERT_EQ(recording.frames.size(), 2u);
  EXPECT_EQ(recording.frames[1].shapes[0], 0.5);
  EXPECT_EQ(recording.frames[1].shapes[51], 51.5);
  EXPECT_EQ(recording.frames[1].angles[0], 52.5);
  EXPECT_EQ(recording.frames[1].angles[8], 60.5);
  EXPECT_EQ(recording.timecodes[0], (LiveLinkTimecode{12, 27, 47, 47, 169}));
  // A timecode with a one-digit hour and a one-digit fraction (tenths of a frame).
  const auto short_timecode = parse_live_link_face_csv(
      std::string(kHeader) + "\n1:02:03:04.5,61" + zero_values() + "\n", "short.csv");
  EXPECT_EQ(short_timecode.timecodes[0], (LiveLinkTimecode{1, 2, 3, 4, 500}));
}

// The header, a good frame on line 2 and on line 3 one with `timecode`, `count` and
// `bad_value` in value column `bad_column` (0 is EyeBlinkLeft, 60 RightEyeRoll).
std::string one_row_file(const std::string& timecode, const std::string& count,
                         std::size_t bad_column, const std::string& bad_value) {
  std::string row = timecode + "," + count;
  for (std::size_t i = 0; i < 61; ++i) row += "," + (i == bad_column ? bad_value : "0.5");
  return std::string(kHeader) + "\n00:00:00:00.000,61" + zero_values() + "\n" + row + "\n";
}

TEST(LiveLinkFaceCsv, BadInputNamesFileLineAndColumn) {
  EXPECT_EQ(error_of([] { parse_live_link_face_csv("", "a.csv"); }),
            "a.csv: empty file: no header line");
  EXPECT_EQ(error_of([] { parse_live_link_face_csv(std::string(kHeader) + "\n", "a.csv"); }),
            "a.csv: no frames after the header");
  EXPECT_EQ(error_of([] { parse_live_link_face_csv("Timecode,HeadYaw\n", "a.csv"); }),
            "a.csv:1: no column EyeBlinkLeft");
  EXPECT_EQ(error_of([] {
              parse_live_link_face_csv(
                  std::string(kHeader).substr(0, std::string(kHeader).rfind(',')) + "\n", "a.csv");
            }),
            "a.csv:1: no column RightEyeRoll");
  EXPECT_EQ(error_of([] {
              parse_live_link_face_csv(one_row_file("00:00:00:01.000", "61", 17, "x"), "b.csv");
            }),
            "b.csv:3: column 20 (JawOpen): 'x' is not a finite number");
  EXPECT_EQ(error_of([] {
              parse_live_link_face_csv(one_row_file("00:00:00:01.000", "61", 60, "inf"), "b.csv");
            }),
            "b.csv:3: column 63 (RightEyeRoll): 'inf' is not a finite number");
  EXPECT_EQ(error_of([] {
              parse_live_link_face_csv(one_row_file("00:00:00:01.000", "61", 0, ""), "b.csv");
            }),
            "b.csv:3: column 3 (EyeBlinkLeft): '' is not a finite number");
  EXPECT_EQ(error_of([] {
              parse_live_link_face_csv(one_row_file("00:60:00:01.000", "61", 0, "0"), "b.csv");
            }),
            "b.csv:3: column 1 (Timecode): '00:60:00:01.000' is not a timecode HH:MM:SS:FF.fff");
  EXPECT_EQ(error_of([] {
              parse_live_link_face_csv(one_row_file("00:00:00:01.0001", "61", 0, "0"), "b.csv");
            }),
            "b.csv:3: column 1 (Timecode): '00:00:00:01.0001' is not a timecode HH:MM:SS:FF.fff");
  EXPECT_EQ(
      error_of([] { parse_live_link_face_csv(one_row_file("00:00:01", "61", 0, "0"), "b.csv"); }),
      "b.csv:3: column 1 (Timecode): '00:00:01' is not a timecode HH:MM:SS:FF.fff");
  EXPECT_EQ(error_of([] {
              parse_live_link_face_csv(one_row_file("00:00:00:01.000", "-1", 0, "0"), "b.csv");
            }),
            "b.csv:3: column 2 (BlendShapeCount): '-1' is not a whole count");
  EXPECT_EQ(error_of([] {
              parse_live_link_face_csv(std::string(kHeader) + "\n00:00:00:00.000,61,0\n", "c.csv");
            }),
            "c.csv:2: 3 fields where the header has 63");
}

TEST(LiveLinkFaceCsv, WriterRefusesWhatTheReaderWould) {
  ScratchDir dir("live_link_face_csv_refused");
  auto frames = random_frames(3, 5);
  frames[2].angles[4] = std::numeric_limits<double>::quiet_NaN();
  const auto path = dir / "take.csv";
  EXPECT_EQ(error_of([&] {
              write_live_link_face_csv(path, frames, {30, 1});
            }),
            path.string() + ": frame 2: LeftEyePitch is not finite");
  EXPECT_EQ(error_of([&] {
              write_live_link_face_csv(path, {}, {30, 1});
            }),
            path.string() + ": no frames to write");
  EXPECT_EQ(error_of([&] {
              write_live_link_face_csv(path, random_frames(1, 1), {0, 1});
            }),
            path.string() + ": frame rate 0/1 is not positive");
  EXPECT_EQ(
      error_of([&] {
        write_live_link_face_csv(path, random_frames(1, 1), {1001, 1});
      }),
      path.string() + ": frame rate 1001/1 has more frames a second than a timecode holds (1000)");
  EXPECT_EQ(dir.entries(), 0u);
}

}  // namespace
}  // namespace lasyn
