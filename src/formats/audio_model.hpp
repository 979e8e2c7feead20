#pragma once

// WORK/audio/model.json: how `lasyn prepare` analysed a corpus's audio, so that training,
// synthesis and the vocoder read the observation files the same way and can find the
// recordings again (the DSM eigenresidual is learnt from them at training time).
//
// Per 5 ms frame the observation (audio/cmp) is HTS's: the mel-cepstrum c(0..order) with its
// deltas and delta-deltas (stream MCP), then log F0 with its deltas (stream LF0, multi-space:
// -1e10 in unvoiced frames).

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace lasyn {

struct AudioModel {
  int sample_rate = 16000;  // Hz, the corpus's
  int frame_period = 80;    // samples between frames (5 ms at 16 kHz)
  int window_length = 400;  // samples of the analysis window (mcep) or of the F0 analysis
  std::string spectrum = "cheaptrick";  // "cheaptrick" (pitch-adaptive) or "mcep" (plain)
  int order = 34;                       // mel-cepstral order: order + 1 coefficients
  double alpha = 0.42;                  // all-pass constant of the mel-cepstra
  double min_f0 = 70, max_f0 = 600;     // Hz, the F0 search range
  double voicing_threshold = 0.55;
  std::filesystem::path corpus;  // absolute: the corpus directory the audio came from
  std::vector<std::string> pause_units{"sil"};  // phones that separate bouts
  double min_pause_seconds = 0.2;               // a shorter silence stays inside its bout

  double frame_rate() const { return double(sample_rate) / frame_period; }
};

inline constexpr std::string_view kAudioModelFormat = "lasyn-audio-model";
inline constexpr int kAudioModelVersion = 1;

// Throws Error naming the file and the field (a JSON pointer) for missing or unknown fields,
// wrong types, or values out of range (rates, a frame period longer than the window, an order
// below 1, |alpha| >= 1, an F0 range that is empty, an unknown spectrum method).
AudioModel parse_audio_model(std::string_view text, const std::string& file);
AudioModel read_audio_model(const std::filesystem::path& path);
std::string format_audio_model(const AudioModel& model);
void write_audio_model(const std::filesystem::path& path, const AudioModel& model);  // atomic

}  // namespace lasyn
