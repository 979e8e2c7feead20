#include "render/video/video_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <string>
#include <vector>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/pixdesc.h>
#include <libswscale/swscale.h>
}

#include "core/error.hpp"
#include "render/video/av_check.hpp"

namespace lasyn {
namespace fs = std::filesystem;
using video_detail::av_check;

namespace {

// The demuxer and one stream's decoder, shared by the picture and the sound readers.
struct Decoding {
  fs::path path;
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  AVPacket* packet = nullptr;
  AVFrame* frame = nullptr;
  int stream = -1;
  bool draining = false;

  Decoding(const fs::path& file, AVMediaType type);
  ~Decoding();
  Decoding(const Decoding&) = delete;
  Decoding& operator=(const Decoding&) = delete;
  int check(int code, const std::string& what) const { return av_check(code, path, what); }
  // The next decoded frame into `frame`; false at the end of the stream.
  bool next(const std::string& what);

 private:
  // The opening constructor delegates to this one, so that once it has run the destructor
  // frees whatever was opened when opening fails half-way.
  explicit Decoding(const fs::path& file) : path(file) {}
};

Decoding::Decoding(const fs::path& file, AVMediaType type) : Decoding(file) {
  video_detail::quiet_libav();
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw Error(file.string(), "no such file");
  check(avformat_open_input(&format, file.c_str(), nullptr, nullptr), "cannot open as a video");
  check(avformat_find_stream_info(format, nullptr), "cannot read its streams");
  const char* kind = type == AVMEDIA_TYPE_VIDEO ? "video" : "audio";
  const AVCodec* decoder = nullptr;
  stream = av_find_best_stream(format, type, -1, -1, &decoder, 0);
  if (stream == AVERROR_STREAM_NOT_FOUND)
    throw Error(file.string(), std::string("holds no ") + kind + " stream");
  if (stream == AVERROR_DECODER_NOT_FOUND || !decoder)
    throw Error(file.string(), std::string("libavcodec has no decoder for its ") + kind);
  check(stream, std::string("finding its ") + kind + " stream");
  codec = avcodec_alloc_context3(decoder);
  packet = av_packet_alloc();
  frame = av_frame_alloc();
  if (!codec || !packet || !frame) throw Error(file.string(), "out of memory for decoding");
  check(avcodec_parameters_to_context(codec, format->streams[stream]->codecpar),
        std::string(kind) + " stream parameters");
  // One thread: the output does not depend on it, and several readers run side by side.
  codec->thread_count = 1;
  check(avcodec_open2(codec, decoder, nullptr), std::string("opening the ") + kind + " decoder");
}

Decoding::~Decoding() {
  av_frame_free(&frame);
  av_packet_free(&packet);
  avcodec_free_context(&codec);
  avformat_close_input(&format);
}

bool Decoding::next(const std::string& what) {
  while (true) {
    const int received = avcodec_receive_frame(codec, frame);
    if (received == 0) return true;
    if (received == AVERROR_EOF) return false;
    if (received != AVERROR(EAGAIN)) check(received, "decoding " + what);
    if (draining) return false;  // a decoder that never reports its end
    const int read = av_read_frame(format, packet);
    if (read == AVERROR_EOF) {
      draining = true;
      check(avcodec_send_packet(codec, nullptr), "flushing the decoder");
      continue;
    }
    check(read, "reading " + what);
    if (packet->stream_index == stream) {
      const int sent = avcodec_send_packet(codec, packet);
      av_packet_unref(packet);
      check(sent, "decoding " + what);
    } else {
      av_packet_unref(packet);
    }
  }
}

// swscale's matrix for a frame's tag; untagged pictures are taken as BT.709 (what lasyn writes)
// rather than swscale's BT.601 default.
int matrix_of(AVColorSpace space) {
  switch (space) {
    case AVCOL_SPC_BT470BG:
    case AVCOL_SPC_SMPTE170M:
    case AVCOL_SPC_SMPTE240M:
    case AVCOL_SPC_FCC:
    case AVCOL_SPC_BT2020_NCL:
    case AVCOL_SPC_BT2020_CL: return space;
    default: return SWS_CS_ITU709;
  }
}

// One sample of an audio frame in [-1, 1] (floats as stored), whatever its layout.
float sample_at(const AVFrame* f, int channel, int index) {
  const auto format = static_cast<AVSampleFormat>(f->format);
  const bool planar = av_sample_fmt_is_planar(format);
  const std::uint8_t* base = f->extended_data[planar ? channel : 0];
  const std::size_t i = planar ? static_cast<std::size_t>(index)
                               : static_cast<std::size_t>(index) * f->ch_layout.nb_channels +
                                     static_cast<std::size_t>(channel);
  switch (av_get_packed_sample_fmt(format)) {
    case AV_SAMPLE_FMT_U8: return (base[i] - 128) / 128.0f;
    case AV_SAMPLE_FMT_S16: return reinterpret_cast<const std::int16_t*>(base)[i] / 32768.0f;
    case AV_SAMPLE_FMT_S32:
      return static_cast<float>(reinterpret_cast<const std::int32_t*>(base)[i] / 2147483648.0);
    case AV_SAMPLE_FMT_S64:
      return static_cast<float>(reinterpret_cast<const std::int64_t*>(base)[i] /
                                9223372036854775808.0);
    case AV_SAMPLE_FMT_FLT: return reinterpret_cast<const float*>(base)[i];
    case AV_SAMPLE_FMT_DBL: return static_cast<float>(reinterpret_cast<const double*>(base)[i]);
    default: return 0.0f;  // not reached: checked by the caller
  }
}

bool known_sample_format(int format) {
  switch (av_get_packed_sample_fmt(static_cast<AVSampleFormat>(format))) {
    case AV_SAMPLE_FMT_U8:
    case AV_SAMPLE_FMT_S16:
    case AV_SAMPLE_FMT_S32:
    case AV_SAMPLE_FMT_S64:
    case AV_SAMPLE_FMT_FLT:
    case AV_SAMPLE_FMT_DBL: return true;
    default: return false;
  }
}

}  // namespace

struct VideoReader::Impl {
  Decoding decoding;
  int width = 0, height = 0;
  AVRational fps{0, 1};
  std::int64_t declared = 0;
  int read = 0;
  SwsContext* sws = nullptr;
  AVFrame* rgb = nullptr;

