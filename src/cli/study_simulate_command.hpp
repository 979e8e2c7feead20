#pragma once

#include <CLI/CLI.hpp>

namespace lasyn {

// lasyn study simulate: synthetic participants through a study (analysis/study_simulation.hpp).
void add_study_simulate_command(CLI::App& study);

}  // namespace lasyn
