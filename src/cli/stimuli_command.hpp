#pragma once

#include <CLI/CLI.hpp>

namespace lasyn {

// `lasyn stimuli --corpus DIR --work WORK --out STIM [--scene S] [--shard I/N | --merge]
// [--conditions C1,C2,C3,C4] [--synth-motion DIR --synth-audio DIR] [--width --height --fps
// --spp]`: the perception test's videos (see stimuli/stimulus_batch.hpp).
void add_stimuli_command(CLI::App& app);

}  // namespace lasyn
