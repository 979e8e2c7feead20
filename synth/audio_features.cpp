#include "synth/audio_features.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <optional>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "synth/dynamic_features.hpp"
#include "synth/mel_cepstrum.hpp"
#include "synth/spectral_envelope.hpp"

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

// The bins 0 .. n / 2 of an n-point DFT grid out of a spectrum on a finer one (n a power of two
// no longer than that spectrum's DFT).
std::vector<double> every_kth_bin(const std::vector<double>& spectrum, std::size_t n) {
  const std::size_t k = (spectrum.size() - 1) * 2 / n;
  if (k <= 1) return spectrum;
  std::vector<double> out(n / 2 + 1);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = spectrum[i * k];
  return out;
}

// One block of frames' spectra, by either method, into rows of `out`.
class BlockAnalysis {
 public:
  BlockAnalysis(const AudioFeatureOptions& options, double rate, std::size_t period,
                const std::vector<double>& window)
      : options_(options), rate_(rate), period_(period), window_(window) {}

  void run(std::span<const double> signal, std::span<const double> f0, std::size_t block,
           const MelCepstrumOptions& m, Eigen::MatrixXd& out) const {
    const auto frames = static_cast<std::size_t>(out.rows());
    const std::size_t end = std::min(frames, (block + 1) * kFramesPerBlock);
    MelCepstrumAnalyzer mcep(m);
    std::vector<double> frame;
    std::optional<SpectralEnvelopeAnalyzer> envelope;
    if (options_.spectrum == SpectrumMethod::CheapTrick)
      envelope.emplace(envelope_options(options_, rate_));
    for (std::size_t f = block * kFramesPerBlock; f < end; ++f) {
      std::vector<double> c;
      if (envelope) {
        envelope->analyse(signal, f * period_, f0[f], frame);
        c = mcep.analyse_power_spectrum(every_kth_bin(frame, std::size_t(m.fft_length)))
                .coefficients;
      } else {
        windowed_frame(signal, f, period_, window_, frame);
        c = mcep.analyse(frame).coefficients;
      }
      for (std::size_t j = 0; j < c.size(); ++j)
        out(static_cast<Eigen::Index>(f), static_cast<Eigen::Index>(j)) = c[j];
    }
  }

  static SpectralEnvelopeOptions envelope_options(const AudioFeatureOptions& options, double rate) {
    SpectralEnvelopeOptions e;
    e.sample_rate = rate;
    e.min_f0 = options.f0.min_f0;
    return e;
  }

 private:
  const AudioFeatureOptions& options_;
  double rate_;
  std::size_t period_;
  const std::vector<double>& window_;
};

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

const char* spectrum_method_name(SpectrumMethod method) {
  return method == SpectrumMethod::CheapTrick ? "cheaptrick" : "mcep";
}

SpectrumMethod spectrum_method_from_name(const std::string& name) {
  if (name == "cheaptrick") return SpectrumMethod::CheapTrick;
  if (name == "mcep") return SpectrumMethod::Mcep;
  throw Error("unknown spectrum method '" + name + "' (cheaptrick or mcep)");
}

AudioFeatures analyse_audio(std::span<const float> samples, double sample_rate,
                            const AudioFeatureOptions& options) {
  if (!std::isfinite(sample_rate) || sample_rate < 1000)
    throw Error("analyse_audio", fmt::format("sample rate {} Hz is below 1000", sample_rate));
  if (samples.empty()) throw Error("analyse_audio", "no samples");
  const std::size_t period = integer_hop(options.frame_period, sample_rate);
  const std::size_t length = samples_of(options.window_length, sample_rate, "window_length");
  const std::vector<double> window = sptk_window(length);
  // Both methods fit the mel-cepstrum on the same DFT grid: the pitch-adaptive envelope needs a
  // longer DFT to hold 3 periods of the lowest F0, but is smooth, so every k-th of its bins
  // samples it as finely as the fixed window's own periodogram would.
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
  const BlockAnalysis analysis(options, sample_rate, period, window);
  if (options.spectrum == SpectrumMethod::CheapTrick) {
    // The pitch-adaptive window needs each frame's F0 first.
    result.f0 = estimator.Run(samples);
    result.f0.resize(frames, 0.0);
    parallel_for(
        blocks, [&](std::size_t b) { analysis.run(signal, result.f0, b, m, result.mel_cepstrum); },
        options.threads);
    return result;
  }
  // Item 0 tracks F0 (one sequential pass) while the others analyse blocks of frames.
  parallel_for(
      blocks + 1,
      [&](std::size_t item) {
        if (item == 0)
          result.f0 = estimator.Run(samples);
        else
          analysis.run(signal, {}, item - 1, m, result.mel_cepstrum);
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
