#pragma once

// `lasyn synth` for the visual modality: for each utterance, its visual transcription (WORK/visual
// /lab) becomes full-context labels whose times force the durations, the trained voice
// (WORK/visual/voice/voice.htsvoice) generates PCA scores and head pose at 100 Hz the way
// hts_engine does (synth/voice_generation.hpp), and they become 99 marker coordinates plus the
// head pose, written as OUT/NAME.bvh in the corpus's BVH layout (values to 1e-4 cm and degree,
// as the corpus stores them; the scores are of what is written).
//
// With the corpus (when the layout names one), every synthesized motion is also scored against the
// original one, next to two baselines (visual_synthesis_score.hpp): the neutral face throughout,
// and each frame its class's mean face; both from the training utterances' original motions. Scores
// are pooled over the held-out utterances (the voice never saw them) and, separately, the training
// ones, and written as OUT/scores.csv (OUT: the layout's synth_visual).

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "formats/work_layout.hpp"
#include "synthesis/visual_synthesis_score.hpp"

namespace lasyn {

struct VisualSynthesisOptions {
  std::vector<std::string> utterances;  // empty: all of them
  bool use_gv = true;
  unsigned threads = 0;
};

struct UtteranceSynthesis {
  std::string name, set;  // set: train, held-out or untrainable (split.csv)
  std::size_t frames = 0;
  std::optional<ScoreTotals> synthesized, neutral, class_mean;  // with a corpus
  double original_jump_cm = 0;
};

struct SetScores {
  std::string set;
  std::size_t utterances = 0;
  ScoreTotals synthesized, neutral, class_mean;
  double original_jump_cm = 0;  // largest frame-to-frame marker jump of the originals
};

struct VisualSynthesisResult {
  std::filesystem::path out_dir;
  std::vector<UtteranceSynthesis> utterances;
  std::vector<SetScores> scores;     // held-out, then train; only with a corpus
  std::vector<std::string> markers;  // the model's, for the scores by marker
  std::size_t frames = 0;
  double seconds_generating = 0;  // parameter generation and conversion to motion, all threads
  double seconds_total = 0;
};

VisualSynthesisResult synthesize_visual(const WorkLayout& layout,
                                        const VisualSynthesisOptions& options);

std::string format_visual_synthesis_summary(const VisualSynthesisResult& result);
// One row per scored utterance: RMSEs of the synthesis and both baselines, and the jumps.
std::string visual_synthesis_scores_csv(const VisualSynthesisResult& result);
// OUT/marker_scores.csv: one row per set and marker, the marker's RMSE for the synthesis and
// both baselines, so that the markers a model synthesizes worst can be named.
std::string visual_synthesis_marker_scores_csv(const VisualSynthesisResult& result);

}  // namespace lasyn
