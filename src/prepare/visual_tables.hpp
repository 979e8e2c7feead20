#pragma once

#include <string>
#include <vector>

#include "prepare/visual_prepare.hpp"

namespace lasyn {

// The CSV tables of the visual preparation, with a header line each.
// pca.csv: k, eigenvalue_cm2, contribution, cumulative_contribution, rmse_cm.
std::string pca_table(const VisualPrepareResult& result);
// utterances.csv: name, frames, N_frames, B_frames, L_frames, segments, sequence, trainable.
std::string utterance_table(const std::vector<UtteranceTranscription>& utterances);
// gmm_log_likelihood.csv: iteration, mean_log_likelihood (17 digits, to check monotony).
std::string log_likelihood_table(const std::vector<double>& log_likelihood);

}  // namespace lasyn
