#pragma once

// `lasyn grid`: the four stimuli of one laugh side by side, to check them before a perception
// test (are the four conditions what they claim, in sync, of the same length?).
//
// Inputs: STIM/C1/NAME.mp4 .. STIM/C4/NAME.mp4, which must agree in picture size, frame rate and
// frame count (a file that differs from C1 is named in the error, as is a missing one).
//
// Grid video: 2 x 2 quadrants at the stimuli's own size, laid out as the paper's table of
//   conditions: C1 top-left, C2 top-right, C3 bottom-left, C4 bottom-right, each labelled
//   "C2  original motion · synthesized audio" on a translucent dark band along its top, in
//   DejaVu Sans at about 1/20 of the quadrant's height (smaller to fit its width, 9 px at
//   least; just "C2" when the words do not fit even so). Same frame rate and
//   frame count as the stimuli. Sound: one condition's track (C1 by default), or "turns": the
//   grid plays four times in a row with C1's, C2's, C3's and C4's sound, the quadrant being
//   heard framed in amber and captioned "now hearing C3". Each turn's sound is cut or padded
//   with silence to exactly the video's duration (frames / fps, at 48 kHz), so every turn
//   starts on a frame boundary.
// Contact sheet (PNG): one row per condition, C1 to C4, one column per sampled frame, the same
//   frames in every row: K frames evenly spaced from the first to the last (K at most the frame
//   count; one frame: the middle one), each scaled down to a thumbnail (area average of sRGB
//   code values; never scaled up). Layout, in pixels, with TW x TH the thumbnail size:
//     width  = kSheetLabelWidth + kSheetGap + K (TW + kSheetGap)
//     height = kSheetHeaderHeight + 4 (TH + kSheetGap)
//   row labels ("C2", "original motion", "synthesized audio") on the left, each column's time
//   ("0.48 s") above it, the utterance's name in the top-left corner.
#include <array>
#include <filesystem>
#include <string>
#include <utility>

#include "formats/work_layout.hpp"
#include "render/film/frame_buffers.hpp"

namespace lasyn {

enum class GridAudio { C1, C2, C3, C4, Turns };

// "C1" .. "C4" or "turns"; throws Error for anything else.
GridAudio parse_grid_audio(const std::string& text);

struct GridOptions {
  std::string utterance;      // NAME of the layout's STIMULI/Cn/NAME.mp4
  std::filesystem::path out;  // the grid video (MP4)
  GridAudio audio = GridAudio::C1;
  std::filesystem::path sheet;  // contact sheet PNG; empty: `out` with the extension .png
  int sheet_frames = 6;         // K, at least 1
  int thumbnail_width = 240;    // at least 16; the stimuli's width when they are narrower
  int crf = 18;
  std::string preset = "medium";
};

struct GridResult {
  std::filesystem::path out, sheet;
  int width = 0, height = 0;  // of the grid video
  int frames = 0;             // of the grid video (4 x the stimuli's in turns mode)
  int stimulus_frames = 0;
  int fps_numerator = 0, fps_denominator = 1;
  int sheet_width = 0, sheet_height = 0, sheet_columns = 0;
  GridAudio audio = GridAudio::C1;
};

inline constexpr int kSheetLabelWidth = 200;
inline constexpr int kSheetHeaderHeight = 32;
inline constexpr int kSheetGap = 8;

// The four stimuli of one laugh: STIM/C1/NAME.mp4 .. STIM/C4/NAME.mp4.
std::array<std::filesystem::path, 4> condition_files(const std::filesystem::path& stimuli,
                                                     const std::string& utterance);

// {"original motion", "synthesized audio"} for condition 1 (C2); conditions count from 0.
std::pair<std::string, std::string> condition_words(int condition);

// Writes the grid video and the contact sheet. Throws Error naming the file at fault: a missing
// or undecodable stimulus, one that differs from C1, an unwritable output.
GridResult make_comparison_grid(const WorkLayout& layout, const GridOptions& options);
std::string format_grid_summary(const GridResult& result);

// One grid picture from the four conditions' frames (each W x H): 2W x 2H with the labels;
// `heard` (0..3, or -1 for none) is framed and captioned.
Image8 grid_picture(const std::array<const Image8*, 4>& frames, int heard);

}  // namespace lasyn
