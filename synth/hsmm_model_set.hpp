#pragma once

// A set of HSMMs whose states may be tied: every state of every model points, per stream, into a
// pool of Gaussians, and every model into a pool of duration distributions. Untied monophones,
// cloned full-context models and decision-tree-clustered models are all model sets; only the
// references differ.

#include <Eigen/Core>
#include <vector>

#include "synth/observation_layout.hpp"

namespace lasyn {

// One state's distribution in one stream: a diagonal Gaussian over the stream's values
// (statics and dynamics). For an MSD stream, `weight` is the probability of the Gaussian's
// (voiced) space and 1 - weight that of the zero-dimensional one; plain streams have weight 1.
struct StreamPdf {
  Eigen::VectorXd mean, variance;
  double weight = 1;
};

// One model's state durations, in frames: one Gaussian per state (a diagonal Gaussian over the
// vector of its state durations, as HTS clusters them).
struct DurationPdf {
  Eigen::VectorXd mean, variance;
};

// Which pool entries a model uses: pdf[stream][state] and duration.
struct ModelRef {
  std::vector<std::vector<int>> pdf;
  int duration = 0;
};

struct ModelSet {
  ObservationLayout layout;
  int states = 5;
  std::vector<std::vector<std::vector<StreamPdf>>> pdfs;  // [stream][state][index]
  std::vector<DurationPdf> durations;

  // An empty set with one pool per stream and state.
  static ModelSet empty(const ObservationLayout& layout, int states);
};

// log b(x) of frames under one state of one model: its pdfs (one per stream) summed over the
// streams. An MSD stream contributes log(weight) + log N(x) when the frame is present in it,
// log(1 - weight) otherwise (-infinity when that space has weight 0). The normalising constants
// and inverse variances are computed once, on construction.
class StateScorer {
 public:
  StateScorer(const ModelSet& set, const ModelRef& model, int state);
  double operator()(const Eigen::Ref<const Eigen::RowVectorXd>& frame) const;

 private:
  struct Stream {
    Eigen::RowVectorXd mean, inverse_variance;
    double log_constant = 0;  // log weight - 1/2 sum log(2 pi variance)
    double log_absent = 0;    // log(1 - weight), MSD only
  };
  const ObservationLayout* layout_;
  std::vector<Stream> streams_;
};

}  // namespace lasyn
