#pragma once

// A trained voice as an hts_engine API 1.10 voice (.htsvoice): the duration model and every
// stream with its five state trees, PDFs, windows and global variance, the questions the
// trees ask, and the [GLOBAL] settings hts_engine needs to turn label times into frames.

#include <string>
#include <vector>

#include "formats/htsvoice.hpp"
#include "synth/hsmm_training.hpp"

namespace lasyn {

struct VoiceExportOptions {
  int sampling_frequency = 48000;  // Hz
  int frame_period = 480;          // samples: 100 frames per second at 48 kHz
  std::string fullcontext_format = "lasyn-laughter";
  std::string fullcontext_version = "1";
  std::string comment;
  std::vector<std::string> gv_off_context;  // label patterns whose frames skip GV
  std::vector<std::string> stream_options;  // per stream OPTION, e.g. "ALPHA=0.42"; may be empty
};

HtsVoice export_voice(const TrainedVoice& voice, const VoiceExportOptions& settings);

// The HTS windows as .htsvoice coefficients: {1}, {-0.5, 0, 0.5}, {1, -2, 1}, the first `count`.
std::vector<std::vector<double>> hts_window_coefficients(int count);

}  // namespace lasyn
