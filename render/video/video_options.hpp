#pragma once

// How lasyn's MP4 files are encoded: picture size and rate, libx264's rate control, AAC's bitrate.
#include <filesystem>
#include <string>

namespace lasyn {

struct VideoOptions {
  int width = 0, height = 0;  // even, at most 16384
  int fps_numerator = 25, fps_denominator = 1;
  int crf = 18;                   // libx264 constant rate factor, 0 (lossless) .. 51
  std::string preset = "medium";  // a libx264 preset: ultrafast .. placebo
  int audio_bitrate = 128000;     // AAC, bits per second, 8000 .. 288000 (AAC's mono maximum)
};

// Sets the rate from frames per second: whole rates over 1, others (29.97) over 1001, as
// NTSC-style rates are written.
void set_frame_rate(VideoOptions& settings, double fps);

// Throws Error naming `file` for an odd or out-of-range size, a non-positive rate, a CRF
// outside 0..51, an unknown preset or a bitrate outside 8000..288000.
void check_video_options(const VideoOptions& settings, const std::filesystem::path& file);

// The frames so that the video lasts as long as `seconds` of audio: ceil(seconds * fps),
// ignoring a 1e-9 frame excess from rounding. Throws Error for bad fps or seconds.
int frames_for(double seconds, const VideoOptions& settings);

}  // namespace lasyn
