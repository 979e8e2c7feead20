#pragma once

// MP4 files from encoded tracks, and encoded tracks back from MP4 files, without decoding:
// the packets are copied as they are, so a picture track read from one stimulus and muxed
// with another sound track is the identical stream.
//
// Container: the moov box goes in front (faststart) so playback starts before a download
// ends; the muxer runs bitexact (no library version string) and writes no creation time, so
// the same tracks give the same bytes. The file appears at its path only once it is complete
// (written to a temporary sibling, then renamed).
#include <filesystem>

#include "render/video/encoded_track.hpp"

namespace lasyn {

// Creates missing parent directories. Throws Error naming `path` on libav's failure; `path` is
// then untouched.
void write_mp4(const std::filesystem::path& path, const EncodedTrack& video,
               const EncodedTrack& audio);

struct Mp4Tracks {
  EncodedTrack video, audio;
};

// The first video and the first audio stream. Throws Error naming `path` for a file that
// libavformat cannot read as MP4 or that lacks either stream.
Mp4Tracks read_mp4_tracks(const std::filesystem::path& path);

}  // namespace lasyn
