#pragma once

// The acoustic features an HTS voice is trained on, from a recording: per 5 ms frame the
// mel-cepstrum (the spectrum stream, "MCP") and F0 (the MSD stream "LF0"), framed as the HTS
// demo's recipe frames with SPTK (`frame -p`), and assembled into observation frames with their
// dynamic features.

#include <Eigen/Core>
#include <span>
#include <string>
#include <vector>

#include "synth/f0_estimator.hpp"
#include "synth/observation_layout.hpp"

namespace lasyn {

// How each frame's spectral envelope is found before it becomes a mel-cepstrum.
//   CheapTrick: pitch-adaptive (synth/spectral_envelope.hpp), the envelope between the
//     harmonics whatever the F0: what laughter at 300-500 Hz needs, and the default.
//   Mcep: SPTK's `mcep` on the fixed 25 ms Blackman frame, as the HTS demo recipe does; at high
//     F0 its mel-cepstrum follows the harmonics.
enum class SpectrumMethod { CheapTrick, Mcep };

const char* spectrum_method_name(SpectrumMethod method);  // "cheaptrick", "mcep"
// Throws lasyn::Error for any other name.
SpectrumMethod spectrum_method_from_name(const std::string& name);

struct AudioFeatureOptions {
  SpectrumMethod spectrum = SpectrumMethod::CheapTrick;
  double frame_period = 0.005;   // s; must be a whole number of samples (HTS frames are hops)
  double window_length = 0.025;  // s; rounded to samples, at least 2
  int order = 34;                // mel-cepstral order M
  double alpha = 0;              // all-pass constant; 0 takes default_alpha(sample rate)
  // F0 search range and voicing; its frame_period is ignored (frame_period above is used).
  F0Options f0;
  unsigned threads = 0;  // 0: one per core; results do not depend on it
};

struct AudioFeatures {
  Eigen::MatrixXd mel_cepstrum;  // T x (order + 1)
  std::vector<double> f0;        // T values, Hz, 0 in unvoiced frames
  double frame_rate = 0;         // frames per second
};

// Frames as SPTK's `frame -l L -p P` cuts them (frame i centred on sample i * P, T =
// ceil(samples / P)); F0 by F0Estimator on the same frames. The spectrum, by `spectrum`:
//   Mcep: each frame Blackman-windowed (power normalisation) and analysed by `mcep` with an FFT
//     of the next power of two >= L and -e 1e-8;
//   CheapTrick: the pitch-adaptive envelope at the frame's centre for its F0 (500 Hz analysis
//     where unvoiced), then the same mel-cepstral fit applied to that envelope (`mcep -q 4`).
// Throws lasyn::Error on no samples, a non-finite sample, a rate or options out of range, or a
// frame period that is not a whole number of samples (within 1e-9).
AudioFeatures analyse_audio(std::span<const float> samples, double sample_rate,
                            const AudioFeatureOptions& options);

// {"MCP", order + 1, false}, {"LF0", 1, true}, 3 windows (static, delta, delta-delta).
ObservationLayout audio_layout(int order);

// T x audio_layout(order).width(): the mel-cepstrum with its HTS deltas, then log F0 with its
// deltas. Log F0 deltas are taken within each voiced run, the run's edge frames repeated as at
// an utterance's ends, so no delta ever mixes in an unvoiced frame; in unvoiced frames all three
// LF0 columns are kUnvoicedValue. Throws lasyn::Error if f0 and the mel-cepstrum disagree in
// frame count or a value is non-finite or negative F0.
Eigen::MatrixXd audio_observations(const AudioFeatures& features);

}  // namespace lasyn
