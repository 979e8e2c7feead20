#pragma once

#include <CLI/CLI.hpp>

namespace lasyn {

// --threads T: the worker threads of a command (0: one per core). The same inputs give the
// same bytes whatever T is.
CLI::Option* add_threads_option(CLI::App& command, unsigned& threads);

}  // namespace lasyn
