#pragma once

// Segmental k-means initialisation of one unit's HSMM from its segments (HInit in the HTS
// recipe): cut every segment evenly over the states, estimate each state's Gaussians and
// duration from the frames it got, re-align every segment to its best segmentation
// (hsmm_viterbi), and repeat until the total best-path log-likelihood stops improving. Each
// iteration can only raise that total: re-estimation maximises it for the current
// segmentation, and re-alignment for the current parameters.

#include <Eigen/Core>
#include <vector>

#include "synth/embedded_reestimation.hpp"
#include "synth/hsmm_model_set.hpp"

namespace lasyn {

// Frames first .. first + count - 1 of an utterance's observations.
struct SegmentRef {
  const Eigen::MatrixXd* frames = nullptr;
  int first = 0, count = 0;
};

struct SegmentalKMeansOptions {
  int max_iterations = 10;
  double tolerance = 1e-4;  // stop when the log-likelihood per frame gains less
  unsigned threads = 0;     // segments are aligned in parallel; results do not depend on it
};

struct UnitInitialisation {
  std::vector<std::vector<StreamPdf>> pdfs;  // [stream][state]
  DurationPdf duration;
  std::vector<double> log_likelihood;  // best-path log-likelihood per frame, after each alignment
  int segments = 0;                    // segments used (those with at least one frame per state)
  int frames = 0;
};

// Throws Error when no segment has at least `states` frames.
UnitInitialisation initialise_unit(const ObservationLayout& layout, int states,
                                   const std::vector<SegmentRef>& segments,
                                   const VarianceFloors& floors,
                                   const SegmentalKMeansOptions& options = {});

}  // namespace lasyn
