#include "video/video_writer.hpp"

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <mutex>
#include <system_error>
#include <vector>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/channel_layout.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include "core/error.hpp"
#include "core/files.hpp"
#include "video/audio_resample.hpp"
#include "video/av_check.hpp"

namespace lasyn {
namespace fs = std::filesystem;
using video_detail::av_check;

namespace {

// libx264's output depends on its thread count, so it is fixed rather than the core count.
constexpr int kEncoderThreads = 4;
constexpr std::array<const char*, 10> kPresets = {"ultrafast", "superfast", "veryfast", "faster",
                                                  "fast",      "medium",    "slow",     "slower",
                                                  "veryslow",  "placebo"};

void check_settings(const VideoSettings& s, const fs::path& path) {
  const std::string file = path.string();
  if (s.width <= 0 || s.height <= 0 || s.width > 16384 || s.height > 16384)
    throw Error(file, "video size " + std::to_string(s.width) + "x" + std::to_string(s.height) +
                          " is not within 2x2 .. 16384x16384");
  if (s.width % 2 != 0 || s.height % 2 != 0)
    throw Error(file, "video size " + std::to_string(s.width) + "x" + std::to_string(s.height) +
                          ": width and height must be even (yuv420p halves both for colour)");
  if (s.fps_numerator <= 0 || s.fps_denominator <= 0)
    throw Error(file, "frame rate " + std::to_string(s.fps_numerator) + "/" +
                          std::to_string(s.fps_denominator) + " is not positive");
  if (s.crf < 0 || s.crf > 51)
    throw Error(file, "CRF " + std::to_string(s.crf) + " is not within 0 .. 51");
  if (std::find(kPresets.begin(), kPresets.end(), s.preset) == kPresets.end())
    throw Error(file, "unknown libx264 preset '" + s.preset + "' (ultrafast .. placebo)");
  if (s.audio_bitrate < 8000 || s.audio_bitrate > 288000)
    throw Error(file, "audio bitrate " + std::to_string(s.audio_bitrate) +
                          " b/s is not within 8000 .. 288000");
}

// x264 prints statistics when it closes; the command line has its own progress lines.
void quiet_libav() {
  static std::once_flag once;
  std::call_once(once, [] { av_log_set_level(AV_LOG_ERROR); });
}

}  // namespace

struct VideoWriter::Impl {
  fs::path path, temporary;
  VideoSettings settings;
  std::vector<float> sound;  // at kAudioRate
  std::size_t sound_sent = 0;
  int expected_frames = 0;
  int written_frames = 0;
  bool finished = false;

  AVFormatContext* format = nullptr;
  AVCodecContext* video = nullptr;
  AVCodecContext* audio = nullptr;
  AVStream* video_stream = nullptr;
  AVStream* audio_stream = nullptr;
  SwsContext* sws = nullptr;
  AVFrame* picture = nullptr;
  AVFrame* samples = nullptr;
  AVPacket* packet = nullptr;

  ~Impl();
  int check(int code, const std::string& what) const { return av_check(code, path, what); }
  void open_container();
  void open_video();
  void open_audio();
  void open_converter();
  void send(AVCodecContext* codec, AVStream* stream, const AVFrame* frame);
  void send_sound_until(std::size_t end);
};

VideoWriter::Impl::~Impl() {
  av_packet_free(&packet);
  av_frame_free(&samples);
  av_frame_free(&picture);
  sws_freeContext(sws);
  avcodec_free_context(&audio);
  avcodec_free_context(&video);
  if (format) {
    if (format->pb) avio_closep(&format->pb);
    avformat_free_context(format);
  }
  if (!finished && !temporary.empty()) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
  }
}

void VideoWriter::Impl::open_container() {
  check(avformat_alloc_output_context2(&format, nullptr, "mp4", temporary.c_str()),
        "creating the MP4 muxer");
  format->flags |= AVFMT_FLAG_BITEXACT;  // no "Lavf" version string
}