  explicit Impl(const fs::path& path) : decoding(path, AVMEDIA_TYPE_VIDEO) {}
  ~Impl() {
    av_frame_free(&rgb);
    sws_freeContext(sws);
  }
  Image8 convert(const AVFrame* frame);
};

// swscale's default bicubic flags, as FFmpeg's own tools convert: the same code values as
// `ffmpeg -pix_fmt rgb24` on the same machine. (Accurate rounding takes swscale's generic
// path, whose chroma filtering here strays further from the picture that was encoded.)
Image8 VideoReader::Impl::convert(const AVFrame* frame) {
  const auto format = static_cast<AVPixelFormat>(frame->format);
  sws = sws_getCachedContext(sws, width, height, format, width, height, AV_PIX_FMT_RGB24,
                             SWS_BICUBIC, nullptr, nullptr, nullptr);
  const std::string file = decoding.path.string();
  if (!sws)
    throw Error(file, std::string("swscale cannot convert ") +
                          (av_get_pix_fmt_name(format) ? av_get_pix_fmt_name(format) : "?") +
                          " to RGB24");
  const AVPixFmtDescriptor* description = av_pix_fmt_desc_get(format);
  if (description && !(description->flags & AV_PIX_FMT_FLAG_RGB)) {
    const int* matrix = sws_getCoefficients(matrix_of(frame->colorspace));
    const int full_range = frame->color_range == AVCOL_RANGE_JPEG ? 1 : 0;
    if (sws_setColorspaceDetails(sws, matrix, full_range, matrix, 1, 0, 1 << 16, 1 << 16) < 0)
      throw Error(file, "swscale refuses the picture's colour matrix");
  }
  // swscale writes into a padded frame; the picture is then copied row by row.
  decoding.check(av_frame_make_writable(rgb), "RGB frame");
  sws_scale(sws, frame->data, frame->linesize, 0, height, rgb->data, rgb->linesize);
  Image8 image{width, height, std::vector<std::uint8_t>(3u * width * height)};
  for (int y = 0; y < height; ++y)
    std::copy_n(rgb->data[0] + static_cast<std::ptrdiff_t>(y) * rgb->linesize[0], 3 * width,
                image.rgb.begin() + static_cast<std::ptrdiff_t>(3) * width * y);
  return image;
}

VideoReader::VideoReader(const fs::path& path) : impl_(std::make_unique<Impl>(path)) {
  Impl& m = *impl_;
  AVStream* stream = m.decoding.format->streams[m.decoding.stream];
  m.width = m.decoding.codec->width;
  m.height = m.decoding.codec->height;
  if (m.width <= 0 || m.height <= 0)
    throw Error(path.string(), "its video stream has no picture size");
  m.fps = av_guess_frame_rate(m.decoding.format, stream, nullptr);
  if (m.fps.num <= 0 || m.fps.den <= 0)
    throw Error(path.string(), "its video stream has no frame rate");
  m.declared = std::max<std::int64_t>(0, stream->nb_frames);
  m.rgb = av_frame_alloc();
  if (!m.rgb) throw Error(path.string(), "out of memory for an RGB frame");
  m.rgb->format = AV_PIX_FMT_RGB24;
  m.rgb->width = m.width;
  m.rgb->height = m.height;
  m.decoding.check(av_frame_get_buffer(m.rgb, 0), "allocating an RGB frame");
}

VideoReader::~VideoReader() = default;

int VideoReader::width() const { return impl_->width; }
int VideoReader::height() const { return impl_->height; }
int VideoReader::fps_numerator() const { return impl_->fps.num; }
int VideoReader::fps_denominator() const { return impl_->fps.den; }
std::int64_t VideoReader::declared_frames() const { return impl_->declared; }
const fs::path& VideoReader::path() const { return impl_->decoding.path; }
int VideoReader::frames_read() const { return impl_->read; }

std::optional<Image8> VideoReader::next_frame() {
  Impl& m = *impl_;
  const std::string what = fmt::format("frame {}", m.read);
  if (!m.decoding.next(what)) return std::nullopt;
  const AVFrame* frame = m.decoding.frame;
  if (frame->width != m.width || frame->height != m.height)
    throw Error(m.decoding.path.string(),
                fmt::format("{} is {}x{}, the stream {}x{}", what, frame->width, frame->height,
                            m.width, m.height));
  Image8 image = m.convert(frame);
  av_frame_unref(m.decoding.frame);
  ++m.read;
  return image;
}

Audio read_video_audio(const fs::path& path) {
  Decoding decoding(path, AVMEDIA_TYPE_AUDIO);
  const int rate = decoding.codec->sample_rate;
  if (rate <= 0) throw Error(path.string(), "its audio stream has no sample rate");
  Audio audio;
  audio.sample_rate = rate;
  while (decoding.next("audio")) {
    const AVFrame* frame = decoding.frame;
    const int channels = frame->ch_layout.nb_channels;
    if (channels <= 0 || !known_sample_format(frame->format))
      throw Error(path.string(), "audio in a sample format lasyn does not read");
    for (int n = 0; n < frame->nb_samples; ++n) {
      float sum = 0;
      for (int c = 0; c < channels; ++c) sum += sample_at(frame, c, n);
      audio.samples.push_back(sum / static_cast<float>(channels));
    }
    av_frame_unref(decoding.frame);
  }
  const AVStream* stream = decoding.format->streams[decoding.stream];
  if (stream->duration > 0 && stream->duration != AV_NOPTS_VALUE) {
    const std::int64_t length = av_rescale_q(stream->duration, stream->time_base, {1, rate});
    if (length > 0 && static_cast<std::size_t>(length) < audio.samples.size())
      audio.samples.resize(static_cast<std::size_t>(length));
  }
  if (audio.samples.empty()) throw Error(path.string(), "its audio stream holds no samples");
  return audio;
}

}  // namespace lasyn
