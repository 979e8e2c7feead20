#pragma once

#include <CLI/CLI.hpp>

namespace lasyn {

// lasyn study analyse: the perception test's analysis (src/analysis/README.md).
void add_study_analyse_command(CLI::App& study);

}  // namespace lasyn
