#pragma once

#include <CLI/CLI.hpp>

namespace lasyn {

// lasyn study init | serve | export | status: the online perception test.
void add_study_command(CLI::App& app);

}  // namespace lasyn
