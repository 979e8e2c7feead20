#pragma once

// Where every stage's files live. The stages talk only through files, so one type names them
// all, and every stage, `lasyn run` and the report take it instead of building paths by hand:
//
//   CORPUS/                  the corpus (corpus.json, bvh/, wav/, lab/, truth/)
//   WORK/visual, WORK/audio  what `lasyn prepare` writes per modality, and in voice/ what
//                            `lasyn train` makes of it
//   SYNTH_VISUAL/NAME.bvh    `lasyn synth`'s motion (default WORK/synth/visual)
//   SYNTH_AUDIO/NAME.wav     `lasyn synth`'s laughter (default WORK/synth/audio)
//   STIMULI/                 C1/ .. C4/, records/, manifest.json and .csv (`lasyn stimuli`)
//   GRIDS/                   a grid video and contact sheet per laugh (default STIMULI/grids)
//   STUDY/                   the perception test
//   RUN/                     `lasyn run`'s own files: report.html, timings.json,
//                            corpus-stats.json, stages/
//
// A command given some of these directories leaves the others empty; a stage reads only the
// ones it needs.
#include <filesystem>
#include <optional>
#include <string>

namespace lasyn {

// WORK/<modality>/voice: the trained voice (train/voice_training.hpp lists every file).
struct VoiceFiles {
  std::filesystem::path dir;

  std::filesystem::path htsvoice() const { return dir / "voice.htsvoice"; }
  std::filesystem::path summary() const { return dir / "summary.json"; }
  std::filesystem::path eigenresidual() const { return dir / "eigenresidual.txt"; }
  std::filesystem::path likelihood_plot() const { return dir / "log_likelihood.svg"; }
};

// WORK/visual or WORK/audio: one modality's model, transcriptions and observation files.
struct ModalityFiles {
  std::filesystem::path dir;

  std::filesystem::path model() const { return dir / "model.json"; }
  std::filesystem::path summary() const { return dir / "summary.json"; }
  std::filesystem::path labels() const { return dir / "lab"; }
  std::filesystem::path label(const std::string& utterance) const;  // lab/NAME.lab
  std::filesystem::path observations() const { return dir / "cmp"; }
  std::filesystem::path observation(const std::string& utterance) const;  // cmp/NAME.cmp
  VoiceFiles voice() const { return {dir / "voice"}; }
};

struct WorkLayout {
  std::filesystem::path corpus, work, synth_visual, synth_audio, stimuli, grids, study, run;

  // `lasyn run --out OUT [--corpus DIR]`: everything under OUT (the corpus in OUT/corpus unless
  // one is given), synthesis in OUT/work/synth, grids in OUT/stimuli/grids.
  static WorkLayout of_run(const std::filesystem::path& out,
                           const std::optional<std::filesystem::path>& corpus);
  // A corpus and a work directory, with the synthesized tracks in WORK/synth; no stimuli.
  static WorkLayout of_work(const std::filesystem::path& corpus, const std::filesystem::path& work);

  ModalityFiles visual() const { return {work / "visual"}; }
  ModalityFiles audio() const { return {work / "audio"}; }
  // "visual" or "audio"; Error otherwise.
  ModalityFiles modality(const std::string& name) const;
  // Where `lasyn synth` puts a modality's tracks: synth_visual or synth_audio.
  const std::filesystem::path& synthesized(const std::string& modality) const;

  std::filesystem::path corpus_truth() const { return corpus / "truth"; }
  std::filesystem::path stimuli_manifest() const { return stimuli / "manifest.json"; }
  std::filesystem::path corpus_stats() const { return run / "corpus-stats.json"; }
  std::filesystem::path timings() const { return run / "timings.json"; }
  std::filesystem::path report() const { return run / "report.html"; }
  std::filesystem::path stage_keys() const { return run / "stages"; }
  // `lasyn run --simulated-participants N`: a study taken by simulated raters, apart from the
  // real one, and its analysis.
  std::filesystem::path simulated_study() const { return run / "simulated-study"; }
  std::filesystem::path simulated_analysis() const { return run / "simulated-analysis"; }
};

}  // namespace lasyn
