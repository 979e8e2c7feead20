#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "formats/visual_summary_file.hpp"
#include "formats/work_layout.hpp"
#include "prepare/visual_classes.hpp"
#include "prepare/visual_label_score.hpp"

namespace lasyn {

// The visual half of `lasyn prepare` (section 3.2 of the paper): head pose out, neutral face
// subtracted, PCA, GMM clustering into N/B/L, and the files HTS-style training reads:
//   WORK/visual/model.json          neutral face, PCA, head reference, GMM (visual_model.hpp)
//   WORK/visual/cmp/NAME.cmp        HTK parameter files: PCA scores + head pose, with deltas
//   WORK/visual/lab/NAME.lab        the visual transcription, N/B/L segments
//   WORK/visual/utterances.csv      per utterance: frames, segments, classes, used for training
//   WORK/visual/pca.csv             eigenvalue, contribution and RMSE(k), k = 1..15 (or more)
//   WORK/visual/pca_contribution.svg, pca_rmse.svg, clusters.svg, gmm_log_likelihood.csv
//   WORK/visual/summary.json        what the report prints, except timings (so that the same
//                                   inputs give the same bytes)
// The directory is written aside and moved into place at the end, so a failed run leaves the
// previous WORK/visual as it was.
struct VisualPrepareOptions {
  int components = 4;                     // PCA components kept (the paper's choice)
  std::optional<double> variance_target;  // instead: the fewest components reaching this
  // Shortest segment kept in the transcriptions: twice the 5 frames a five-state
  // left-to-right HMM needs, and far below the shortest real segment (0.44 s in the demo
  // corpus's truth), so only GMM flicker at transitions goes.
  double min_segment_seconds = 0.1;
  int gmm_restarts = 8;
  std::uint64_t seed = 1;
  unsigned threads = 0;
  // Also write the matrix PCA ran on (deformations.npy, frames x 99), the PCA scores the GMM
  // ran on (features.npy, frames x k) and what each row is (frames.csv) here.
  std::optional<std::filesystem::path> dump_dir;
};

// The paper's Figures 3 and 4 show k = 1..15; more when more are kept.
inline constexpr int kReportedComponents = 15;

struct UtteranceTranscription {
  std::string name;
  std::size_t frames = 0;
  std::string sequence;  // e.g. "N B L B N"
  std::array<std::size_t, 3> class_frames{};
  bool trainable = false;  // holds all three classes (the paper's criterion)
};

struct VisualPrepareResult {
  std::filesystem::path corpus_dir, visual_dir;
  std::size_t frames = 0;
  int components = 0;
  double variance_kept = 0;                 // cumulative contribution of the kept components
  Eigen::VectorXd cumulative_contribution;  // k = 1..max(15, components)
  Eigen::VectorXd rmse;                     // cm, k = 1..max(15, components)
  Eigen::VectorXd eigenvalues;              // cm^2, all
  std::vector<double> gmm_log_likelihood;   // per frame, per EM iteration of the winner
  std::vector<double> restart_log_likelihoods;
  int gmm_restart = 0;
  bool gmm_converged = false;
  VisualClasses classes;
  int min_segment_frames = 0;
  std::vector<UtteranceTranscription> utterances;
  std::vector<std::string> warnings;
  std::optional<VisualLabelScore> truth;  // against truth/visual, when the corpus has it
  double seconds_reading = 0, seconds_pca = 0, seconds_gmm = 0, seconds_writing = 0;
};

VisualPrepareResult prepare_visual(const WorkLayout& layout, const VisualPrepareOptions& options);

std::string format_visual_prepare_summary(const VisualPrepareResult& result);
// What WORK/visual/summary.json holds (formats/visual_summary_file.hpp).
VisualPrepareSummary summarize_visual_prepare(const VisualPrepareResult& result);

}  // namespace lasyn
