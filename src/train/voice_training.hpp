#pragma once

// `lasyn train`: a modality's voice from what `lasyn prepare` wrote (voice_data.hpp), by the
// HTS recipe (synth/hsmm_training.hpp), into WORK/<modality>/voice:
//   voice.htsvoice       the trained voice, for lasyn synth and for hts_engine
//   questions.hed        the questions the trees were grown with (HHEd format)
//   full/NAME.lab        every utterance's full-context labels (formats/laughter_context.hpp)
//   lists/mono.list, lists/full.list, train.scp   HTS's model and file lists (train.scp: the
//                        training utterances' observation files, relative to WORK/<modality>)
//   split.csv            which utterances trained the voice and which were held out
//   training.csv         log-likelihood per frame of every EM iteration
//   log_likelihood.svg   the same, plotted
//   summary.json         what the report prints, timings excepted
//   eigenresidual.txt    audio only: the DSM excitation's eigenresidual (voice_eigenresidual.hpp)
// The directory is written aside and moved into place at the end.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "formats/voice_summary_file.hpp"
#include "formats/work_layout.hpp"
#include "synth/eigenresidual.hpp"
#include "synth/hsmm_training.hpp"

namespace lasyn {

struct VoiceTrainingOptions {
  std::string modality = "visual";
  // Fraction of the trainable utterances held out of training, drawn with `seed`, for scoring
  // synthesis against the originals; 0 trains on all of them.
  double hold_out = 0.1;
  std::uint64_t seed = 1;
  // An edited question file; default: laughter_questions of the training contexts.
  std::optional<std::filesystem::path> questions;
  TrainingOptions training;
};

struct VoiceTrainingResult {
  std::filesystem::path voice_dir;
  std::vector<std::string> training, held_out, untrainable;
  std::size_t training_frames = 0;
  int questions = 0;
  bool default_questions = true;
  TrainedVoice voice;
  std::optional<EigenresidualFit> eigenresidual;  // audio only
  double seconds_loading = 0, seconds_training = 0, seconds_eigenresidual = 0;
};

VoiceTrainingResult train_modality(const WorkLayout& layout, const VoiceTrainingOptions& options);

std::string format_voice_training_summary(const VoiceTrainingResult& result);
// What WORK/<modality>/voice/summary.json holds (formats/voice_summary_file.hpp).
VoiceTrainingSummary summarize_voice_training(const VoiceTrainingResult& result);

// The seeded split: `count` of the names (sorted order in, drawn by a seeded shuffle) held out.
std::vector<std::string> held_out_names(const std::vector<std::string>& names, double fraction,
                                        std::uint64_t seed);

}  // namespace lasyn
