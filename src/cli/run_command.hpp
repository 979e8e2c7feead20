#pragma once

#include <CLI/CLI.hpp>

namespace lasyn {

// `lasyn run [--corpus DIR] [--out OUT] [--utterances N] [--quick] [--full-size] [--grids N]
// [--scene S] [--width --height --fps --spp]`: the whole pipeline, skipping stages that are
// up to date (see run/run_pipeline.hpp).
void add_run_command(CLI::App& app);

}  // namespace lasyn
