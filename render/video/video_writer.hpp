#pragma once

// An MP4 video with sound, written frame by frame: the picture is encoded as it comes
// (video_encoder.hpp), the sound up front (audio_encoder.hpp), and both are muxed when the last
// frame is in (mp4_file.hpp).
//
// Timing: frame k is shown from k / fps to (k + 1) / fps, audio sample j sounds at j / 48000:
//   the picture at time t is the frame that was rendered for t. The video has
//   frames_for(audio duration) frames, the fewest that cover the audio, so it is at most one
//   frame longer; finish() refuses another count.
// The file appears at its path only when finish() succeeds; the same inputs give the same
// bytes on the same build and CPU.
#include <filesystem>
#include <memory>

#include "formats/audio_file.hpp"
#include "render/film/frame_buffers.hpp"
#include "render/video/video_options.hpp"

namespace lasyn {

class VideoWriter {
 public:
  // Checks the settings and the audio, creates PATH's missing parent directories and opens the
  // encoders. Throws Error naming the file: bad settings (odd width or height, fps, CRF,
  // preset, bitrate), unusable audio, an uncreatable directory, or libav's failure text.
  VideoWriter(const std::filesystem::path& path, const VideoOptions& settings, const Audio& audio);
  ~VideoWriter();  // without a successful finish(): PATH untouched
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // The frame must have the settings' size.
  void write_frame(const Image8& frame);
  // Flushes the encoder and writes the file into place. Throws Error unless exactly
  // frames_for(audio duration) frames were written.
  void finish();

  int frames_expected() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lasyn
