#include "train/voice_eigenresidual.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "formats/audio_file.hpp"
#include "formats/corpus_manifest.hpp"
#include "synth/glottal_closure.hpp"
#include "synth/mlsa_filter.hpp"
#include "synth/vocoder.hpp"
#include "train/audio_track.hpp"

namespace lasyn {

namespace fs = std::filesystem;

namespace {

// The voiced part of one recording's residual: from two of its longest periods before its first
// glottal closure to two after its last, with the closures counted from there.
struct ResidualExcerpt {
  std::vector<double> residual;
  std::vector<std::size_t> gcis;
  std::vector<double> f0;
};

ResidualExcerpt excerpt(const VoiceData& data, const AudioModel& model, const fs::path& wav,
                        std::size_t u) {
  const Audio audio = read_audio(wav, model.sample_rate);
  const AudioTrack track =
      audio_track_from_observations(load_training_utterance(data, u).frames, data.layout);
  const std::size_t expected = track.f0.size() * std::size_t(model.frame_period);
  if (audio.samples.size() > expected || audio.samples.size() + model.frame_period <= expected)
    throw Error(fmt::format(
        "{}: {} samples do not make the {} frames of its observation file (prepare again?)",
        wav.string(), audio.samples.size(), track.f0.size()));
  const std::vector<double> speech(audio.samples.begin(), audio.samples.end());
  MlsaSynthesisOptions filter;
  filter.frame_period = model.frame_period;
  std::vector<double> residual =
      mlsa_inverse_filtering(speech, mlsa_frames(track.mel_cepstrum), model.alpha, filter);
  residual.resize(speech.size());
  const std::vector<std::size_t> gcis =
      detect_glottal_closures(speech, residual, model.sample_rate, track.f0, model.frame_period);
  ResidualExcerpt e;
  if (gcis.empty()) return e;
  // Cut at a frame boundary, so the F0 track keeps its frames' places relative to the samples.
  const auto period = std::size_t(model.frame_period);
  const auto margin = static_cast<std::size_t>(2 * model.sample_rate / model.min_f0);
  const std::size_t first_frame = gcis.front() > margin ? (gcis.front() - margin) / period : 0;
  const std::size_t first = first_frame * period;
  const std::size_t end = std::min(residual.size(), gcis.back() + margin);
  e.residual.assign(residual.begin() + std::ptrdiff_t(first),
                    residual.begin() + std::ptrdiff_t(end));
  e.f0.assign(track.f0.begin() + std::ptrdiff_t(first_frame), track.f0.end());
  for (std::size_t g : gcis) e.gcis.push_back(g - first);
  return e;
}

}  // namespace

EigenresidualFit learn_voice_eigenresidual(const VoiceData& data, const AudioModel& model,
                                           const std::vector<std::size_t>& utterances,
                                           unsigned threads) {
  const CorpusManifest manifest = read_corpus_manifest(model.corpus);
  std::map<std::string, std::string> wav;
  for (const CorpusUtterance& u : manifest.utterances) wav[u.name] = u.wav;
  std::vector<ResidualExcerpt> excerpts(utterances.size());
  parallel_for(
      utterances.size(),
      [&](std::size_t i) {
        const std::string& name = data.names[utterances[i]];
        const auto it = wav.find(name);
        if (it == wav.end())
          throw Error(model.corpus.string() + ": corpus.json has no utterance '" + name + "'");
        excerpts[i] = excerpt(data, model, model.corpus / it->second, utterances[i]);
      },
      threads);
  std::vector<EigenresidualUtterance> input;
  for (const ResidualExcerpt& e : excerpts)
    if (!e.gcis.empty()) input.push_back({e.residual, e.gcis, e.f0, double(model.frame_period)});
  EigenresidualOptions options;
  options.threads = threads;
  return learn_eigenresidual(input, model.sample_rate, options);
}

}  // namespace lasyn
