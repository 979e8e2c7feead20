#include "render/video/mp4_file.hpp"

#include <system_error>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
}

#include "core/error.hpp"
#include "core/files.hpp"
#include "render/video/av_check.hpp"
#include "render/video/av_track.hpp"

namespace lasyn {
namespace fs = std::filesystem;
using video_detail::av_check;

namespace {

struct Muxer {
  AVFormatContext* format = nullptr;
  AVPacket* packet = nullptr;
  ~Muxer() {
    av_packet_free(&packet);
    if (format) {
      if (format->pb) avio_closep(&format->pb);
      avformat_free_context(format);
    }
  }
};

AVStream* add_stream(AVFormatContext* format, const EncodedTrack& track, const fs::path& path) {
  if (!track.parameters) throw Error(path.string(), "a track without codec parameters");
  AVStream* stream = avformat_new_stream(format, nullptr);
  if (!stream) throw Error(path.string(), "out of memory for a stream");
  av_check(avcodec_parameters_copy(stream->codecpar, track.parameters.get()), path,
           "stream parameters");
  stream->time_base = {track.time_base_num, track.time_base_den};
  if (track.frame_rate_num > 0)
    stream->avg_frame_rate = {track.frame_rate_num, track.frame_rate_den};
  return stream;
}

void write_packet(Muxer& m, AVStream* stream, const EncodedTrack& track,
                  const EncodedPacket& source, const fs::path& path) {
  av_check(av_new_packet(m.packet, static_cast<int>(source.data.size())), path, "packet");
  std::copy(source.data.begin(), source.data.end(), m.packet->data);
  m.packet->pts = source.pts;
  m.packet->dts = source.dts;
  m.packet->duration = source.duration;
  if (source.key) m.packet->flags |= AV_PKT_FLAG_KEY;
  m.packet->stream_index = stream->index;
  // The muxer may have chosen a finer time base for the stream when it wrote the header.
  av_packet_rescale_ts(m.packet, {track.time_base_num, track.time_base_den}, stream->time_base);
  av_check(av_interleaved_write_frame(m.format, m.packet), path, "writing a packet");
}

// Both tracks' packets in decoding-time order, as a player reads them.
void write_interleaved(Muxer& m, AVStream* video_stream, const EncodedTrack& video,
                       AVStream* audio_stream, const EncodedTrack& audio, const fs::path& path) {
  std::size_t v = 0, a = 0;
  while (v < video.packets.size() || a < audio.packets.size()) {
    const bool video_next =
        a == audio.packets.size() ||
        (v < video.packets.size() &&
         av_compare_ts(video.packets[v].dts, {video.time_base_num, video.time_base_den},
                       audio.packets[a].dts, {audio.time_base_num, audio.time_base_den}) <= 0);
    if (video_next) {
      write_packet(m, video_stream, video, video.packets[v++], path);
    } else {
      write_packet(m, audio_stream, audio, audio.packets[a++], path);
    }
  }
  av_check(av_interleaved_write_frame(m.format, nullptr), path, "flushing the muxer");
}

void mux(const fs::path& temporary, const fs::path& path, const EncodedTrack& video,
         const EncodedTrack& audio) {
  Muxer m;
  av_check(avformat_alloc_output_context2(&m.format, nullptr, "mp4", temporary.c_str()), path,
           "creating the MP4 muxer");
  m.format->flags |= AVFMT_FLAG_BITEXACT;
  m.packet = av_packet_alloc();
  if (!m.packet) throw Error(path.string(), "out of memory for a packet");
  AVStream* video_stream = add_stream(m.format, video, path);
  AVStream* audio_stream = add_stream(m.format, audio, path);
  av_check(avio_open(&m.format->pb, temporary.c_str(), AVIO_FLAG_WRITE), path,
           "cannot create " + temporary.filename().string());
  AVDictionary* options = nullptr;
  av_dict_set(&options, "movflags", "+faststart", 0);
  const int written = avformat_write_header(m.format, &options);
  av_dict_free(&options);
  av_check(written, path, "writing the MP4 header");
  write_interleaved(m, video_stream, video, audio_stream, audio, path);
  av_check(av_write_trailer(m.format), path, "writing the MP4 trailer");
  av_check(avio_closep(&m.format->pb), path, "closing " + temporary.filename().string());
}

struct Demuxer {
  AVFormatContext* format = nullptr;
  AVPacket* packet = nullptr;
  ~Demuxer() {
    av_packet_free(&packet);
    avformat_close_input(&format);
  }
};

EncodedTrack track_of(const AVStream& stream, const fs::path& path) {
  EncodedTrack track;
  track.parameters = video_detail::copied_parameters(stream.codecpar, path);
  track.time_base_num = stream.time_base.num;
  track.time_base_den = stream.time_base.den;
  track.frame_rate_num = stream.avg_frame_rate.num;
  track.frame_rate_den = stream.avg_frame_rate.den;
  if (stream.duration != AV_NOPTS_VALUE) track.seconds = stream.duration * av_q2d(stream.time_base);
  return track;
}

}  // namespace

void write_mp4(const fs::path& path, const EncodedTrack& video, const EncodedTrack& audio) {
  video_detail::quiet_libav();
  write_atomically(path, [&](const fs::path& temporary) { mux(temporary, path, video, audio); });
}

Mp4Tracks read_mp4_tracks(const fs::path& path) {
  video_detail::quiet_libav();
  Demuxer d;
  av_check(avformat_open_input(&d.format, path.c_str(), nullptr, nullptr), path, "cannot open");
  av_check(avformat_find_stream_info(d.format, nullptr), path, "reading the streams");
  const int video = av_find_best_stream(d.format, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  const int audio = av_find_best_stream(d.format, AVMEDIA_TYPE_AUDIO, -1, -1, nullptr, 0);
  if (video < 0) throw Error(path.string(), "has no video stream");
  if (audio < 0) throw Error(path.string(), "has no audio stream");
  Mp4Tracks tracks{track_of(*d.format->streams[video], path),
                   track_of(*d.format->streams[audio], path)};
  d.packet = av_packet_alloc();
  if (!d.packet) throw Error(path.string(), "out of memory for a packet");
  while (true) {
    const int read = av_read_frame(d.format, d.packet);
    if (read == AVERROR_EOF) break;
    av_check(read, path, "reading a packet");
    if (d.packet->stream_index == video) {
      tracks.video.packets.push_back(video_detail::encoded_packet(*d.packet));
    } else if (d.packet->stream_index == audio) {
      tracks.audio.packets.push_back(video_detail::encoded_packet(*d.packet));
    }
    av_packet_unref(d.packet);
  }
  return tracks;
}

}  // namespace lasyn
