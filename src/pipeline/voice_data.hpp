#pragma once

// What `lasyn prepare` left for one modality in WORK/<modality>, as the trainer and the
// synthesizer need it: the observation layout, the label format's settings, and per utterance
// its transcription and observation file.
//   visual: WORK/visual/model.json (streams FACE, k PCA scores, and HEAD, 6 pose values; 100 Hz),
//           lab/NAME.lab (N/B/L), cmp/NAME.cmp; bouts are the runs between neutral segments.
// The audio modality is not prepared by this version of lasyn (its analysis is still to come);
// asking for it is an error that says so.

#include <filesystem>
#include <string>
#include <vector>

#include "formats/htk_label.hpp"
#include "formats/laughter_context.hpp"
#include "synth/embedded_reestimation.hpp"

namespace lasyn {

struct VoiceData {
  std::string modality;
  std::filesystem::path dir;  // WORK/<modality>
  double frame_rate = 100;
  ObservationLayout layout;
  ContextOptions context;
  std::vector<std::string> names;        // every utterance with a transcription, sorted
  std::vector<std::vector<Label>> mono;  // per utterance
  // Per utterance: holds every unit class the modality needs for training (visual: N, B and L,
  // the paper's criterion, as `lasyn prepare` marks them in utterances.csv).
  std::vector<bool> trainable;
};

VoiceData read_voice_data(const std::filesystem::path& work, const std::string& modality);

// The observations of utterance `index` and where its labels start. Throws Error naming the
// file when the frame width disagrees with the layout or the labels run past the frames.
TrainingUtterance load_training_utterance(const VoiceData& data, std::size_t index);

// Frame index of an HTK time at the modality's frame rate, rounded to the nearest frame.
int label_frame(std::int64_t time, double frame_rate);

}  // namespace lasyn
