#pragma once

// One encoded stream held in memory, as an encoder produced it or a demuxer read it back from
// an MP4: the codec's parameters and the compressed packets with their timestamps. Muxing the
// same track into several files gives each of them the identical stream, packet for packet;
// that is how one rendered picture track is shared by the stimuli that differ only in sound.
#include <cstdint>
#include <memory>
#include <vector>

extern "C" {
struct AVCodecParameters;
}

namespace lasyn {

struct EncodedPacket {
  std::vector<std::uint8_t> data;
  std::int64_t pts = 0, dts = 0, duration = 0;  // in the track's time base
  bool key = false;
};

struct EncodedTrack {
  std::shared_ptr<const AVCodecParameters> parameters;  // codec, picture size or sample rate
  int time_base_num = 1, time_base_den = 1;             // seconds per timestamp unit
  int frame_rate_num = 0, frame_rate_den = 1;           // video only
  double seconds = 0;  // how long it plays: frames / fps, or input samples / sample rate
  std::vector<EncodedPacket> packets;
};

}  // namespace lasyn
