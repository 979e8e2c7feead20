#include "render/video/audio_encoder.hpp"

#include <algorithm>
#include <vector>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavutil/channel_layout.h>
}

#include "core/error.hpp"
#include "render/video/audio_resample.hpp"
#include "render/video/av_check.hpp"
#include "render/video/av_track.hpp"

namespace lasyn {
namespace {

using video_detail::av_check;

// The libav objects of one encode, freed whatever happens.
struct AacEncoder {
  AVCodecContext* codec = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  ~AacEncoder() {
    av_packet_free(&packet);
    av_frame_free(&frame);
    avcodec_free_context(&codec);
  }
};

void open(AacEncoder& e, int bitrate, const std::filesystem::path& file) {
  const AVCodec* aac = avcodec_find_encoder(AV_CODEC_ID_AAC);
  if (!aac) throw Error(file.string(), "libavcodec has no AAC encoder");
  e.codec = avcodec_alloc_context3(aac);
  e.frame = av_frame_alloc();
  e.packet = av_packet_alloc();
  if (!e.codec || !e.frame || !e.packet) throw Error(file.string(), "out of memory for AAC");
  e.codec->sample_fmt = AV_SAMPLE_FMT_FLTP;
  e.codec->sample_rate = kVideoAudioRate;
  av_channel_layout_default(&e.codec->ch_layout, 1);
  e.codec->bit_rate = bitrate;
  e.codec->time_base = {1, kVideoAudioRate};
  e.codec->flags |= AV_CODEC_FLAG_BITEXACT | AV_CODEC_FLAG_GLOBAL_HEADER;
  av_check(avcodec_open2(e.codec, aac, nullptr), file, "opening the AAC encoder");
  e.frame->format = e.codec->sample_fmt;
  e.frame->sample_rate = kVideoAudioRate;
  e.frame->nb_samples = e.codec->frame_size;
  av_check(av_channel_layout_copy(&e.frame->ch_layout, &e.codec->ch_layout), file,
           "audio frame layout");
  av_check(av_frame_get_buffer(e.frame, 0), file, "allocating an audio frame");
}

}  // namespace

EncodedTrack encode_audio(const Audio& audio, int bitrate, const std::filesystem::path& file) {
  std::vector<float> sound;
  try {
    sound = resample_mono(audio, kVideoAudioRate);
  } catch (const Error& e) {
    throw Error(file.string(), e.what());
  }
  video_detail::quiet_libav();
  AacEncoder e;
  open(e, bitrate, file);
  EncodedTrack track;
  track.parameters = video_detail::encoder_parameters(e.codec, file);
  track.time_base_num = 1;
  track.time_base_den = kVideoAudioRate;
  track.seconds = static_cast<double>(sound.size()) / kVideoAudioRate;
  // AAC takes whole frames of frame_size samples, except the last one.
  const auto frame_size = static_cast<std::size_t>(e.codec->frame_size);
  for (std::size_t sent = 0; sent < sound.size(); sent += frame_size) {
    const std::size_t count = std::min(frame_size, sound.size() - sent);
    av_check(av_frame_make_writable(e.frame), file, "audio frame");
    e.frame->nb_samples = static_cast<int>(count);
    std::copy_n(sound.begin() + static_cast<std::ptrdiff_t>(sent), count,
                reinterpret_cast<float*>(e.frame->data[0]));
    e.frame->pts = static_cast<std::int64_t>(sent);
    video_detail::encode_into(e.codec, e.frame, e.packet, track, file, "AAC");
  }
  video_detail::encode_into(e.codec, nullptr, e.packet, track, file, "AAC");
  return track;
}

}  // namespace lasyn
