#pragma once

#include <CLI/CLI.hpp>

namespace lasyn {

// lasyn study power: a design's power by simulation (analysis/power_analysis.hpp).
void add_study_power_command(CLI::App& study);

}  // namespace lasyn
