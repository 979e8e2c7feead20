#pragma once

// MP4 (or any container libavformat opens) decoded in-process: the picture as 8-bit sRGB
// frames and the sound as mono float, so that stimuli can be recombined (grids, contact sheets)
// without an FFmpeg program on the machine.
//
// Picture: every decoded frame, in decoding-output (presentation) order, one per coded frame
//   (no rate conversion). Y'CbCr becomes sRGB code values with the matrix and range the frame
//   is tagged with, BT.709 limited range when untagged: the inverse of VideoWriter's
//   conversion, so a VideoWriter frame comes back within the codec's loss. swscale converts
//   with its default (bicubic) flags, as FFmpeg's programs do: the same code values as
//   `ffmpeg -i F -pix_fmt rgb24` on the same machine.
// Sound: the best audio stream decoded whole, channels averaged to mono float at the stream's
//   rate. Decoders honour the MP4 edit list's start (encoder priming is dropped, so sample 0
//   sounds at time 0) and the track is cut at the stream's duration when the container gives
//   one, which drops the codec tail FFmpeg's own tools hand back after the last input sample.
// Errors name the file: missing, not a media file, no video (or audio) stream, no decoder,
//   or libav's failure text while decoding.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>

#include "formats/audio_file.hpp"
#include "render/film/frame_buffers.hpp"

namespace lasyn {

class VideoReader {
 public:
  // Opens the file and its video decoder; throws Error naming the file.
  explicit VideoReader(const std::filesystem::path& path);
  ~VideoReader();
  VideoReader(const VideoReader&) = delete;
  VideoReader& operator=(const VideoReader&) = delete;

  int width() const;
  int height() const;
  // The nominal frame rate (libavformat's guess: the container's rate for constant-rate video).
  int fps_numerator() const;
  int fps_denominator() const;
  // The frame count the container declares (MP4: the sample table), 0 when it gives none.
  std::int64_t declared_frames() const;
  const std::filesystem::path& path() const;

  // The next frame, or nothing after the last one. Throws Error naming the file and the frame
  // when decoding fails or a frame's size differs from width() x height().
  std::optional<Image8> next_frame();
  int frames_read() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The file's audio track as mono float at its own rate (see above). Throws Error naming the
// file when it is missing, holds no audio stream or decodes to no samples.
Audio read_video_audio(const std::filesystem::path& path);

}  // namespace lasyn
