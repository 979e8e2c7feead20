#pragma once

// Parameter generation from an .htsvoice, as hts_engine API 1.10 does it between labels and
// vocoder (HTS_Engine_generate_state_sequence, then HTS_Engine_generate_parameter_sequence):
// state durations from the duration trees, per state and stream the PDF of that state's tree,
// MSD voicing, GV, then MLPG. A single voice (interpolation weight 1) is assumed.

#include <Eigen/Core>
#include <vector>

#include "formats/htk_label.hpp"
#include "formats/htsvoice.hpp"

namespace lasyn {

// hts_engine's value for the frames of an MSD stream that are not voiced (LZERO), as its -of
// file holds it.
inline constexpr double kHtsUnvoiced = -1.0e10;

struct GenerationOptions {
  // hts_engine -vp: the label end times force the durations (aligned_state_durations); false:
  // the durations the models expect (unaligned_state_durations at `speed`).
  bool use_alignment = true;
  double speed = 1.0;  // hts_engine -r; used only without alignment, as in hts_engine
  // hts_engine -u: a state is voiced in an MSD stream when its MSD weight exceeds this. Applies to
  // every MSD stream (hts_engine's -u sets it for stream 1, the only MSD stream of its voices).
  double msd_threshold = 0.5;
  // Whether the streams whose USE_GV is set apply it. hts_engine has no switch for this: false
  // gives what it does with a copy of the voice whose USE_GV flags are all 0.
  bool use_gv = true;
  // Per stream (hts_engine -jm, -jf): scales the GV target variances; empty means all 1. Weight
  // 0 does not disable GV, it targets a flat trajectory, as in hts_engine.
  std::vector<double> gv_weights;
};

struct GeneratedParameters {
  std::vector<int> state_durations;  // frames per state, all models in order
  // Per voice stream: frames x vector length, the static features. Unvoiced frames of MSD
  // streams hold kHtsUnvoiced.
  std::vector<Eigen::MatrixXd> streams;
  std::vector<std::vector<bool>> voiced;  // per stream per frame; all true for non-MSD streams
};

// Labels are full-context names with times; hts_engine ignores label start times under
// alignment (each model starts where the previous one ended, the first at frame 0), and so does
// this. The GV PDF of each stream is chosen by the first label, as in hts_engine; labels
// matching voice.gv_off_context take no part in GV.
//
// Throws Error (naming the label by its 1-based position) for a label that no tree serves or, under
// alignment, one that ends fewer frames after the previous end than the model has states; also
// for inconsistent voices (PDF sizes that disagree with the stream), no labels, and unusable
// options.
GeneratedParameters generate_from_voice(const HtsVoice& voice, const std::vector<Label>& labels,
                                        const GenerationOptions& options = {});

}  // namespace lasyn