void VideoWriter::Impl::open_video() {
  const AVCodec* codec = avcodec_find_encoder_by_name("libx264");
  if (!codec) throw Error(path.string(), "libavcodec has no libx264 encoder");
  video = avcodec_alloc_context3(codec);
  if (!video) throw Error(path.string(), "out of memory for the H.264 encoder");
  video->width = settings.width;
  video->height = settings.height;
  video->pix_fmt = AV_PIX_FMT_YUV420P;
  video->time_base = {settings.fps_denominator, settings.fps_numerator};
  video->framerate = {settings.fps_numerator, settings.fps_denominator};
  video->sample_aspect_ratio = {1, 1};
  video->color_primaries = AVCOL_PRI_BT709;
  video->color_trc = AVCOL_TRC_BT709;
  video->colorspace = AVCOL_SPC_BT709;
  video->color_range = AVCOL_RANGE_MPEG;
  video->thread_count = kEncoderThreads;
  video->thread_type = FF_THREAD_FRAME;
  video->flags |= AV_CODEC_FLAG_BITEXACT;
  if (format->oformat->flags & AVFMT_GLOBALHEADER) video->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  AVDictionary* options = nullptr;
  av_dict_set(&options, "preset", settings.preset.c_str(), 0);
  av_dict_set_int(&options, "crf", settings.crf, 0);
  // libx264 0.164's macroblock-tree rate control reads memory it never wrote when the stream
  // ends with a long lookahead: the same frames then code differently in a second encode
  // within one process (or under MALLOC_PERTURB_). Without it the bytes depend on the input
  // alone, at the cost of a few percent of bitrate on static shots.
  av_dict_set(&options, "mbtree", "0", 0);
  const int opened = avcodec_open2(video, codec, &options);
  av_dict_free(&options);
  check(opened, "opening libx264");

  video_stream = avformat_new_stream(format, nullptr);
  if (!video_stream) throw Error(path.string(), "out of memory for the video stream");
  video_stream->time_base = video->time_base;
  video_stream->avg_frame_rate = video->framerate;
  check(avcodec_parameters_from_context(video_stream->codecpar, video), "video stream parameters");
}

void VideoWriter::Impl::open_audio() {
  const AVCodec* codec = avcodec_find_encoder(AV_CODEC_ID_AAC);
  if (!codec) throw Error(path.string(), "libavcodec has no AAC encoder");
  audio = avcodec_alloc_context3(codec);
  if (!audio) throw Error(path.string(), "out of memory for the AAC encoder");
  audio->sample_fmt = AV_SAMPLE_FMT_FLTP;
  audio->sample_rate = kAudioRate;
  av_channel_layout_default(&audio->ch_layout, 1);
  audio->bit_rate = settings.audio_bitrate;
  audio->time_base = {1, kAudioRate};
  audio->flags |= AV_CODEC_FLAG_BITEXACT;
  if (format->oformat->flags & AVFMT_GLOBALHEADER) audio->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  check(avcodec_open2(audio, codec, nullptr), "opening the AAC encoder");

  audio_stream = avformat_new_stream(format, nullptr);
  if (!audio_stream) throw Error(path.string(), "out of memory for the audio stream");
  audio_stream->time_base = audio->time_base;
  check(avcodec_parameters_from_context(audio_stream->codecpar, audio), "audio stream parameters");

  samples = av_frame_alloc();
  if (!samples) throw Error(path.string(), "out of memory for an audio frame");
  samples->format = audio->sample_fmt;
  samples->sample_rate = kAudioRate;
  samples->nb_samples = audio->frame_size;
  check(av_channel_layout_copy(&samples->ch_layout, &audio->ch_layout), "audio frame layout");
  check(av_frame_get_buffer(samples, 0), "allocating an audio frame");
}

