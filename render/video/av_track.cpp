#include "render/video/av_track.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
}

#include "core/error.hpp"
#include "render/video/av_check.hpp"

namespace lasyn::video_detail {
namespace {

std::shared_ptr<const AVCodecParameters> owned(AVCodecParameters* parameters,
                                               const std::filesystem::path& file) {
  if (!parameters) throw Error(file.string(), "out of memory for codec parameters");
  return {parameters, [](AVCodecParameters* p) { avcodec_parameters_free(&p); }};
}

}  // namespace

std::shared_ptr<const AVCodecParameters> encoder_parameters(const AVCodecContext* codec,
                                                            const std::filesystem::path& file) {
  auto parameters = owned(avcodec_parameters_alloc(), file);
  av_check(avcodec_parameters_from_context(const_cast<AVCodecParameters*>(parameters.get()), codec),
           file, "codec parameters");
  return parameters;
}

std::shared_ptr<const AVCodecParameters> copied_parameters(const AVCodecParameters* source,
                                                           const std::filesystem::path& file) {
  auto parameters = owned(avcodec_parameters_alloc(), file);
  av_check(avcodec_parameters_copy(const_cast<AVCodecParameters*>(parameters.get()), source), file,
           "codec parameters");
  return parameters;
}

EncodedPacket encoded_packet(const AVPacket& packet) {
  EncodedPacket out;
  out.data.assign(packet.data, packet.data + packet.size);
  out.pts = packet.pts;
  out.dts = packet.dts;
  out.duration = packet.duration;
  out.key = (packet.flags & AV_PKT_FLAG_KEY) != 0;
  return out;
}

void encode_into(AVCodecContext* codec, const AVFrame* frame, AVPacket* scratch,
                 EncodedTrack& track, const std::filesystem::path& file,
                 const std::string& codec_name) {
  av_check(avcodec_send_frame(codec, frame), file, "sending to the " + codec_name + " encoder");
  while (true) {
    const int received = avcodec_receive_packet(codec, scratch);
    if (received == AVERROR(EAGAIN) || received == AVERROR_EOF) return;
    av_check(received, file, "encoding " + codec_name);
    track.packets.push_back(encoded_packet(*scratch));
    av_packet_unref(scratch);
  }
}

}  // namespace lasyn::video_detail
