#include "render/video/audio_resample.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

extern "C" {
#include <libavutil/channel_layout.h>
#include <libavutil/samplefmt.h>
#include <libswresample/swresample.h>
}

#include "core/error.hpp"
#include "render/video/av_check.hpp"

namespace lasyn {
namespace {

void check_audio(const Audio& audio) {
  if (!(audio.sample_rate >= 1 && audio.sample_rate <= 1e6) ||
      audio.sample_rate != std::round(audio.sample_rate))
    throw Error(fmt::format("audio: sample rate {:f} Hz is not a positive whole number up to 1 MHz",
                            audio.sample_rate));
  if (audio.samples.empty()) throw Error("audio: no samples");
  if (!std::all_of(audio.samples.begin(), audio.samples.end(),
                   [](float x) { return std::isfinite(x); }))
    throw Error("audio: NaN or infinite sample");
}

struct SwrFree {
  void operator()(SwrContext* context) const { swr_free(&context); }
};

}  // namespace

std::vector<float> resample_mono(const Audio& audio, int rate) {
  check_audio(audio);
  if (rate <= 0) throw Error(fmt::format("audio: output sample rate {} Hz", rate));
  const int input_rate = static_cast<int>(audio.sample_rate);
  if (input_rate == rate) return audio.samples;
  if (audio.samples.size() > (1u << 30)) throw Error("audio: too many samples to resample");
  const auto input_count = static_cast<int>(audio.samples.size());

  AVChannelLayout mono;
  av_channel_layout_default(&mono, 1);
  SwrContext* raw = nullptr;
  const std::string what = fmt::format("resampling {} Hz audio", input_rate);
  video_detail::av_check(swr_alloc_set_opts2(&raw, &mono, AV_SAMPLE_FMT_FLT, rate, &mono,
                                             AV_SAMPLE_FMT_FLT, input_rate, 0, nullptr),
                         "audio", what);
  std::unique_ptr<SwrContext, SwrFree> swr(raw);
  video_detail::av_check(swr_init(swr.get()), "audio", what);

  const int capacity = swr_get_out_samples(swr.get(), input_count) + 64;
  std::vector<float> out(static_cast<std::size_t>(capacity));
  auto* out_data = reinterpret_cast<std::uint8_t*>(out.data());
  const auto* in_data = reinterpret_cast<const std::uint8_t*>(audio.samples.data());
  const int converted = video_detail::av_check(
      swr_convert(swr.get(), &out_data, capacity, &in_data, input_count), "audio", what);
  // The filter's tail is still buffered; a call without input releases it.
  auto* tail = out_data + converted * sizeof(float);
  const int flushed = video_detail::av_check(
      swr_convert(swr.get(), &tail, capacity - converted, nullptr, 0), "audio", what);
  out.resize(static_cast<std::size_t>(converted + flushed));
  const auto length =
      static_cast<std::size_t>(std::llround(static_cast<double>(input_count) * rate / input_rate));
  out.resize(length, 0.0f);
  return out;
}

}  // namespace lasyn
