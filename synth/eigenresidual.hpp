#pragma once

// Learning the eigenresidual, the deterministic part of the DSM excitation (Drugman, Wilfart
// and Dutoit 2009, "A deterministic plus stochastic model of the residual signal for improved
// parametric speech synthesis"): the first principal component of the residual's
// pitch-synchronous frames once they are normalised in pitch and energy.
//
// Per glottal closure instant g whose neighbours lie d_prev before and d_next after it, both
// within `period_tolerance` of the F0 track's period T0 (|d / T0 - 1| <= tolerance; the
// others sit next to a missed or spurious GCI), with T = (d_prev + d_next) / 2:
//   - the residual r(t), t in [g - T, g + T), is sampled at the 2 N instants
//     t_j = g + (j - N) T / N, j = 0 .. 2 N - 1, N = round(sample_rate / normalised_f0), by
//     band-limited (Hann-windowed sinc, 8 zero crossings each side) interpolation whose cutoff
//     is the lower of the two Nyquist rates, so that a period longer than N is low-passed
//     before it is shrunk. With normalised_f0 below the speaker's F0 every frame is stretched
//     and none loses bandwidth, which is why the default is 100 Hz, under laughter's 200-500.
//   - it is multiplied by the periodic Hann window w_j = (1 - cos(pi j / N)) / 2, which is 1
//     at the GCI (j = N) and 0 at the neighbouring ones: windows of pitch-synchronous frames
//     one period apart sum to 1, so synthesis can overlap-add resampled copies at any pitch.
//   - it is scaled to RMS 1 (frames with no energy are skipped).
// The eigenresidual is the eigenvector of the largest eigenvalue of the frames' second-moment
// matrix C = (1/K) sum_k x_k x_k^T, not of their covariance: the frames share one shape, which
// centring would remove (the mean *is* the shape), and the uncentred component is the single
// waveform that best fits every frame up to a gain, sign-invariant so that utterances of either
// polarity agree. Its share of the energy is lambda_1 / trace C. It is scaled to RMS 1 with its
// sign fixed so that the GCI sample, waveform[N], is negative (the glottal closure's negative
// spike in speech of positive polarity); were that sample 0, its largest-magnitude sample is
// made negative instead.

#include <cstddef>
#include <span>
#include <vector>

#include "formats/eigenresidual_file.hpp"

namespace lasyn {

struct EigenresidualUtterance {
  std::span<const double> residual;
  std::span<const std::size_t> gcis;  // strictly increasing sample positions in the residual
  std::span<const double> f0;         // Hz per frame, 0 = unvoiced
  // Samples between frame centres; sample n belongs to frame round(n / frame_period).
  double frame_period = 0;
};

struct EigenresidualOptions {
  double normalised_f0 = 100;     // Hz (F0*); N = round(sample_rate / normalised_f0) in [8, 1024]
  double period_tolerance = 0.3;  // in (0, 1)
  unsigned threads = 0;           // 0: one per core; results do not depend on it
};

struct EigenresidualFit {
  // normalised_f0 is sample_rate / N exactly, the rate the N samples really stand for.
  Eigenresidual eigenresidual;
  double explained_variance = 0;  // lambda_1 / trace C, in (0, 1]
  std::size_t frames = 0;         // GCI frames that entered C
  std::size_t gcis = 0;           // GCIs offered
};

// Throws Error on a sample rate below 1000 Hz, options out of range, an utterance with
// non-finite residual or F0 values, a negative F0, GCIs that are not strictly increasing
// inside the residual, or a frame period below one sample, and when no GCI gives a frame.
EigenresidualFit learn_eigenresidual(std::span<const EigenresidualUtterance> utterances,
                                     double sample_rate, const EigenresidualOptions& options = {});

// The normalised frame of one GCI as described above: 2 n samples for a local period of
// `period` samples (>= 1), all zero when that part of the residual is silent. Samples the
// frame needs beyond the residual's ends count as 0.
std::vector<double> normalised_residual_frame(std::span<const double> residual, std::size_t gci,
                                              double period, std::size_t n);

}  // namespace lasyn
