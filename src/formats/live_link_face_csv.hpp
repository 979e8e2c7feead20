#pragma once

// Live Link Face's CSV recordings (Epic Games' iPhone app): one header line, then one line per
// frame.
//
//   Timecode,BlendShapeCount,EyeBlinkLeft,...,TongueOut,HeadYaw,HeadPitch,HeadRoll,
//   LeftEyeYaw,LeftEyePitch,LeftEyeRoll,RightEyeYaw,RightEyePitch,RightEyeRoll
//   00:00:00:01.000,61,0.25,...
//
// (the header is one line). BlendShapeCount is 61, the 52 ARKit coefficients and the 9 angles
// that follow the timecode and the count.
//
// Timecodes are HH:MM:SS:FF.fff. lasyn writes frame n of a video at rate num/den frames per
// second at the time t = n * den / num from 00:00:00:00.000: HH:MM:SS are t's whole hours,
// minutes and seconds, FF.fff is how many frames into that second t is (at the same rate), FF
// the whole frames and fff the thousandths of a frame, truncated. At whole rates (25, 30, 60)
// fff is always 000 and FF counts 0 .. rate - 1; at 30000/1001 (29.97) the timecode is the
// wall clock, not SMPTE drop-frame, so frame 30 is 00:00:01:00.029 (t = 1.001 s, 0.03 frames
// into the second). Live Link Face itself writes the time of day.
//
// Angles are in Live Link's unit, a half turn: degrees / 180, so that -1..1 is -180..180
// degrees. Unreal Engine's ARKit face support, which Live Link Face's curves come from, maps
// each rotator's -180..180 degrees to -1..1 by dividing by 180 (AppleARKitFaceSupport's
// ToBlendShapeMap); no documentation of the CSV itself says more.
//
// Signs, as lasyn writes them, about the axes of lasyn's head frame (x to the subject's left, y
// up, z forward out of the face; face/marker_set.hpp) and by the right-hand rule, as the BVH
// head pose's Euler angles are (face/face_motion.hpp):
//   yaw   about y: positive turns the face to the subject's left;
//   pitch about x: positive tips the face down (chin towards the chest);
//   roll  about z: positive tilts the head towards the subject's right shoulder.
// The eyes' yaw, pitch and roll are each eye's rotation in the head, with the same signs.
// Unreal's conversion negates yaw and roll when the app's mirroring is off, so recordings made
// with different settings can disagree in those two signs; the file does not say which it has.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace lasyn {

inline constexpr std::size_t kLiveLinkShapeCount = 52;
inline constexpr std::size_t kLiveLinkAngleCount = 9;

// The 52 ARKit coefficients' column names, in the app's order.
inline constexpr std::array<std::string_view, kLiveLinkShapeCount> kLiveLinkShapeNames = {
    "EyeBlinkLeft",
    "EyeLookDownLeft",
    "EyeLookInLeft",
    "EyeLookOutLeft",
    "EyeLookUpLeft",
    "EyeSquintLeft",
    "EyeWideLeft",
    "EyeBlinkRight",
    "EyeLookDownRight",
    "EyeLookInRight",
    "EyeLookOutRight",
    "EyeLookUpRight",
    "EyeSquintRight",
    "EyeWideRight",
    "JawForward",
    "JawRight",
    "JawLeft",
    "JawOpen",
    "MouthClose",
    "MouthFunnel",
    "MouthPucker",
    "MouthRight",
    "MouthLeft",
    "MouthSmileLeft",
    "MouthSmileRight",
    "MouthFrownLeft",
    "MouthFrownRight",
    "MouthDimpleLeft",
    "MouthDimpleRight",
    "MouthStretchLeft",
    "MouthStretchRight",
    "MouthRollLower",
    "MouthRollUpper",
    "MouthShrugLower",
    "MouthShrugUpper",
    "MouthPressLeft",
    "MouthPressRight",
    "MouthLowerDownLeft",
    "MouthLowerDownRight",
    "MouthUpperUpLeft",
    "MouthUpperUpRight",
    "BrowDownLeft",
    "BrowDownRight",
    "BrowInnerUp",
    "BrowOuterUpLeft",
    "BrowOuterUpRight",
    "CheekPuff",
    "CheekSquintLeft",
    "CheekSquintRight",
    "NoseSneerLeft",
    "NoseSneerRight",
    "TongueOut"};

