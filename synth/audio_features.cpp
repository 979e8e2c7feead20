#include "synth/audio_features.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "synth/dynamic_features.hpp"
#include "synth/mel_cepstrum.hpp"

namespace lasyn {
namespace {

// Frames analysed per parallel item: enough to amortise an analyzer's tables, fixed so that the
// split (and so nothing at all) depends on the thread count.
constexpr std::size_t kFramesPerBlock = 64;

std::size_t samples_of(double seconds, double rate, const char* field) {
  const double n = seconds * rate;
  if (!std::isfinite(n) || n < 0.5 || n > 1e9)
    throw Error("analyse_audio", fmt::format("{} {} s is not a usable number of samples at {} Hz",
                                             field, seconds, rate));
  return static_cast<std::size_t>(std::llround(n));
}

std::size_t integer_hop(double frame_period, double rate) {
  const std::size_t hop = samples_of(frame_period, rate, "frame_period");
  if (std::abs(frame_period * rate - static_cast<double>(hop)) > 1e-9)
    throw Error("analyse_audio",
                fmt::format("frame_period {} s is {} samples at {} Hz, not a whole number",
                            frame_period, frame_period * rate, rate));
  return hop;
}

MelCepstrumOptions mcep_options(const AudioFeatureOptions& options, double rate,
                                std::size_t length) {
  if (options.order < 0)
    throw Error("analyse_audio", fmt::format("order {} is negative", options.order));
  MelCepstrumOptions m;
  m.order = options.order;
  m.alpha = options.alpha == 0 ? default_alpha(rate) : options.alpha;
  m.fft_length = static_cast<int>(std::bit_ceil(length));
  m.small_value = 1e-8;  // the HTS demo's `mcep -e 1.0E-08`: silence stays finite
  return m;
}

// Frame f as sptk_frames cuts it, times the window; cut one at a time so that a long recording
// never holds all its frames at once.
void windowed_frame(std::span<const double> signal, std::size_t f, std::size_t period,
                    const std::vector<double>& window, std::vector<double>& out) {
  sptk_frame(signal, f, window.size(), period, out);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] *= window[i];
}

void analyse_block(std::span<const double> signal, std::size_t block, std::size_t period,
                   const std::vector<double>& window, const MelCepstrumOptions& m,
                   Eigen::MatrixXd& out) {
  MelCepstrumAnalyzer analyzer(m);
  std::vector<double> frame;
  const auto frames = static_cast<std::size_t>(out.rows());
  const std::size_t end = std::min(frames, (block + 1) * kFramesPerBlock);
  for (std::size_t f = block * kFramesPerBlock; f < end; ++f) {
    windowed_frame(signal, f, period, window, frame);
    const std::vector<double> c = analyzer.analyse(frame).coefficients;
    for (std::size_t j = 0; j < c.size(); ++j)
      out(static_cast<Eigen::Index>(f), static_cast<Eigen::Index>(j)) = c[j];
  }
}

std::vector<double> to_double(std::span<const float> samples) {
  std::vector<double> out(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (!std::isfinite(samples[i]))
      throw Error("analyse_audio", fmt::format("sample {} is not finite", i));
    out[i] = samples[i];
  }
  return out;
}

}  // namespace

