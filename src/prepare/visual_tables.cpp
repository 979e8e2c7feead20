#include "prepare/visual_tables.hpp"

#include <fmt/core.h>

#include <algorithm>

namespace lasyn {

std::string pca_table(const VisualPrepareResult& r) {
  std::string csv = "k,eigenvalue_cm2,contribution,cumulative_contribution,rmse_cm\n";
  const double total = r.eigenvalues.sum();
  for (Eigen::Index k = 0; k < r.rmse.size(); ++k) {
    csv += fmt::format("{},{:.9g},{:.9g},{:.9g},{:.9g}\n", k + 1, r.eigenvalues[k],
                       r.eigenvalues[k] / total, r.cumulative_contribution[k], r.rmse[k]);
  }
  return csv;
}

std::string utterance_table(const std::vector<UtteranceTranscription>& utterances) {
  std::string csv = "name,frames,N_frames,B_frames,L_frames,segments,sequence,trainable\n";
  for (const UtteranceTranscription& u : utterances) {
    const auto segments = std::count(u.sequence.begin(), u.sequence.end(), ' ') + 1;
    csv += fmt::format("{},{},{},{},{},{},{},{}\n", u.name, u.frames, u.class_frames[0],
                       u.class_frames[1], u.class_frames[2], segments, u.sequence,
                       u.trainable ? "yes" : "no");
  }
  return csv;
}

std::string log_likelihood_table(const std::vector<double>& log_likelihood) {
  std::string csv = "iteration,mean_log_likelihood\n";
  for (std::size_t i = 0; i < log_likelihood.size(); ++i) {
    csv += fmt::format("{},{:.17g}\n", i, log_likelihood[i]);
  }
  return csv;
}

}  // namespace lasyn
