#pragma once

// Internal to lasyn_video: moving encoder output and demuxed packets into EncodedTrack.
#include <filesystem>
#include <memory>
#include <string>

#include "render/video/encoded_track.hpp"

extern "C" {
struct AVCodecContext;
struct AVFrame;
struct AVPacket;
}

namespace lasyn::video_detail {

// The codec parameters of an opened encoder, or a copy of a stream's, owned by the track.
std::shared_ptr<const AVCodecParameters> encoder_parameters(const AVCodecContext* codec,
                                                            const std::filesystem::path& file);
std::shared_ptr<const AVCodecParameters> copied_parameters(const AVCodecParameters* parameters,
                                                           const std::filesystem::path& file);

EncodedPacket encoded_packet(const AVPacket& packet);

// Sends `frame` (nullptr: end of stream) to the encoder and appends every packet it has ready.
void encode_into(AVCodecContext* codec, const AVFrame* frame, AVPacket* scratch,
                 EncodedTrack& track, const std::filesystem::path& file,
                 const std::string& codec_name);

}  // namespace lasyn::video_detail
