#include "prepare/audio_prepare.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/error.hpp"
#include "core/files.hpp"
#include "core/parallel.hpp"
#include "core/progress.hpp"
#include "core/stopwatch.hpp"
#include "formats/audio_file.hpp"
#include "formats/corpus_manifest.hpp"
#include "formats/htk_label.hpp"
#include "formats/htk_parameters.hpp"
#include "synth/mel_cepstrum.hpp"

namespace lasyn {

namespace fs = std::filesystem;

namespace {

struct UtteranceAnalysis {
  AudioUtterance summary;
  std::vector<double> voiced_f0;
};

// HTS aligns models to a transcription that tiles the recording: from 0, without gaps.
void check_tiling(const std::vector<Label>& labels, const fs::path& file) {
  if (labels.empty()) throw Error(file.string(), "no labels");
  if (labels.front().start != 0) throw Error(file.string(), 1, "the transcription must start at 0");
  for (std::size_t i = 1; i < labels.size(); ++i)
    if (labels[i].start != labels[i - 1].end)
      throw Error(file.string(), int(i + 1),
                  fmt::format("label starts at {:.7f} s, but the previous one ends at {:.7f} s "
                              "(a transcription must have no gaps or overlaps)",
                              to_seconds(labels[i].start), to_seconds(labels[i - 1].end)));
}

HtkParameters observation_file(const Eigen::MatrixXd& observations, int frame_period,
                               int sample_rate) {
  HtkParameters p;
  p.sample_period = static_cast<std::int32_t>(
      std::lround(double(kHtkUnitsPerSecond) * frame_period / sample_rate));
  p.dimension = static_cast<int>(observations.cols());
  p.data.reserve(observations.size());
  for (Eigen::Index t = 0; t < observations.rows(); ++t)
    for (Eigen::Index i = 0; i < observations.cols(); ++i)
      p.data.push_back(static_cast<float>(observations(t, i)));
  return p;
}

UtteranceAnalysis analyse_utterance(const fs::path& corpus_dir, const CorpusManifest& manifest,
                                    const CorpusUtterance& u, const AudioModel& model,
                                    const AudioFeatureOptions& features,
                                    const ModalityFiles& staging) {
  const Audio audio = read_audio(corpus_dir / u.wav, manifest.audio_rate);
  const fs::path lab = corpus_dir / u.lab;
  const std::vector<Label> labels = read_labels(lab);
  check_tiling(labels, lab);
  const std::int64_t frame = to_htk_units(double(model.frame_period) / model.sample_rate);
  check_labels_within(labels, to_htk_units(audio.duration()), frame, lab.string());
  AudioFeatures f;
  try {
    f = analyse_audio(audio.samples, audio.sample_rate, features);
  } catch (const Error& e) {
    throw Error((corpus_dir / u.wav).string() + ": " + e.what());
  }
  write_labels(staging.label(u.name), labels);
  write_htk_parameters(
      staging.observation(u.name),
      observation_file(audio_observations(f), model.frame_period, model.sample_rate));
  UtteranceAnalysis out;
  out.summary = {u.name, f.f0.size(), 0, labels.size(), false};
  for (double hz : f.f0)
    if (hz > 0) out.voiced_f0.push_back(hz);
  out.summary.voiced_frames = out.voiced_f0.size();
  for (const Label& label : labels)
    if (manifest.phones.category(label.name) != PhoneSet::Category::Silence)
      out.summary.trainable = true;
  return out;
}

AudioModel make_model(const fs::path& corpus_dir, const CorpusManifest& manifest,
                      const AudioPrepareOptions& options) {
  AudioModel m;
  const double rate = manifest.audio_rate;
  if (rate != std::floor(rate)) throw Error(corpus_dir.string(), "audio rate is not whole Hz");
  m.sample_rate = static_cast<int>(rate);
  const AudioFeatureOptions& f = options.features;
  m.frame_period = static_cast<int>(std::lround(f.frame_period * rate));
  m.window_length = static_cast<int>(std::lround(f.window_length * rate));
  m.spectrum = spectrum_method_name(f.spectrum);
  m.order = f.order;
  m.alpha = f.alpha == 0 ? default_alpha(rate) : f.alpha;
  m.min_f0 = f.f0.min_f0;
  m.max_f0 = f.f0.max_f0;
  m.voicing_threshold = f.f0.voicing_threshold;
  m.corpus = fs::absolute(corpus_dir).lexically_normal();
  m.pause_units = manifest.phones.silence;
  m.min_pause_seconds = options.min_pause_seconds;
  return m;
}

std::string utterance_table(const std::vector<AudioUtterance>& utterances) {
  std::string out = "utterance,frames,voiced_frames,phones,trainable\n";
  for (const AudioUtterance& u : utterances)
    out += fmt::format("{},{},{},{},{}\n", u.name, u.frames, u.voiced_frames, u.phones,
                       u.trainable ? "yes" : "no");
  return out;
}

}  // namespace

AudioPrepareResult prepare_audio(const WorkLayout& layout, const AudioPrepareOptions& options) {
  const fs::path& corpus_dir = layout.corpus;
  AudioPrepareResult r;
  r.corpus_dir = corpus_dir;
  r.audio_dir = layout.audio().dir;
  const CorpusManifest manifest = read_corpus_manifest(corpus_dir);
  r.model = make_model(corpus_dir, manifest, options);
  AudioFeatureOptions features = options.features;
  features.alpha = r.model.alpha;
  features.threads = 1;  // the utterances run in parallel instead

  Stopwatch clock;
  write_directory_atomically(r.audio_dir, [&](const fs::path& staging_dir) {
    const ModalityFiles staging{staging_dir};
    const std::vector<CorpusUtterance>& list = manifest.utterances;
    std::vector<UtteranceAnalysis> analyses(list.size());
    Progress progress("analysing audio", list.size());
    parallel_for(
        list.size(),
        [&](std::size_t i) {
          analyses[i] =
              analyse_utterance(corpus_dir, manifest, list[i], r.model, features, staging);
          progress.advance();
        },
        options.threads);
    std::vector<double> f0;
    for (UtteranceAnalysis& a : analyses) {
      r.utterances.push_back(a.summary);
      r.frames += a.summary.frames;
      r.voiced_frames += a.summary.voiced_frames;
      f0.insert(f0.end(), a.voiced_f0.begin(), a.voiced_f0.end());
    }
    r.audio_seconds = double(r.frames) / r.model.frame_rate();
    r.f0 = summarize(std::move(f0));
    write_audio_model(staging.model(), r.model);
    write_file(staging.dir / "utterances.csv", utterance_table(r.utterances));
    write_file(staging.summary(), audio_prepare_json(r).dump(2) + "\n");
  });
  r.seconds_analysing = clock.seconds();
  return r;
}

}  // namespace lasyn
