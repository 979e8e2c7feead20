#pragma once

// The audio half of `lasyn prepare` (section 3.1 of the paper): per 5 ms frame a mel-cepstrum
// and F0 from each recording (synth/audio_features.hpp), into the files HTS-style training
// reads:
//   WORK/audio/model.json        the analysis settings and the corpus (formats/audio_model.hpp)
//   WORK/audio/cmp/NAME.cmp      HTK parameter files: MCP and MSD LF0 with their deltas
//   WORK/audio/lab/NAME.lab      the phonetic transcription, as the corpus has it
//   WORK/audio/utterances.csv    per utterance: frames, voiced frames, phones, used for training
//   WORK/audio/summary.json      what the report prints, except timings
// The directory is written aside and moved into place at the end, so a failed run leaves the
// previous WORK/audio as it was.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/distribution.hpp"
#include "formats/audio_model.hpp"
#include "formats/work_layout.hpp"
#include "synth/audio_features.hpp"

namespace lasyn {

struct AudioPrepareOptions {
  AudioFeatureOptions features;    // its alpha 0 takes default_alpha(the corpus's rate)
  double min_pause_seconds = 0.2;  // silences shorter than this stay inside their bout
  unsigned threads = 0;
};

struct AudioUtterance {
  std::string name;
  std::size_t frames = 0, voiced_frames = 0, phones = 0;
  bool trainable = false;  // holds a phone other than silence
};

struct AudioPrepareResult {
  std::filesystem::path corpus_dir, audio_dir;
  AudioModel model;
  std::vector<AudioUtterance> utterances;
  std::size_t frames = 0, voiced_frames = 0;
  Distribution f0;  // Hz, over the voiced frames
  double audio_seconds = 0, seconds_analysing = 0;
};

AudioPrepareResult prepare_audio(const WorkLayout& layout, const AudioPrepareOptions& options);

std::string format_audio_prepare_summary(const AudioPrepareResult& result);
nlohmann::json audio_prepare_json(const AudioPrepareResult& result);

}  // namespace lasyn
