#pragma once

// MP4 files written in-process with libavcodec/libavformat: H.264 picture and AAC sound.
//
// Picture: libx264, CRF rate control and a preset, yuv420p. Frames arrive as 8-bit sRGB and are
// converted with the BT.709 matrix to limited ("tv") range,
//   Y' = 16 + 219 (0.2126 R' + 0.7152 G' + 0.0722 B'),
//   Cb = 128 + 224 (B' - Yn) / 1.8556,  Cr = 128 + 224 (R' - Yn) / 1.5748,
//   with R', G', B' the sRGB code values over 255 and Yn the luma before scaling; colour tags
//   primaries = transfer = matrix = BT.709, range = tv. sRGB's primaries are BT.709's and its
//   curve is what BT.709 displays show, so the tags describe the pixels as rendered.
// Sound: the mono track is resampled to 48 kHz (resample_mono) and AAC-encoded (FFmpeg's
//   encoder). Its 1024 priming samples are cancelled by the MP4 edit list, so a decoder that
//   honours edit lists (FFmpeg, browsers, QuickTime) puts input sample 0 at time 0. The list
//   also ends the track at the last input sample; FFmpeg ignores that end and decodes the
//   final AAC frame whole (up to 1023 samples of codec tail).
// Timing: frame k is shown from k / fps to (k + 1) / fps, audio sample j sounds at j / 48000:
//   the picture at time t is the frame that was rendered for t. The video has
//   frames_for(audio duration) frames, the fewest that cover the audio, so it is at most one
//   frame longer; finish() refuses another count.
// Container: MP4 with the moov box in front (faststart) so playback starts before the download
//   ends. The file appears at its path only when finish() succeeds (written to a temporary
//   sibling, then renamed).
// Determinism: the same inputs give the same bytes on the same build and CPU, also for a
//   second encode within one process. libx264 runs with a fixed number of frame threads (its
//   output depends on the thread count, not on scheduling or the machine's cores) and without
//   macroblock-tree rate control, whose end-of-stream lookahead in libx264 0.164 reads
//   uninitialised memory (seen as a second in-process encode differing); the muxer and
//   encoders run bitexact (no library version strings) and no creation time is written.
//   FFmpeg's AAC encoder computes in float with SIMD chosen at run time, so another CPU may
//   change the sound's low bits.
#include <filesystem>
#include <memory>
#include <string>

#include "film/frame_buffers.hpp"
#include "formats/audio_file.hpp"

namespace lasyn {

struct VideoSettings {
  int width = 0, height = 0;  // even, at most 16384
  int fps_numerator = 25, fps_denominator = 1;
  int crf = 18;                   // libx264 constant rate factor, 0 (lossless) .. 51
  std::string preset = "medium";  // a libx264 preset: ultrafast .. placebo
  int audio_bitrate = 128000;     // AAC, bits per second, 8000 .. 288000 (AAC's mono maximum)
};

class VideoWriter {
 public:
  static constexpr int kAudioRate = 48000;

  // Checks the settings and the audio, then opens PATH's temporary sibling (creating missing
  // parent directories) and the encoders. Throws Error naming the file: bad settings (odd
  // width or height, fps, CRF, preset, bitrate), unusable audio, or libav's failure text.
  VideoWriter(const std::filesystem::path& path, const VideoSettings& settings, const Audio& audio);
  ~VideoWriter();  // without a successful finish(): removes the temporary, PATH untouched
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // Frame k (counting calls from 0) is shown from k / fps; the sound up to its end is encoded
  // first, so the two tracks interleave as they come. The frame must have the settings' size.
  void write_frame(const Image8& frame);
  // Flushes the encoders, writes the trailer (moving moov in front) and renames the file into
  // place. Throws Error unless exactly frames_for(audio duration) frames were written.
  void finish();

  // The frames so that the video lasts as long as `seconds` of audio: ceil(seconds * fps),
  // ignoring a 1e-9 frame excess from rounding. Throws Error for bad fps or seconds.
  static int frames_for(double seconds, const VideoSettings& settings);
  int frames_expected() const;
  int frames_written() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lasyn