void VideoWriter::Impl::open_converter() {
  // Accurate rounding keeps swscale off its approximate fast paths, bitexact makes its SIMD
  // agree with its C code.
  sws = sws_getContext(settings.width, settings.height, AV_PIX_FMT_RGB24, settings.width,
                       settings.height, AV_PIX_FMT_YUV420P,
                       SWS_BICUBIC | SWS_ACCURATE_RND | SWS_BITEXACT, nullptr, nullptr, nullptr);
  if (!sws) throw Error(path.string(), "swscale cannot convert RGB24 to yuv420p at this size");
  const int* bt709 = sws_getCoefficients(SWS_CS_ITU709);
  // Source full range (RGB), destination limited range; brightness 0, contrast and saturation 1.
  if (sws_setColorspaceDetails(sws, bt709, 1, bt709, 0, 0, 1 << 16, 1 << 16) < 0)
    throw Error(path.string(), "swscale refuses the BT.709 limited-range matrix");
  picture = av_frame_alloc();
  if (!picture) throw Error(path.string(), "out of memory for a video frame");
  picture->format = AV_PIX_FMT_YUV420P;
  picture->width = settings.width;
  picture->height = settings.height;
  picture->color_primaries = AVCOL_PRI_BT709;
  picture->color_trc = AVCOL_TRC_BT709;
  picture->colorspace = AVCOL_SPC_BT709;
  picture->color_range = AVCOL_RANGE_MPEG;
  check(av_frame_get_buffer(picture, 0), "allocating a video frame");
}

// Sends a frame (nullptr: end of stream) and muxes every packet the encoder has ready.
void VideoWriter::Impl::send(AVCodecContext* codec, AVStream* stream, const AVFrame* frame) {
  const std::string name = codec == video ? "H.264" : "AAC";
  check(avcodec_send_frame(codec, frame), "sending to the " + name + " encoder");
  while (true) {
    const int received = avcodec_receive_packet(codec, packet);
    if (received == AVERROR(EAGAIN) || received == AVERROR_EOF) return;
    check(received, "encoding " + name);
    // libx264 leaves durations unset; the muxer needs the last frame's to end the track.
    if (packet->duration == 0 && codec == video) packet->duration = 1;
    av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
    packet->stream_index = stream->index;
    check(av_interleaved_write_frame(format, packet), "writing a " + name + " packet");
  }
}

// AAC takes whole frames of frame_size samples, except the last one.
void VideoWriter::Impl::send_sound_until(std::size_t end) {
  end = std::min(end, sound.size());
  const auto frame_size = static_cast<std::size_t>(audio->frame_size);
  while (sound_sent < end && (sound_sent + frame_size <= end || end == sound.size())) {
    const std::size_t count = std::min(frame_size, sound.size() - sound_sent);
    check(av_frame_make_writable(samples), "audio frame");
    samples->nb_samples = static_cast<int>(count);
    std::copy_n(sound.begin() + static_cast<std::ptrdiff_t>(sound_sent), count,
                reinterpret_cast<float*>(samples->data[0]));
    samples->pts = static_cast<std::int64_t>(sound_sent);
    send(audio, audio_stream, samples);
    sound_sent += count;
  }
}

VideoWriter::VideoWriter(const fs::path& path, const VideoSettings& settings, const Audio& audio)
    : impl_(std::make_unique<Impl>()) {
  check_settings(settings, path);
  Impl& m = *impl_;
  m.path = path;
  m.settings = settings;
  try {
    m.sound = resample_mono(audio, kAudioRate);
  } catch (const Error& e) {
    throw Error(path.string(), e.what());
  }
  m.expected_frames = frames_for(static_cast<double>(m.sound.size()) / kAudioRate, settings);
  quiet_libav();
  std::error_code ec;
  if (path.has_parent_path()) fs::create_directories(path.parent_path(), ec);
  if (ec) throw Error(path.string(), "cannot create its directory: " + ec.message());
  m.temporary = temporary_sibling(path);
  m.packet = av_packet_alloc();
  if (!m.packet) throw Error(path.string(), "out of memory for a packet");
  m.open_container();
  m.open_video();
  m.open_audio();
  m.open_converter();
  m.check(avio_open(&m.format->pb, m.temporary.c_str(), AVIO_FLAG_WRITE),
          "cannot create " + m.temporary.filename().string());
  AVDictionary* options = nullptr;
  av_dict_set(&options, "movflags", "+faststart", 0);
  const int written = avformat_write_header(m.format, &options);
  av_dict_free(&options);
  m.check(written, "writing the MP4 header");
}

