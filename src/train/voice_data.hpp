#pragma once

// What `lasyn prepare` left for one modality in WORK/<modality>, as the trainer and the
// synthesizer need it: the observation layout, the label format's settings, and per utterance
// its transcription and observation file.
//   visual: WORK/visual/model.json (streams FACE, k PCA scores, and HEAD, 6 pose values; 100 Hz),
//           lab/NAME.lab (N/B/L), cmp/NAME.cmp; bouts are the runs between neutral segments.
//   audio:  WORK/audio/model.json (streams MCP, order + 1 mel-cepstral coefficients, and MSD
//           LF0; 200 Hz), lab/NAME.lab (phones), cmp/NAME.cmp; bouts are the runs between
//           silences of at least the model's min_pause_seconds.
// Label times become frames as hts_engine turns them into frames for the voice's sampling rate
// and frame period, so that training sees the segments synthesis will force.

#include <filesystem>
#include <string>
#include <vector>

#include "formats/htk_label.hpp"
#include "formats/laughter_context.hpp"
#include "formats/work_layout.hpp"
#include "synth/embedded_reestimation.hpp"

namespace lasyn {

struct VoiceData {
  std::string modality;
  ModalityFiles files;  // WORK/<modality>
  double frame_rate = 100;
  // What the voice file declares to hts_engine: frame_rate = sampling_rate / frame_period. The
  // visual voice claims 48 kHz, the audio voice the corpus's rate.
  int sampling_rate = 48000;
  int frame_period = 480;
  // Audio: the global variance is of the laughter alone, as in HTS (nosilgv and GV_OFF_CONTEXT):
  // trained without the pause units' frames, and not applied to them at synthesis, where it
  // would stretch the flat silence into noise bursts.
  bool gv_without_pauses = false;
  std::vector<std::string> stream_options;  // per stream, the voice file's OPTION (audio: ALPHA)
  ObservationLayout layout;
  ContextOptions context;
  std::vector<std::string> names;        // every utterance with a transcription, sorted
  std::vector<std::vector<Label>> mono;  // per utterance
  // Per utterance: holds every unit class the modality needs for training (visual: N, B and L,
  // the paper's criterion, as `lasyn prepare` marks them in utterances.csv; audio: a phone
  // other than silence).
  std::vector<bool> trainable;
};

VoiceData read_voice_data(const WorkLayout& layout, const std::string& modality);

// The observations of utterance `index` and where its labels start. Throws Error naming the
// file when the frame width disagrees with the layout or the labels run past the frames.
TrainingUtterance load_training_utterance(const VoiceData& data, std::size_t index);

// Frame index of an HTK time as hts_engine finds it (label_time_to_frame, rounded half up).
int label_frame(std::int64_t time, const VoiceData& data);

}  // namespace lasyn
