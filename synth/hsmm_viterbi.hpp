#pragma once

// The single best segmentation of frames over a left-to-right chain of states with explicit
// durations (each state visited once, for 1..D frames): the alignment step of segmental k-means
// initialisation (HInit's Viterbi, with the state durations of an HSMM). Same model and
// conventions as hsmm_forward_backward.hpp.

#include <Eigen/Core>
#include <vector>

#include "synth/hsmm_forward_backward.hpp"

namespace lasyn {

struct HsmmAlignment {
  double log_likelihood = 0;   // of the best segmentation
  std::vector<int> durations;  // frames per state, summing to T
};

// `log_output` is S x T. Ties go to the shorter stay of the later state, so the result is
// always the same. Throws Error when no segmentation has a finite score
// (T < S, T > S * max_duration, or impossible frames everywhere).
HsmmAlignment hsmm_viterbi(const Eigen::MatrixXd& log_output,
                           const std::vector<DurationGaussian>& durations, int max_duration = 0);

}  // namespace lasyn
