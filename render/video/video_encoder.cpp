#include "render/video/video_encoder.hpp"

#include <fmt/format.h>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include "core/error.hpp"
#include "render/video/av_check.hpp"
#include "render/video/av_track.hpp"

namespace lasyn {
namespace fs = std::filesystem;
using video_detail::av_check;

namespace {

// libx264's output depends on its thread count, so it is fixed rather than the core count.
constexpr int kEncoderThreads = 4;

}  // namespace

struct VideoEncoder::Impl {
  fs::path file;
  VideoOptions settings;
  AVCodecContext* codec = nullptr;
  SwsContext* sws = nullptr;
  AVFrame* picture = nullptr;
  AVPacket* packet = nullptr;
  EncodedTrack track;
  int frames = 0;
  bool finished = false;

  ~Impl() {
    av_packet_free(&packet);
    av_frame_free(&picture);
    sws_freeContext(sws);
    avcodec_free_context(&codec);
  }
  void open_codec();
  void open_converter();
};

void VideoEncoder::Impl::open_codec() {
  const AVCodec* x264 = avcodec_find_encoder_by_name("libx264");
  if (!x264) throw Error(file.string(), "libavcodec has no libx264 encoder");
  codec = avcodec_alloc_context3(x264);
  if (!codec) throw Error(file.string(), "out of memory for the H.264 encoder");
  codec->width = settings.width;
  codec->height = settings.height;
  codec->pix_fmt = AV_PIX_FMT_YUV420P;
  codec->time_base = {settings.fps_denominator, settings.fps_numerator};
  codec->framerate = {settings.fps_numerator, settings.fps_denominator};
  codec->sample_aspect_ratio = {1, 1};
  codec->color_primaries = AVCOL_PRI_BT709;
  codec->color_trc = AVCOL_TRC_BT709;
  codec->colorspace = AVCOL_SPC_BT709;
  codec->color_range = AVCOL_RANGE_MPEG;
  codec->thread_count = kEncoderThreads;
  codec->thread_type = FF_THREAD_FRAME;
  codec->flags |= AV_CODEC_FLAG_BITEXACT | AV_CODEC_FLAG_GLOBAL_HEADER;  // MP4 wants avcC
  AVDictionary* options = nullptr;
  av_dict_set(&options, "preset", settings.preset.c_str(), 0);
  av_dict_set_int(&options, "crf", settings.crf, 0);
  // libx264 0.164's macroblock-tree rate control reads memory it never wrote when the stream
  // ends with a long lookahead: the same frames then code differently in a second encode
  // within one process (or under MALLOC_PERTURB_). Without it the bytes depend on the input
  // alone, at the cost of a few percent of bitrate on static shots.
  av_dict_set(&options, "mbtree", "0", 0);
  const int opened = avcodec_open2(codec, x264, &options);
  av_dict_free(&options);
  av_check(opened, file, "opening libx264");
}

void VideoEncoder::Impl::open_converter() {
  // Accurate rounding keeps swscale off its approximate fast paths, bitexact makes its SIMD
  // agree with its C code.
  sws = sws_getContext(settings.width, settings.height, AV_PIX_FMT_RGB24, settings.width,
                       settings.height, AV_PIX_FMT_YUV420P,
                       SWS_BICUBIC | SWS_ACCURATE_RND | SWS_BITEXACT, nullptr, nullptr, nullptr);
  if (!sws) throw Error(file.string(), "swscale cannot convert RGB24 to yuv420p at this size");
  const int* bt709 = sws_getCoefficients(SWS_CS_ITU709);
  // Source full range (RGB), destination limited range; brightness 0, contrast and saturation 1.
  if (sws_setColorspaceDetails(sws, bt709, 1, bt709, 0, 0, 1 << 16, 1 << 16) < 0)
    throw Error(file.string(), "swscale refuses the BT.709 limited-range matrix");
  picture = av_frame_alloc();
  if (!picture) throw Error(file.string(), "out of memory for a video frame");
  picture->format = AV_PIX_FMT_YUV420P;
  picture->width = settings.width;
  picture->height = settings.height;
  picture->color_primaries = AVCOL_PRI_BT709;
  picture->color_trc = AVCOL_TRC_BT709;
  picture->colorspace = AVCOL_SPC_BT709;
  picture->color_range = AVCOL_RANGE_MPEG;
  av_check(av_frame_get_buffer(picture, 0), file, "allocating a video frame");
}

VideoEncoder::VideoEncoder(const VideoOptions& settings, const fs::path& file)
    : impl_(std::make_unique<Impl>()) {
  check_video_options(settings, file);
  video_detail::quiet_libav();
  Impl& m = *impl_;
  m.file = file;
  m.settings = settings;
  m.packet = av_packet_alloc();
  if (!m.packet) throw Error(file.string(), "out of memory for a packet");
  m.open_codec();
  m.open_converter();
  m.track.parameters = video_detail::encoder_parameters(m.codec, file);
  m.track.time_base_num = m.codec->time_base.num;
  m.track.time_base_den = m.codec->time_base.den;
  m.track.frame_rate_num = settings.fps_numerator;
  m.track.frame_rate_den = settings.fps_denominator;
}

VideoEncoder::~VideoEncoder() = default;

void VideoEncoder::encode(const Image8& frame) {
  Impl& m = *impl_;
  const std::string file = m.file.string();
  if (m.finished) throw Error(file, "frame encoded after finish()");
  if (frame.width != m.settings.width || frame.height != m.settings.height ||
      frame.rgb.size() != 3 * static_cast<std::size_t>(frame.width) * frame.height)
    throw Error(file, fmt::format("frame {} is {}x{} with {} bytes, expected {}x{} RGB", m.frames,
                                  frame.width, frame.height, frame.rgb.size(), m.settings.width,
                                  m.settings.height));
  av_check(av_frame_make_writable(m.picture), m.file, "video frame");
  const std::uint8_t* source[1] = {frame.rgb.data()};
  const int stride[1] = {3 * frame.width};
  sws_scale(m.sws, source, stride, 0, frame.height, m.picture->data, m.picture->linesize);
  m.picture->pts = m.frames;
  video_detail::encode_into(m.codec, m.picture, m.packet, m.track, m.file, "H.264");
  ++m.frames;
}

EncodedTrack VideoEncoder::finish() {
  Impl& m = *impl_;
  if (m.finished) throw Error(m.file.string(), "finish() called twice");
  video_detail::encode_into(m.codec, nullptr, m.packet, m.track, m.file, "H.264");
  m.finished = true;
  // libx264 leaves durations unset; the muxer needs the last frame's to end the track.
  for (EncodedPacket& packet : m.track.packets) {
    if (packet.duration == 0) packet.duration = 1;
  }
  m.track.seconds =
      static_cast<double>(m.frames) * m.settings.fps_denominator / m.settings.fps_numerator;
  return std::move(m.track);
}

int VideoEncoder::frames() const { return impl_->frames; }

}  // namespace lasyn