AudioFeatures analyse_audio(std::span<const float> samples, double sample_rate,
                            const AudioFeatureOptions& options) {
  if (!std::isfinite(sample_rate) || sample_rate < 1000)
    throw Error("analyse_audio", fmt::format("sample rate {} Hz is below 1000", sample_rate));
  if (samples.empty()) throw Error("analyse_audio", "no samples");
  const std::size_t period = integer_hop(options.frame_period, sample_rate);
  const std::size_t length = samples_of(options.window_length, sample_rate, "window_length");
  const std::vector<double> window = sptk_window(length);
  const MelCepstrumOptions m = mcep_options(options, sample_rate, length);
  { const MelCepstrumAnalyzer check(m); }  // rejects bad options before any thread starts
  F0Options f0_options = options.f0;
  f0_options.frame_period = options.frame_period;
  const F0Estimator estimator(sample_rate, f0_options);
  const std::vector<double> signal = to_double(samples);

  const std::size_t frames = (signal.size() + period - 1) / period;
  AudioFeatures result;
  result.frame_rate = sample_rate / static_cast<double>(period);
  result.mel_cepstrum.resize(static_cast<Eigen::Index>(frames), options.order + 1);
  const std::size_t blocks = (frames + kFramesPerBlock - 1) / kFramesPerBlock;
  // Item 0 tracks F0 (one sequential pass) while the others analyse blocks of frames.
  parallel_for(
      blocks + 1,
      [&](std::size_t item) {
        if (item == 0)
          result.f0 = estimator.Run(samples);
        else
          analyse_block(signal, item - 1, period, window, m, result.mel_cepstrum);
      },
      options.threads);
  // Both count ceil(samples / hop) frames with an integer hop, so this only guards against a
  // rounding difference in F0Estimator's fractional-hop arithmetic: the missing frame at the
  // end is unvoiced, a surplus one is dropped.
  result.f0.resize(frames, 0.0);
  return result;
}

ObservationLayout audio_layout(int order) {
  if (order < 0) throw Error("audio_layout", fmt::format("order {} is negative", order));
  return {{{"MCP", order + 1, false}, {"LF0", 1, true}}, 3};
}

namespace {

void check_features(const AudioFeatures& features) {
  const Eigen::MatrixXd& mc = features.mel_cepstrum;
  if (mc.cols() < 1) throw Error("audio_observations", "mel-cepstrum has no coefficients");
  if (static_cast<std::size_t>(mc.rows()) != features.f0.size())
    throw Error("audio_observations", fmt::format("{} mel-cepstral frames but {} F0 values",
                                                  mc.rows(), features.f0.size()));
  if (!mc.allFinite()) throw Error("audio_observations", "mel-cepstrum is not finite");
  for (std::size_t t = 0; t < features.f0.size(); ++t)
    if (!std::isfinite(features.f0[t]) || features.f0[t] < 0)
      throw Error("audio_observations",
                  fmt::format("frame {}: F0 {} is not a frequency", t, features.f0[t]));
}

// Log F0 with deltas for frames [begin, end), all voiced.
void voiced_run(const std::vector<double>& f0, Eigen::Index begin, Eigen::Index end,
                Eigen::Ref<Eigen::MatrixXd> out) {
  Eigen::MatrixXd lf0(end - begin, 1);
  for (Eigen::Index t = begin; t < end; ++t)
    lf0(t - begin, 0) = std::log(f0[static_cast<std::size_t>(t)]);
  out.middleRows(begin, end - begin) = append_dynamic_features(lf0);
}

}  // namespace

Eigen::MatrixXd audio_observations(const AudioFeatures& features) {
  check_features(features);
  const Eigen::MatrixXd& mc = features.mel_cepstrum;
  const ObservationLayout layout = audio_layout(static_cast<int>(mc.cols()) - 1);
  const Eigen::Index frames = mc.rows();
  Eigen::MatrixXd out(frames, layout.width());
  if (frames == 0) return out;
  out.leftCols(layout.stream_width(0)) = append_dynamic_features(mc);
  auto lf0 = out.middleCols(layout.offset(1), layout.stream_width(1));
  lf0.setConstant(kUnvoicedValue);
  Eigen::Index t = 0;
  while (t < frames) {
    if (features.f0[static_cast<std::size_t>(t)] <= 0) {
      ++t;
      continue;
    }
    Eigen::Index end = t;
    while (end < frames && features.f0[static_cast<std::size_t>(end)] > 0) ++end;
    voiced_run(features.f0, t, end, lf0);
    t = end;
  }
  return out;
}

}  // namespace lasyn
