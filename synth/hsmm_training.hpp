#pragma once

// The HTS training recipe for speaker-dependent HSMMs (the HTS demo's Training.pl, steps
// HCompV .. HERest with HSMMs), in order:
//   1. variance floors: a fraction of each value's global variance (HCompV -f);
//   2. one model per unit (the labels' centre units, "monophones"), initialised by segmental
//      k-means on the unit's segments (HInit), then embedded re-estimation of all of them on
//      whole utterances (HERest);
//   3. full-context models, cloned from their unit's model; one E-step gathers each one's
//      statistics;
//   4. decision-tree clustering with the MDL criterion (HHEd TB with -m) of every stream and
//      state, and of the state durations, over the questions;
//   5. embedded re-estimation of the clustered (tied) models with explicit state durations;
//   6. global variance statistics per stream: the mean and variance, over the utterances, of each
//      static value's variance within the utterance.
// Nothing is random: the same data give the same voice, whatever the thread count.

#include <functional>
#include <set>
#include <string>
#include <vector>

#include "formats/htsvoice.hpp"
#include "synth/context_clustering.hpp"
#include "synth/embedded_reestimation.hpp"
#include "synth/segmental_kmeans.hpp"

namespace lasyn {

struct TrainingData {
  ObservationLayout layout;
  std::vector<TrainingUtterance> utterances;
  std::vector<std::vector<std::string>> units;     // per utterance, the unit of each label
  std::vector<std::vector<std::string>> contexts;  // per utterance, each label's full context
};

struct TrainingOptions {
  int states = 5;
  double variance_floor = 0.01;  // of each value's global variance
  SegmentalKMeansOptions initialisation;
  int monophone_iterations = 5;
  int clustered_iterations = 5;
  double mdl_factor = 1.0;
  double min_leaf_occupancy = 10;          // frames, state trees
  double min_duration_leaf_occupancy = 3;  // state visits, the duration tree
  EStepOptions estep;
  // Units whose frames the global variance leaves out (HTS's "nosilgv": the variance of an
  // utterance's laughter, not of the silence around it).
  std::set<std::string> gv_excluded_units;
  std::function<void(const std::string&)> progress;  // one line per step; may be empty
};

// Log-likelihood per frame of each EM iteration of a stage: entry 0 is the model the stage
// starts from, entry i the model after i M-steps.
struct StageLog {
  std::string name;
  std::vector<double> log_likelihood;
  std::vector<double> seconds;  // of each E-step (timing only; not part of the result)
};

struct UnitTrainingResult {
  std::string unit;
  int segments = 0, frames = 0;
  std::vector<double> log_likelihood;  // segmental k-means, per iteration
};

struct TrainedVoice {
  ModelSet models;  // pools are the trees' leaves, in ContextTree::leaves() order
  std::vector<HtsQuestion> questions;
  std::vector<std::vector<ContextTree>> trees;  // [stream][state]
  ContextTree duration_tree;
  std::vector<StreamPdf> gv;  // per stream, over its static values
  std::vector<UnitTrainingResult> units;
  std::vector<StageLog> stages;     // monophones, clustered
  std::vector<std::string> failed;  // utterances left out of embedded training, with the reason
  int contexts = 0;                 // distinct full contexts in the data
};

// Throws Error for inconsistent data (label counts, frame widths), a unit none of whose
// segments is long enough, or a question set that cannot be matched.
TrainedVoice train_voice(const TrainingData& data, const std::vector<HtsQuestion>& questions,
                         const TrainingOptions& options);

// Global variance statistics (step 6) alone: per stream, the mean and variance over the
// utterances of the within-utterance variance of each static value (MSD streams: over the
// present frames, utterances with fewer than two of them left out).
std::vector<StreamPdf> global_variance_statistics(const ObservationLayout& layout,
                                                  const std::vector<TrainingUtterance>& utterances,
                                                  const VarianceFloors& floors);

// The utterances with the frames of the labels whose unit is in `units` removed (the rest
// concatenated, label starts dropped), for global_variance_statistics.
std::vector<TrainingUtterance> without_units(const TrainingData& data,
                                             const std::set<std::string>& units);

// Step 1 alone.
VarianceFloors variance_floors(const TrainingData& data, double fraction, int states);

}  // namespace lasyn
