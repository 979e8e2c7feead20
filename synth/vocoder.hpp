#pragma once

// The source-filter vocoder of an HTS voice: an excitation built from the F0 track drives the
// MLSA filter of the mel-cepstra (synth/mlsa_filter.hpp), both frame by frame at one frame
// period. Two excitations:
//   Pulse: HTS's baseline, a pulse train in voiced frames and white noise in unvoiced ones
//          (synth/pulse_noise_excitation.hpp), buzzy up to the Nyquist frequency;
//   Dsm:   the deterministic plus stochastic model of the residual (synth/dsm_excitation.hpp):
//          the voice's eigenresidual below the maximum voiced frequency, noise above it.

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace lasyn {

enum class Excitation { Pulse, Dsm };

const char* excitation_name(Excitation excitation);  // "pulse", "dsm"

struct VocoderOptions {
  double sample_rate = 16000;
  int frame_period = 80;  // samples per frame of the mel-cepstra and F0
  double alpha = 0.42;
  Excitation excitation = Excitation::Dsm;
  double max_voiced_frequency = 4000;  // Hz, Dsm only
  std::uint64_t seed = 1;              // of the excitation's noise
};

// The mel-cepstra as mlsa_synthesis and mlsa_inverse_filtering take them, one vector per
// frame, with the last frame repeated: they interpolate each frame towards the next, so the
// repeat lets the last frame filter its whole period with its own coefficients.
std::vector<std::vector<double>> mlsa_frames(const Eigen::MatrixXd& mel_cepstra);

// frames x frame_period samples for frames = f0.size() = mel_cepstra.rows(): the whole last
// frame is filtered with its own coefficients (mlsa_synthesis interpolates towards a next
// frame, so the last one is repeated). `eigenresidual` is needed for Dsm only. Throws
// lasyn::Error on mismatched sizes, no frames, bad options (those of the excitation and the
// filter), and if the filter turns unstable.
std::vector<double> vocode(const Eigen::MatrixXd& mel_cepstra, std::span<const double> f0,
                           const VocoderOptions& options,
                           std::span<const double> eigenresidual = {});

}  // namespace lasyn
