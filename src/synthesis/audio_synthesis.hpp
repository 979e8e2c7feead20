#pragma once

// `lasyn synth` for the audio modality: for each utterance its phonetic transcription
// (WORK/audio/lab) becomes full-context labels whose times force the durations, the trained
// voice (WORK/audio/voice/voice.htsvoice) generates mel-cepstra and log F0 every 5 ms the way
// hts_engine does, and the vocoder (synth/vocoder.hpp) turns them into a waveform, written as
// 16-bit WAV at the corpus's rate and exactly as long as the transcription (the last label's
// end, to the sample), so it lines up with the visual track. With both excitations the files go
// to OUT/pulse/NAME.wav and OUT/dsm/NAME.wav, otherwise to OUT/NAME.wav. On request the
// generated parameters are written too, as hts_engine's -om and -of write them: OUT/NAME.mcp
// (float32, frames x (order + 1)) and OUT/NAME.lf0 (float32, -1e10 where unvoiced). OUT is the
// layout's synth_audio.
//
// With the corpus (when the layout names one), every synthesis is also measured against the
// original recording on the frames of its laughter phones (audio_synthesis_score.hpp): mel-cepstral
// distortion, F0 RMSE and voicing error of the generated parameters, next to the phone-mean
// baseline, and buzziness, the harmonic-to-noise ratio above the maximum voiced frequency in voiced
// frames, of the original and of each excitation's waveform; the scores go to OUT/scores.csv.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "formats/work_layout.hpp"
#include "synth/audio_distortion.hpp"
#include "synth/harmonic_noise_ratio.hpp"
#include "synth/vocoder.hpp"

namespace lasyn {

struct AudioSynthesisOptions {
  std::vector<std::string> utterances;  // empty: all of them
  std::vector<Excitation> excitations{Excitation::Dsm};
  bool use_gv = true;
  bool write_parameters = false;       // OUT/NAME.mcp and OUT/NAME.lf0
  double max_voiced_frequency = 4000;  // Hz: DSM's split, and where buzziness is measured
  std::uint64_t seed = 1;              // of the excitation noise (each utterance its own stream)
  unsigned threads = 0;
};

struct AudioScores {
  AudioDistortion synthesized, baseline;
  HarmonicNoiseTotals original;
  std::vector<HarmonicNoiseTotals> vocoded;  // per excitation, in the options' order

  AudioScores& operator+=(const AudioScores& other);
};

struct AudioUtteranceSynthesis {
  std::string name, set;  // set: train, held-out or untrainable (split.csv)
  std::size_t frames = 0, samples = 0, clipped = 0;
  std::optional<AudioScores> scores;
};

struct AudioSetScores {
  std::string set;
  std::size_t utterances = 0;
  AudioScores scores;
};

struct AudioSynthesisResult {
  std::filesystem::path out_dir;
  std::vector<Excitation> excitations;
  double sample_rate = 0;
  std::vector<AudioUtteranceSynthesis> utterances;
  std::vector<AudioSetScores> scores;  // held-out, then train; only with a corpus
  std::size_t frames = 0, samples = 0;
  // Summed over utterances (each on one thread): parameter generation, and vocoding per
  // excitation.
  double seconds_generating = 0;
  std::vector<double> seconds_vocoding;
  double seconds_total = 0;
};

AudioSynthesisResult synthesize_audio(const WorkLayout& layout,
                                      const AudioSynthesisOptions& options);

std::string format_audio_synthesis_summary(const AudioSynthesisResult& result);
// One row per measured utterance.
std::string audio_synthesis_scores_csv(const AudioSynthesisResult& result);

}  // namespace lasyn
