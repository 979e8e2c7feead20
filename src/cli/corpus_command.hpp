#pragma once

#include <CLI/CLI.hpp>

namespace lasyn {

// `lasyn corpus --out DIR [--utterances N] [--seed S] [--rate HZ]` generates the demo corpus;
// `lasyn corpus stats DIR [--json FILE] [--visual-labels DIR]` describes any corpus.
void add_corpus_command(CLI::App& app);

}  // namespace lasyn
