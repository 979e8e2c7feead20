#include "synthesis/audio_synthesis.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>

#include "core/error.hpp"
#include "core/files.hpp"
#include "core/parallel.hpp"
#include "core/progress.hpp"
#include "core/rng.hpp"
#include "core/stopwatch.hpp"
#include "formats/audio_file.hpp"
#include "formats/audio_model.hpp"
#include "formats/corpus_manifest.hpp"
#include "formats/eigenresidual_file.hpp"
#include "formats/htsvoice.hpp"
#include "synth/voice_generation.hpp"
#include "synthesis/audio_synthesis_score.hpp"
#include "synthesis/synthesis_selection.hpp"
#include "train/voice_data.hpp"

namespace lasyn {

namespace fs = std::filesystem;

AudioScores& AudioScores::operator+=(const AudioScores& other) {
  synthesized += other.synthesized;
  baseline += other.baseline;
  original += other.original;
  vocoded.resize(std::max(vocoded.size(), other.vocoded.size()));
  for (std::size_t e = 0; e < other.vocoded.size(); ++e) vocoded[e] += other.vocoded[e];
  return *this;
}

namespace {

// Everything the utterances share, read once.
struct AudioVoice {
  VoiceData data;
  AudioModel model;
  HtsVoice voice;
  Eigenresidual eigenresidual;
  std::map<std::string, std::string> split;
};

AudioVoice read_audio_voice(const WorkLayout& layout, const AudioSynthesisOptions& options) {
  AudioVoice v{read_voice_data(layout, "audio"), {}, {}, {}, {}};
  v.model = read_audio_model(v.data.files.model());
  const VoiceFiles voice = v.data.files.voice();
  v.voice = read_htsvoice(voice.htsvoice());
  if (std::count(options.excitations.begin(), options.excitations.end(), Excitation::Dsm))
    v.eigenresidual = read_eigenresidual(voice.eigenresidual());
  v.split = voice_split(voice);
  return v;
}

AudioTrack generate_track(const AudioVoice& v, std::size_t u, bool use_gv) {
  const std::string file = v.data.files.label(v.data.names[u]).string();
  GenerationOptions options;
  options.use_gv = use_gv;
  const GeneratedParameters p = generate_from_voice(
      v.voice, full_context_labels(v.data.mono[u], v.data.context, file), options);
  AudioTrack track;
  track.mel_cepstrum = p.streams[0];
  for (Eigen::Index t = 0; t < p.streams[1].rows(); ++t)
    track.f0.push_back(p.voiced[1][std::size_t(t)] ? std::exp(p.streams[1](t, 0)) : 0.0);
  return track;
}

// hts_engine's -om / -of files: raw float32 in the machine's byte order.
void write_float32(const fs::path& path, const Eigen::MatrixXd& values) {
  std::string bytes(std::size_t(values.size()) * sizeof(float), '\0');
  std::size_t i = 0;
  for (Eigen::Index t = 0; t < values.rows(); ++t)
    for (Eigen::Index c = 0; c < values.cols(); ++c, ++i) {
      const auto value = static_cast<float>(values(t, c));
      std::memcpy(bytes.data() + i * sizeof(float), &value, sizeof(float));
    }
  write_file(path, bytes);
}

void write_parameters(const fs::path& out, const std::string& name, const AudioTrack& track) {
  write_float32(out / (name + ".mcp"), track.mel_cepstrum);
  Eigen::MatrixXd lf0(Eigen::Index(track.f0.size()), 1);
  for (std::size_t t = 0; t < track.f0.size(); ++t)
    lf0(Eigen::Index(t), 0) = track.f0[t] > 0 ? std::log(track.f0[t]) : kHtsUnvoiced;
  write_float32(out / (name + ".lf0"), lf0);
}

// The transcription's length in samples: the WAV lines up with the visual track to the sample.
std::size_t transcription_samples(const std::vector<Label>& labels, int sample_rate) {
  return static_cast<std::size_t>(std::llround(to_seconds(labels.back().end) * sample_rate));
}

fs::path wav_path(const fs::path& out, const AudioSynthesisOptions& options, Excitation e,
                  const std::string& name) {
  if (options.excitations.size() == 1) return out / (name + ".wav");
  return out / excitation_name(e) / (name + ".wav");
}

std::vector<float> to_float(std::vector<double> samples, std::size_t length) {
  samples.resize(length, 0.0);
  return {samples.begin(), samples.end()};
}

// The frames both tracks have (forced durations round the end the same way, but the analysis
// counts ceil(samples / hop) frames).
void truncate(AudioTrack& a, AudioTrack& b) {
  const auto frames = std::min(a.f0.size(), b.f0.size());
  for (AudioTrack* t : {&a, &b}) {
    t->f0.resize(frames);
    t->mel_cepstrum.conservativeResize(Eigen::Index(frames), Eigen::NoChange);
  }
}

// The HNR of the frames whose centre lies inside the waveform.
HarmonicNoiseTotals buzziness(const std::vector<float>& samples, const AudioVoice& v,
                              std::vector<double> f0, double max_voiced_frequency) {
  const auto hop = static_cast<std::size_t>(v.model.frame_period);
  f0.resize(std::min(f0.size(), (samples.size() + hop - 1) / hop));
  HarmonicNoiseOptions options;
  options.cutoff = max_voiced_frequency;
  return harmonic_noise_ratio_track(samples, v.model.sample_rate, f0, hop, options);
}

struct Originals {
  fs::path corpus;
  CorpusManifest manifest;
  std::map<std::string, std::string> wav;
  PhoneBaseline baseline;
};

Originals read_originals(const fs::path& corpus, const AudioVoice& v, unsigned threads) {
  Originals o{corpus, read_corpus_manifest(corpus), {}, {}};
  for (const CorpusUtterance& u : o.manifest.utterances) o.wav[u.name] = u.wav;
  std::vector<std::size_t> train;
  for (std::size_t u = 0; u < v.data.names.size(); ++u)
    if (utterance_set(v.split, v.data.names[u]) == "train") train.push_back(u);
  std::vector<TrainingUtterance> loaded(train.size());
  parallel_for(
      train.size(), [&](std::size_t i) { loaded[i] = load_training_utterance(v.data, train[i]); },
      threads);
  for (std::size_t i = 0; i < train.size(); ++i)
    o.baseline.add(audio_track_from_observations(loaded[i].frames, v.data.layout),
                   loaded[i].label_starts, v.data.mono[train[i]]);
  return o;
}

AudioScores score(const AudioVoice& v, const Originals& o, std::size_t u, AudioTrack synthesized,
                  const std::vector<std::vector<float>>& waveforms,
                  const AudioSynthesisOptions& options) {
  const std::string& name = v.data.names[u];
  const TrainingUtterance utt = load_training_utterance(v.data, u);
  AudioTrack original = audio_track_from_observations(utt.frames, v.data.layout);
  const std::vector<double> original_f0 = original.f0;
  truncate(original, synthesized);
  const std::size_t frames = original.f0.size();
  const std::vector<bool> mask = laughter_frames(frames, utt.label_starts, v.data.mono[u], v.data);
  AudioScores s;
  s.synthesized = audio_distortion(original, synthesized, mask);
  s.baseline = audio_distortion(original,
                                o.baseline.predict(frames, utt.label_starts, v.data.mono[u]), mask);
  const auto it = o.wav.find(name);
  if (it == o.wav.end())
    throw Error(o.corpus.string() + ": corpus.json has no utterance '" + name + "'");
  const Audio audio = read_audio(o.corpus / it->second, v.model.sample_rate);
  s.original = buzziness(audio.samples, v, original_f0, options.max_voiced_frequency);
  for (const std::vector<float>& w : waveforms)
    s.vocoded.push_back(buzziness(w, v, synthesized.f0, options.max_voiced_frequency));
  return s;
}

std::vector<AudioSetScores> pool_scores(const std::vector<AudioUtteranceSynthesis>& utterances) {
  std::vector<AudioSetScores> sets = {{"held-out", 0, {}}, {"train", 0, {}}};
  for (const AudioUtteranceSynthesis& u : utterances)
    for (AudioSetScores& s : sets)
      if (u.scores && s.set == u.set) {
        ++s.utterances;
        s.scores += *u.scores;
      }
  std::erase_if(sets, [](const AudioSetScores& s) { return s.utterances == 0; });
  return sets;
}

struct UtteranceTimes {
  double generating = 0;
  std::vector<double> vocoding;
};

}  // namespace

AudioSynthesisResult synthesize_audio(const WorkLayout& layout,
                                      const AudioSynthesisOptions& options) {
  const Stopwatch clock;
  if (options.excitations.empty()) throw Error("audio synthesis: no excitation chosen");
  const AudioVoice v = read_audio_voice(layout, options);
  const std::vector<std::size_t> which = chosen_utterances(v.data, options.utterances);
  const fs::path& out = layout.synth_audio;
  std::optional<Originals> originals;
  if (!layout.corpus.empty()) originals = read_originals(layout.corpus, v, options.threads);

  AudioSynthesisResult r;
  r.out_dir = out;
  r.excitations = options.excitations;
  r.sample_rate = v.model.sample_rate;
  r.utterances.resize(which.size());
  std::vector<UtteranceTimes> times(which.size());
  const Rng noise(options.seed);
  Progress progress("synthesizing audio", which.size());
  parallel_for(
      which.size(),
      [&](std::size_t i) {
        const std::size_t u = which[i];
        AudioUtteranceSynthesis& s = r.utterances[i];
        s.name = v.data.names[u];
        s.set = utterance_set(v.split, s.name);
        Stopwatch step;
        const AudioTrack track = generate_track(v, u, options.use_gv);
        times[i].generating = step.seconds();
        s.frames = track.f0.size();
        if (options.write_parameters) write_parameters(out, s.name, track);
        s.samples = transcription_samples(v.data.mono[u], v.model.sample_rate);
        VocoderOptions vocoder{
            double(v.model.sample_rate),  v.model.frame_period,    v.model.alpha, Excitation::Dsm,
            options.max_voiced_frequency, noise.fork(u).next_u64()};
        std::vector<std::vector<float>> waveforms;
        for (Excitation e : options.excitations) {
          step.restart();
          vocoder.excitation = e;
          waveforms.push_back(to_float(
              vocode(track.mel_cepstrum, track.f0, vocoder, v.eigenresidual.waveform), s.samples));
          times[i].vocoding.push_back(step.seconds());
          s.clipped += write_wav16(wav_path(out, options, e, s.name),
                                   {double(v.model.sample_rate), waveforms.back()});
        }
        if (originals) s.scores = score(v, *originals, u, track, waveforms, options);
        progress.advance();
      },
      options.threads);
  r.seconds_vocoding.assign(options.excitations.size(), 0.0);
  for (std::size_t i = 0; i < which.size(); ++i) {
    r.frames += r.utterances[i].frames;
    r.samples += r.utterances[i].samples;
    r.seconds_generating += times[i].generating;
    for (std::size_t e = 0; e < times[i].vocoding.size(); ++e)
      r.seconds_vocoding[e] += times[i].vocoding[e];
  }
  r.scores = pool_scores(r.utterances);
  if (originals) write_file(out / "scores.csv", audio_synthesis_scores_csv(r));
  r.seconds_total = clock.seconds();
  return r;
}

}  // namespace lasyn
