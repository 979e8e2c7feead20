#include "render/video/video_writer.hpp"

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
    throw Error(m.path.string(), "frame " + std::to_string(m.picture.frames()) +
                                     " is past the audio's end (" +
                                     std::to_string(m.expected_frames) + " frames)");
  m.picture.encode(frame);
}

void VideoWriter::finish() {
  Impl& m = *impl_;
  if (m.finished) throw Error(m.path.string(), "finish() called twice");
  if (m.picture.frames() != m.expected_frames)
    throw Error(m.path.string(), std::to_string(m.picture.frames()) + " frames written, the " +
                                     std::to_string(m.sound.seconds) + " s of audio need " +
                                     std::to_string(m.expected_frames));
  write_mp4(m.path, m.picture.finish(), m.sound);
  m.finished = true;
}

int VideoWriter::frames_expected() const { return impl_->expected_frames; }

}  // namespace lasyn
