#pragma once

#include <CLI/CLI.hpp>

namespace lasyn {

// `lasyn prepare --corpus DIR --work WORK [...]`: the analysis that turns a corpus into
// training data (visual/ for now; see visual_prepare.hpp for what it writes).
void add_prepare_command(CLI::App& app);

}  // namespace lasyn
