#pragma once

#include <CLI/CLI.hpp>

namespace lasyn {

// `lasyn grid --stimuli STIM --utterance NAME --out G.mp4 [--audio C1|C2|C3|C4|turns]
// [--sheet G.png] [--sheet-frames K]`: the four stimuli STIM/C1..C4/NAME.mp4 as a labelled 2x2
// grid video and a contact sheet (see stimuli/comparison_grid.hpp).
void add_grid_command(CLI::App& app);

}  // namespace lasyn
