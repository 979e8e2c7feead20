#pragma once

// Embedded re-estimation of a model set with explicit state durations: the EM step HERest makes
// in HTS's HSMM training. Each utterance is the chain of its labels' models; the E-step runs
// hsmm_forward_backward over the whole chain and collects, for every pool entry, the
// occupancy-weighted sums that re-estimate it; the M-step turns them into Gaussians and
// duration distributions. Each EM iteration never lowers the total log-likelihood (the M-step
// is the exact maximum under the variance floors and the space-weight floor).
//
// The label boundaries of the transcription are not fixed but windowed: the boundary between
// two labels' models may fall at most `boundary_margin` frames from where the transcription
// puts it. That keeps each model on (about) its own segment, as the segmental initialisation
// put it there, and makes the E-step cost the sum over states of their windows squared instead
// of states x frames x maximum duration.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "synth/hsmm_forward_backward.hpp"
#include "synth/hsmm_model_set.hpp"

namespace lasyn {

// One utterance: its observation frames and where each label starts (frames). Label l covers
// frames label_starts[l] .. label_starts[l + 1] - 1, the last one up to the last frame.
struct TrainingUtterance {
  std::string name;
  Eigen::MatrixXd frames;  // T x layout width
  std::vector<int> label_starts;
};

// Occupancy-weighted sums of one pool Gaussian.
struct GaussianStatistics {
  double occupancy = 0;  // frames in the Gaussian's space
  double absent = 0;     // MSD: frames in the zero-dimensional space
  Eigen::VectorXd sum, sum_squares;
  GaussianStatistics& operator+=(const GaussianStatistics& other);
  // One frame with occupancy `gamma`: into the Gaussian's space when `present`, else into the
  // zero-dimensional one (x unused).
  void add(const Eigen::Ref<const Eigen::RowVectorXd>& x, double gamma, bool present);
};

struct ModelSetStatistics {
  std::vector<std::vector<std::vector<GaussianStatistics>>> pdfs;  // as ModelSet::pdfs
  std::vector<std::vector<DurationStatistics>> durations;          // [duration pdf][state]
  double log_likelihood = 0;  // of the utterances that were aligned
  double frames = 0;
  std::vector<std::string> failed;  // utterances no segmentation could align, with the reason

  static ModelSetStatistics zero(const ModelSet& set);
  ModelSetStatistics& operator+=(const ModelSetStatistics& other);
  double log_likelihood_per_frame() const { return frames > 0 ? log_likelihood / frames : 0; }
};

struct EStepOptions {
  int boundary_margin = 10;  // frames
  int max_duration = 0;      // HsmmOptions::max_duration
  unsigned threads = 0;      // results do not depend on it
};

// The E-step over all utterances; models[u][l] is the model of label l of utterance u. An
// utterance that cannot be aligned (fewer frames than states, say) is left out and listed in
// `failed`. Sums are formed in fixed blocks of utterances added in order, so they are the same
// to the last bit whatever the thread count.
ModelSetStatistics accumulate_statistics(const ModelSet& set,
                                         const std::vector<TrainingUtterance>& utterances,
                                         const std::vector<std::vector<ModelRef>>& models,
                                         const EStepOptions& options);

// Floors of the M-step: per stream, one variance floor per value (statics and dynamics); one
// floor for every state-duration variance; the least probability either MSD space keeps.
struct VarianceFloors {
  std::vector<Eigen::VectorXd> streams;
  double duration = 1;
  double space_weight = 1e-4;
};

// The M-step in place. A pool entry that gathered no occupancy keeps its parameters (an MSD
// Gaussian with no voiced frames keeps its mean and variance and takes the floor weight).
void reestimate(ModelSet& set, const ModelSetStatistics& statistics, const VarianceFloors& floors);

// The Gaussian ML estimate from sums, each variance floored.
StreamPdf gaussian_from_statistics(const GaussianStatistics& statistics,
                                   const Eigen::VectorXd& floor, double weight_floor, bool msd);

// Where each boundary of an utterance's state chain may fall (HsmmOptions::boundary_windows).
std::vector<std::pair<int, int>> label_boundary_windows(const std::vector<int>& label_starts,
                                                        int frames, int states, int margin);

}  // namespace lasyn