VideoWriter::~VideoWriter() = default;

void VideoWriter::write_frame(const Image8& frame) {
  Impl& m = *impl_;
  const std::string file = m.path.string();
  if (m.finished) throw Error(file, "frame written after finish()");
  if (frame.width != m.settings.width || frame.height != m.settings.height ||
      frame.rgb.size() != 3 * static_cast<std::size_t>(frame.width) * frame.height)
    throw Error(file, "frame " + std::to_string(m.written_frames) + " is " +
                          std::to_string(frame.width) + "x" + std::to_string(frame.height) +
                          " with " + std::to_string(frame.rgb.size()) + " bytes, expected " +
                          std::to_string(m.settings.width) + "x" +
                          std::to_string(m.settings.height) + " RGB");
  if (m.written_frames >= m.expected_frames)
    throw Error(file, "frame " + std::to_string(m.written_frames) + " is past the audio's end (" +
                          std::to_string(m.expected_frames) + " frames)");
  const std::int64_t k = m.written_frames;
  const std::int64_t end_sample =
      av_rescale((k + 1) * m.settings.fps_denominator, kAudioRate, m.settings.fps_numerator);
  m.send_sound_until(static_cast<std::size_t>(end_sample));

  m.check(av_frame_make_writable(m.picture), "video frame");
  const std::uint8_t* source[1] = {frame.rgb.data()};
  const int stride[1] = {3 * frame.width};
  sws_scale(m.sws, source, stride, 0, frame.height, m.picture->data, m.picture->linesize);
  m.picture->pts = k;
  m.send(m.video, m.video_stream, m.picture);
  ++m.written_frames;
}

void VideoWriter::finish() {
  Impl& m = *impl_;
  if (m.finished) throw Error(m.path.string(), "finish() called twice");
  if (m.written_frames != m.expected_frames)
    throw Error(m.path.string(),
                std::to_string(m.written_frames) + " frames written, the " +
                    std::to_string(static_cast<double>(m.sound.size()) / kAudioRate) +
                    " s of audio need " + std::to_string(m.expected_frames));
  m.send_sound_until(m.sound.size());
  m.send(m.audio, m.audio_stream, nullptr);
  m.send(m.video, m.video_stream, nullptr);
  m.check(av_interleaved_write_frame(m.format, nullptr), "flushing the muxer");
  m.check(av_write_trailer(m.format), "writing the MP4 trailer");
  m.check(avio_closep(&m.format->pb), "closing " + m.temporary.filename().string());
  std::error_code ec;
  fs::rename(m.temporary, m.path, ec);
  if (ec)
    throw Error(m.path.string(), "cannot move the finished video into place: " + ec.message());
  m.finished = true;
}

int VideoWriter::frames_for(double seconds, const VideoSettings& settings) {
  if (settings.fps_numerator <= 0 || settings.fps_denominator <= 0)
    throw Error("frame rate " + std::to_string(settings.fps_numerator) + "/" +
                std::to_string(settings.fps_denominator) + " is not positive");
  if (!std::isfinite(seconds) || seconds < 0)
    throw Error("video duration " + std::to_string(seconds) + " s is not a finite length");
  const double frames =
      std::ceil(seconds * settings.fps_numerator / settings.fps_denominator - 1e-9);
  if (frames > INT_MAX)
    throw Error("video of " + std::to_string(seconds) + " s has too many frames");
  return std::max(0, static_cast<int>(frames));
}

int VideoWriter::frames_expected() const { return impl_->expected_frames; }
int VideoWriter::frames_written() const { return impl_->written_frames; }

}  // namespace lasyn
