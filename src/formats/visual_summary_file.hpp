#pragma once

// WORK/visual/summary.json: what the visual half of `lasyn prepare` found (PCA, GMM, the
// classes, the transcriptions, and the clustering against a ground truth when the corpus has
// one), as prepare/visual_prepare.hpp writes it and the run report reads it. Timings are left
// out, so that the same inputs give the same bytes. NaN is written as null.
#include <array>
#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/distribution.hpp"

namespace lasyn {

struct VisualClassSummary {
  int component = 0;        // of the GMM
  double spread_cm2 = 0;    // trace of its covariance in PCA space
  double magnitude_cm = 0;  // RMS displacement of its mean face from the neutral face
  std::size_t frames = 0;
};

struct VisualTruthSummary {
  std::size_t frames = 0;
  double agreement = 0;                                   // fraction of frames whose class agrees
  std::array<std::array<std::size_t, 3>, 3> confusion{};  // frames [truth][found], N B L
  std::size_t reference_boundaries = 0, found_boundaries = 0, unmatched_boundaries = 0;
  double boundaries_within_100ms = 0, boundaries_within_50ms = 0;
  Distribution boundary_offset_seconds;
};

struct VisualPrepareSummary {
  std::string corpus;  // the corpus directory
  std::size_t frames = 0, utterances = 0;
  int components = 0;
  double variance_kept = 0;
  std::vector<double> cumulative_contribution, rmse_cm;  // k = 1, 2, ...
  int gmm_restart = 0;
  bool gmm_converged = false;
  std::size_t gmm_iterations = 0;
  double gmm_mean_log_likelihood = 0;
  std::vector<double> restart_log_likelihoods;
  std::array<VisualClassSummary, 3> classes;  // N, B, L
  int min_segment_frames = 0;
  std::vector<std::string> left_out_of_training, warnings;
  std::optional<VisualTruthSummary> truth;
};

nlohmann::json visual_summary_json(const VisualPrepareSummary& summary);
// The JSON, indented by two, atomically.
void write_visual_summary(const std::filesystem::path& path, const VisualPrepareSummary& summary);
// Errors name `file` and the field.
VisualPrepareSummary parse_visual_summary(std::string_view text, const std::string& file);
VisualPrepareSummary read_visual_summary(const std::filesystem::path& path);

}  // namespace lasyn
