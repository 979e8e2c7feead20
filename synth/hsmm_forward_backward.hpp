#pragma once

// Forward-backward of a hidden semi-Markov model (HSMM), the E-step of HTS training with
// explicit state durations (Zen et al., "Hidden semi-Markov model based speech synthesis",
// ICSLP 2004 / IEICE 2007; HERest's HSMM re-estimation).
//
// The utterance is a left-to-right chain of S emitting states (the concatenated models of its
// labels), without skips: every state is visited exactly once, in order, and stays d frames,
// 1 <= d <= D. A segmentation (d_1, ..., d_S) with d_1 + ... + d_S = T scores
//
//   prod_s p_s(d_s) * prod_{t in state s's frames} b_s(t),
//
// and the posteriors below are over all segmentations, weighted by that score.
//
// Duration model: p_s(d) is the Gaussian density N(d; mean_s, variance_s) evaluated at the
// integer d, NOT renormalised over d = 1..D. This is what HTS does. It is also harmless: since
// every state is visited exactly once, a per-state normaliser would multiply every
// segmentation by the same constant, so it changes log P(O) by that constant and leaves every
// posterior (occupancies, duration statistics) exactly as it is.
//
// Cost: O(S * T * D) time, O(S * T) memory, in the log domain throughout. Only the band of
// feasible (state, frame) pairs is visited: state s (from 0) can start no earlier than frame s
// and no earlier than T - (S - s) * D, and no later than s * D or T - (S - s).

#include <Eigen/Core>
#include <utility>
#include <vector>

namespace lasyn {

// One state's duration distribution, in frames.
struct DurationGaussian {
  double mean = 1;
  double variance = 1;  // > 0
};

struct HsmmOptions {
  // The longest stay in one state, D, in frames; 0 means no bound (D = T).
  int max_duration = 0;
  // Optional window for each boundary b = 0..S (the frame at which state b starts; boundary S
  // is T): {earliest, latest}, intersected with the band. Embedded training pins the label
  // boundaries to near where the transcription puts them, which both keeps states inside their
  // labels and brings the cost down from O(S T D) to O(sum over states of window^2). Empty: no
  // windows.
  std::vector<std::pair<int, int>> boundary_windows;
};

// Sufficient statistics to re-estimate one duration Gaussian, summed over state visits (one
// visit per utterance for an untied state; add them up over utterances and tied states).
struct DurationStatistics {
  double count = 0;   // sum over d of P(state lasts d | O): 1 per visit
  double sum_d = 0;   // sum of E[d]
  double sum_d2 = 0;  // sum of E[d^2]

  DurationStatistics& operator+=(const DurationStatistics& other);
  // The M-step: mean = sum_d / count, variance = sum_d2 / count - mean^2. Both throw
  // lasyn::Error when count is 0.
  double mean() const;
  double variance() const;
};

struct HsmmPosteriors {
  double log_likelihood = 0;  // log P(O), over all segmentations
  // S x T: P(frame t in state s | O). Every column sums to 1.
  Eigen::MatrixXd occupancy;
  // S x D: entry (s, d - 1) is P(state s lasts d frames | O). Every row sums to 1. D here is
  // the effective bound min(max_duration or T, T - S + 1): longer stays are impossible.
  Eigen::MatrixXd duration_posterior;
  std::vector<DurationStatistics> durations;  // one per state, from duration_posterior
};

// log N(d; mean, variance) at the integer d, as used for p_s(d) above.
double log_duration_density(int d, const DurationGaussian& duration);

// The E-step for one utterance. `log_output` is S x T: log b_s(t) for state s at frame t
// (-infinity allowed for impossible frames; NaN and +infinity are not). `durations` has S
// entries. Throws lasyn::Error naming the numbers when no segmentation exists (T < S, or
// T > S * D), when every segmentation has zero probability, or on malformed input (a
// non-positive or non-finite variance, non-finite mean, a negative max_duration, windows that
// are not S + 1).
HsmmPosteriors hsmm_forward_backward(const Eigen::MatrixXd& log_output,
                                     const std::vector<DurationGaussian>& durations,
                                     const HsmmOptions& options = {});

}  // namespace lasyn
