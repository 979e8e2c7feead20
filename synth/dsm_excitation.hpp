#pragma once

// The deterministic plus stochastic model (DSM) of the residual (Drugman, Wilfart & Dutoit,
// Interspeech 2009): voiced excitation as a deterministic low band plus a noise high band,
// split at the maximum voiced frequency Fm.
//
// Pitch marks are those of the pulse/noise excitation (pitch_marks), so both place glottal
// closures alike. Per mark m with local period T:
//   * deterministic frame: the eigenresidual e (2N samples, two periods normalised to N samples
//     each, glottal closure at index N, already windowed to fall to zero at its ends as
//     Drugman's Hann-windowed residual frames are, so no further window is applied) resampled
//     to 2T samples centred on m: e(N + d N / T) at offsets |d| < T, read from e's Fourier
//     series over its 2N samples truncated to the harmonics below the output's Nyquist
//     frequency (k < T), and scaled to energy T, a pulse's sqrt(T)^2. The frames are
//     overlap-added and low-passed at Fm.
//   * stochastic part: white Gaussian noise high-passed at Fm, times a triangular envelope per
//     period, 1 at each mark and 0 half-way between marks (past a stretch's last mark it
//     continues with that mark's period). Its power in the period of mark m is the share rho
//     of e's resampled frame's energy at and above Fm (from the Fourier-series harmonics
//     k fs / (2T) >= Fm): the noise takes the place of the frame's high band, and the voiced
//     excitation keeps power about 1 per sample, as the pulse train's, which the MLSA gain
//     exp(c(0)) assumes.
// The low-pass h is a windowed sinc (Blackman window) of 2 H + 1 taps, H = round(5 ms * fs),
// normalised to unit DC gain: a transition band of about 550 Hz and ~74 dB stop band at any
// rate. The high-pass is its complement delta - h, so the two bands add up to the full one;
// both are applied centred (zero phase), so the pulses stay at the pitch marks.
//
// Voiced samples (frames with F0 > 0) get the DSM excitation; unvoiced samples get exactly the
// unit-variance noise of pulse_noise_excitation with the same seed. The high-band noise comes
// from Rng(seed).fork(1).
#include <span>
#include <vector>

#include "synth/pulse_noise_excitation.hpp"

namespace lasyn {

// f0.size() * options.frame_period samples (frame conventions of pulse_noise_excitation).
// Throws Error on the inputs pulse_noise_excitation rejects, on an eigenresidual that is
// empty, of odd size, not finite or all zero, and on max_voiced_frequency outside
// (0, sample_rate / 2).
std::vector<double> dsm_excitation(std::span<const double> f0,
                                   std::span<const double> eigenresidual,
                                   const ExcitationOptions& options = {},
                                   double max_voiced_frequency = 4000);

}  // namespace lasyn
