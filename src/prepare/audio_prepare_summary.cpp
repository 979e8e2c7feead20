// The text and JSON forms of AudioPrepareResult.
#include <fmt/format.h>

#include <algorithm>

#include "formats/distribution_json.hpp"
#include "prepare/audio_prepare.hpp"

namespace lasyn {

std::string format_audio_prepare_summary(const AudioPrepareResult& r) {
  const AudioModel& m = r.model;
  const auto untrainable = std::count_if(r.utterances.begin(), r.utterances.end(),
                                         [](const AudioUtterance& u) { return !u.trainable; });
  std::string out =
      fmt::format("audio preparation of {} -> {}\n", r.corpus_dir.string(), r.audio_dir.string());
  out += fmt::format("  frames: {} of {} ms in {} utterances ({:.1f} min at {} Hz)\n", r.frames,
                     1000.0 * m.frame_period / m.sample_rate, r.utterances.size(),
                     r.audio_seconds / 60, m.sample_rate);
  out += fmt::format("  spectrum: {} envelope, mel-cepstrum of order {} (alpha {}), window {} ms\n",
                     m.spectrum, m.order, m.alpha, 1000.0 * m.window_length / m.sample_rate);
  out += fmt::format(
      "  F0: search {:g}-{:g} Hz; {:.1f}% of frames voiced; p5 {:.0f}  median {:.0f}  p95 {:.0f} "
      "Hz\n",
      m.min_f0, m.max_f0, r.frames ? 100.0 * r.voiced_frames / r.frames : 0.0, r.f0.p5, r.f0.median,
      r.f0.p95);
  out += fmt::format(
      "  transcriptions: {} copied; {} that are silence only are left out of training "
      "(utterances.csv)\n",
      r.utterances.size(), untrainable);
  out += fmt::format("  time: {:.2f} s ({:.0f} times real time)\n", r.seconds_analysing,
                     r.audio_seconds / std::max(1e-9, r.seconds_analysing));
  return out;
}

nlohmann::json audio_prepare_json(const AudioPrepareResult& r) {
  nlohmann::json untrained = nlohmann::json::array();
  for (const AudioUtterance& u : r.utterances)
    if (!u.trainable) untrained.push_back(u.name);
  return {{"corpus", r.corpus_dir.string()},  {"frames", r.frames},
          {"voiced_frames", r.voiced_frames}, {"utterances", r.utterances.size()},
          {"spectrum", r.model.spectrum},     {"order", r.model.order},
          {"alpha", r.model.alpha},           {"f0_hz", to_json(r.f0)},
          {"left_out_of_training", untrained}};
}

}  // namespace lasyn
