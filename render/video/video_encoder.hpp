#pragma once

// The picture track of lasyn's videos: 8-bit sRGB frames become H.264 (libx264, CRF and preset,
// yuv420p) in memory, ready for write_mp4.
//
// Colour: converted with the BT.709 matrix to limited ("tv") range,
//   Y' = 16 + 219 (0.2126 R' + 0.7152 G' + 0.0722 B'),
//   Cb = 128 + 224 (B' - Yn) / 1.8556,  Cr = 128 + 224 (R' - Yn) / 1.5748,
//   with R', G', B' the sRGB code values over 255 and Yn the luma before scaling; tagged
//   primaries = transfer = matrix = BT.709, range = tv. sRGB's primaries are BT.709's and its
//   curve is what BT.709 displays show, so the tags describe the pixels as rendered.
// Timing: frame k (counting encode() calls from 0) is shown from k / fps to (k + 1) / fps.
// Determinism: the same frames give the same packets on the same build and CPU, also for a
//   second encode within one process. libx264 runs with a fixed number of frame threads (its
//   output depends on the thread count, not on scheduling or the machine's cores) and without
//   macroblock-tree rate control, whose end-of-stream lookahead in libx264 0.164 reads
//   uninitialised memory (seen as a second in-process encode differing); it runs bitexact (no
//   version string in the stream).
#include <filesystem>
#include <memory>

#include "render/film/frame_buffers.hpp"
#include "render/video/encoded_track.hpp"
#include "render/video/video_options.hpp"

namespace lasyn {

class VideoEncoder {
 public:
  // `file` names the video in error messages. Throws Error for bad settings or libav's failure.
  VideoEncoder(const VideoOptions& settings, const std::filesystem::path& file);
  ~VideoEncoder();
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  // The frame must have the settings' size.
  void encode(const Image8& frame);
  // Flushes the encoder; the track lasts frames / fps. No encode() may follow.
  EncodedTrack finish();
  int frames() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lasyn
