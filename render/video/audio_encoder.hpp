#pragma once

// The sound track of lasyn's videos: a mono track becomes AAC (FFmpeg's encoder) at 48 kHz in
// memory, ready for write_mp4.
//
// The track is resampled to 48 kHz first (resample_mono). AAC's 1024 priming samples carry
// negative timestamps, which the MP4 muxer turns into an edit list, so a decoder that honours
// edit lists (FFmpeg, browsers, QuickTime) puts input sample 0 at time 0; the list also ends
// the track at the last input sample (FFmpeg ignores that end and decodes the final AAC frame
// whole, up to 1023 samples of codec tail). The encoder runs bitexact; it computes in float
// with SIMD chosen at run time, so another CPU may change the sound's low bits.
#include <filesystem>

#include "formats/audio_file.hpp"
#include "render/video/encoded_track.hpp"

namespace lasyn {

inline constexpr int kVideoAudioRate = 48000;

// `bitrate` in bits per second; `file` names the video in error messages. Throws Error for
// unusable audio (no samples, NaN, a fractional rate) or libav's failure.
EncodedTrack encode_audio(const Audio& audio, int bitrate, const std::filesystem::path& file);

}  // namespace lasyn
