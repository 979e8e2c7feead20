#pragma once

// The report's objective evaluation: the synthesized motion and laughter scored against the
// originals (SYNTH_VISUAL/scores.csv, SYNTH_AUDIO/scores.csv), per set of utterances (train,
// held-out, untrainable) beside their baselines, and how each modality's voice was trained
// (WORK/MODALITY/voice/summary.json and its log-likelihood curve).
#include <string>

#include "formats/work_layout.hpp"

namespace lasyn {

// HTML of the scores; throws Error naming a missing or malformed scores.csv.
std::string scores_html(const WorkLayout& layout);

// HTML of both voices' training summaries, with their curves as inline SVG when present.
std::string voices_html(const WorkLayout& layout);

}  // namespace lasyn
