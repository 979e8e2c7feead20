#pragma once

// The report's objective evaluation: the synthesized motion and laughter scored against the
// originals (work/synth/visual/scores.csv, work/synth/audio/scores.csv), per set of utterances
// (train, held-out, untrainable) beside their baselines, and how each modality's voice was
// trained (work/MODALITY/voice/summary.json and its log-likelihood curve).
#include <filesystem>
#include <string>

namespace lasyn {

// HTML of the scores; throws Error naming a missing or malformed scores.csv.
std::string scores_html(const std::filesystem::path& out);

// HTML of both voices' training summaries, with their curves as inline SVG when present.
std::string voices_html(const std::filesystem::path& out);

}  // namespace lasyn
