#pragma once

#include <CLI/CLI.hpp>

namespace lasyn {

// `lasyn train --work WORK [--modality visual|audio] [...]`: trains a modality's HSMM voice
// from what `lasyn prepare` wrote (see train/voice_training.hpp).
void add_train_command(CLI::App& app);

}  // namespace lasyn
