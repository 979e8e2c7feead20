#include "render/video/video_writer.hpp"

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/files.hpp"
#include "render/video/audio_encoder.hpp"
#include "render/video/mp4_file.hpp"
#include "render/video/video_encoder.hpp"

namespace lasyn {
namespace fs = std::filesystem;

struct VideoWriter::Impl {
  fs::path path;
  EncodedTrack sound;
  VideoEncoder picture;
  int expected_frames = 0;
  bool finished = false;

  Impl(const fs::path& path, const VideoOptions& settings, const Audio& audio)
      : path(path),
        sound(encode_audio(audio, settings.audio_bitrate, path)),
        picture(settings, path),
        expected_frames(frames_for(sound.seconds, settings)) {}
};

VideoWriter::VideoWriter(const fs::path& path, const VideoOptions& settings, const Audio& audio) {
  check_video_options(settings, path);
  create_parent_directories(path);  // fails now rather than after the last frame
  impl_ = std::make_unique<Impl>(path, settings, audio);
}

VideoWriter::~VideoWriter() = default;

void VideoWriter::write_frame(const Image8& frame) {
  Impl& m = *impl_;
  if (m.finished) throw Error(m.path.string(), "frame written after finish()");
  if (m.picture.frames() >= m.expected_frames)
    throw Error(m.path.string(), fmt::format("frame {} is past the audio's end ({} frames)",
                                             m.picture.frames(), m.expected_frames));
  m.picture.encode(frame);
}

void VideoWriter::finish() {
  Impl& m = *impl_;
  if (m.finished) throw Error(m.path.string(), "finish() called twice");
  if (m.picture.frames() != m.expected_frames)
    throw Error(m.path.string(),
                fmt::format("{} frames written, the {:f} s of audio need {}", m.picture.frames(),
                            m.sound.seconds, m.expected_frames));
  write_mp4(m.path, m.picture.finish(), m.sound);
  m.finished = true;
}

int VideoWriter::frames_expected() const { return impl_->expected_frames; }

}  // namespace lasyn