inline constexpr std::array<std::string_view, kLiveLinkAngleCount> kLiveLinkAngleNames = {
    "HeadYaw",     "HeadPitch",   "HeadRoll",      "LeftEyeYaw",  "LeftEyePitch",
    "LeftEyeRoll", "RightEyeYaw", "RightEyePitch", "RightEyeRoll"};

struct LiveLinkFaceFrame {
  std::array<double, kLiveLinkShapeCount> shapes{};  // ARKit coefficients, nominally 0..1
  // kLiveLinkAngleNames' order; half turns (degrees / 180).
  std::array<double, kLiveLinkAngleCount> angles{};

  friend bool operator==(const LiveLinkFaceFrame&, const LiveLinkFaceFrame&) = default;
};

// A frame's time, HH:MM:SS:FF.fff; `thousandths` are of a frame.
struct LiveLinkTimecode {
  std::int64_t hours = 0;
  int minutes = 0, seconds = 0, frames = 0, thousandths = 0;

  friend bool operator==(const LiveLinkTimecode&, const LiveLinkTimecode&) = default;
};

// Frames per second as a fraction, as the video has it (30000/1001 for 29.97).
struct LiveLinkFrameRate {
  int numerator = 30;
  int denominator = 1;
};

struct LiveLinkFaceRecording {
  std::vector<LiveLinkTimecode> timecodes;  // one per frame, as the file has them
  std::vector<LiveLinkFaceFrame> frames;
};

inline constexpr double live_link_angle(double degrees) { return degrees / 180.0; }
inline constexpr double degrees_of_live_link_angle(double value) { return value * 180.0; }

// Frame `frame`'s timecode at `rate`, as described above. Throws Error for a negative frame or a
// rate that is not positive.
LiveLinkTimecode live_link_timecode(std::int64_t frame, LiveLinkFrameRate rate);
std::string format_live_link_timecode(const LiveLinkTimecode& timecode);  // 00:00:01:00.029

// The whole file: the header and one line per frame, at `rate`, values in the shortest form
// that reads back to the same double. Throws Error, naming `file`, for no frames, a value that
// is not finite or a bad rate. write_live_link_face_csv writes atomically.
std::string format_live_link_face_csv(const std::vector<LiveLinkFaceFrame>& frames,
                                      LiveLinkFrameRate rate,
                                      const std::string& file = "Live Link Face CSV");
void write_live_link_face_csv(const std::filesystem::path& path,
                              const std::vector<LiveLinkFaceFrame>& frames, LiveLinkFrameRate rate);

// Reads a recording. Columns are found by their exact names, in any order: Timecode and the 61
// value columns must all be there, once each; BlendShapeCount, if there, must be a whole number
// (other tools write 52 or 51 in it, which is not checked against anything); other columns are
// ignored, so files with extra data still read. Every value must be a finite number; the
// shapes are not held to 0..1 (solvers and smoothing overshoot). Errors name the file, the
// line and the column ("take.csv:12: column 20 (JawOpen): 'x' is not a finite number"). A
// header without frames is an error. A timecode is H:MM:SS:FF with an optional .f to .fff (a
// decimal fraction of a frame): hours any whole number, minutes and seconds 0..59, frames
// 0..999.
LiveLinkFaceRecording parse_live_link_face_csv(std::string_view text, const std::string& file);
LiveLinkFaceRecording read_live_link_face_csv(const std::filesystem::path& path);

}  // namespace lasyn
