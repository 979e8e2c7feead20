#pragma once

// Objective distances between an original utterance and its synthesis, frame by frame. The
// synthesis uses the original's durations, so both have the same 5 ms frames and frame t of
// one is compared with frame t of the other (no alignment).
//
// - Mel-cepstral distortion of frame t, excluding the energy term c(0):
//     MCD_t = (10 / ln 10) * sqrt(2 * sum_{m=1..M} (c_m - c'_m)^2)   dB.
// - F0 error of a frame voiced in both, in cents: 1200 * log2(f / f'). F0 RMSE is the root of
//   the mean squared error over those frames.
// - Voicing error: the fraction of compared frames whose voiced/unvoiced decision differs,
//   split into V->U (original voiced, synthesis unvoiced) and U->V.
// F0 tracks hold Hz per frame with 0 meaning unvoiced, as F0Estimator returns them.
//
// AudioDistortion accumulates sums and frame counts rather than per-utterance means, so that
// adding several utterances (or += several accumulators) pools their frames: the result is the
// mean over all frames, and a long utterance weighs more than a short one. A mask chooses the
// frames that count (all frames, frames voiced in both, frames where the original is not
// silent, ...).

#include <Eigen/Core>
#include <cstddef>
#include <span>
#include <vector>

namespace lasyn {

struct AudioDistortion {
  double mcd_sum = 0;  // dB, summed over mcd_frames
  std::size_t mcd_frames = 0;
  double f0_squared_cents_sum = 0;  // cents^2, over f0_frames (voiced in both)
  std::size_t f0_frames = 0;
  std::size_t voicing_frames = 0;      // frames whose voicing was compared
  std::size_t voiced_to_unvoiced = 0;  // original voiced, synthesis unvoiced
  std::size_t unvoiced_to_voiced = 0;  // original unvoiced, synthesis voiced

  // Adds the frames t with mask[t] (every frame without a mask) of two T x (M + 1)
  // mel-cepstra. Throws lasyn::Error, leaving the accumulator unchanged, if the shapes differ,
  // M < 1, the mask has other than T entries or a coefficient is non-finite.
  void add_mel_cepstra(const Eigen::MatrixXd& original, const Eigen::MatrixXd& synthesized,
                       const std::vector<bool>& mask);
  void add_mel_cepstra(const Eigen::MatrixXd& original, const Eigen::MatrixXd& synthesized);

  // Adds the voicing of the frames t with mask[t] (every frame without a mask), and the F0
  // error of those among them voiced in both. Throws lasyn::Error, leaving the accumulator
  // unchanged, if the tracks or the mask differ in length or a value is negative or non-finite.
  void add_f0(std::span<const double> original, std::span<const double> synthesized,
              const std::vector<bool>& mask);
  void add_f0(std::span<const double> original, std::span<const double> synthesized);

  // Pools another accumulator's frames into this one.
  AudioDistortion& operator+=(const AudioDistortion& other);

  // Means over the pooled frames; NaN when no frame was added.
  double mcd_db() const;
  double f0_rmse_cents() const;
  double voicing_error() const;  // (V->U + U->V) / voicing_frames
};

// mask[t] = both tracks voiced (F0 > 0) at frame t, for MCD over voiced frames. Throws
// lasyn::Error if the lengths differ or a value is negative or non-finite.
std::vector<bool> voiced_in_both(std::span<const double> original,
                                 std::span<const double> synthesized);

}  // namespace lasyn
