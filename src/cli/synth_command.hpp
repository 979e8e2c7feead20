#pragma once

#include <CLI/CLI.hpp>

namespace lasyn {

// `lasyn synth --work WORK --out DIR [--utterance NAME | --all] [--corpus DIR]`: synthesizes
// motion from the trained visual voice with durations forced by the transcriptions (see
// synthesis/visual_synthesis.hpp), and scores it against the corpus when given.
void add_synth_command(CLI::App& app);

}  // namespace lasyn
