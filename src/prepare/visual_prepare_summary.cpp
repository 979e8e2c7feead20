// The text and JSON forms of VisualPrepareResult.
#include <fmt/format.h>

#include <algorithm>

#include "core/distribution.hpp"
#include "prepare/visual_prepare.hpp"

namespace lasyn {
namespace {

std::array<std::size_t, 3> class_frames(const VisualPrepareResult& r) {
  std::array<std::size_t, 3> total{};
  for (const UtteranceTranscription& u : r.utterances) {
    for (int c = 0; c < 3; ++c) total[c] += u.class_frames[c];
  }
  return total;
}

std::size_t untrainable(const VisualPrepareResult& r) {
  return std::count_if(r.utterances.begin(), r.utterances.end(),
                       [](const UtteranceTranscription& u) { return !u.trainable; });
}

double percent(std::size_t part, std::size_t whole) {
  return whole == 0 ? 0.0 : 100.0 * static_cast<double>(part) / static_cast<double>(whole);
}

std::string truth_summary(const VisualLabelScore& s) {
  std::string out = fmt::format("  against truth/visual: {:.1f}% of {} frames agree\n",
                                100 * s.agreement(), s.frames());
  out += "    confusion (frames)   found N     found B     found L\n";
  for (int t = 0; t < 3; ++t) {
    out += fmt::format("    truth {}         {:>11} {:>11} {:>11}\n", kVisualClassNames[t],
                       s.confusion[t][0], s.confusion[t][1], s.confusion[t][2]);
  }
  const Distribution d = summarize(s.boundary_offsets);
  out += fmt::format(
      "    boundaries: {} true, {} found; {:.1f}% within 100 ms, {:.1f}% within 50 ms; "
      "offset median {:.0f} ms, p95 {:.0f} ms, max {:.0f} ms\n",
      s.reference_boundaries, s.found_boundaries, 100 * s.boundaries_within(0.1),
      100 * s.boundaries_within(0.05), 1000 * d.median, 1000 * d.p95, 1000 * d.max);
  return out;
}

VisualTruthSummary truth_summary_of(const VisualLabelScore& s) {
  VisualTruthSummary t;
  t.frames = s.frames();
  t.agreement = s.agreement();
  t.confusion = s.confusion;
  t.reference_boundaries = s.reference_boundaries;
  t.found_boundaries = s.found_boundaries;
  t.unmatched_boundaries = s.unmatched_boundaries;
  t.boundaries_within_100ms = s.boundaries_within(0.1);
  t.boundaries_within_50ms = s.boundaries_within(0.05);
  t.boundary_offset_seconds = summarize(s.boundary_offsets);
  return t;
}

}  // namespace

std::string format_visual_prepare_summary(const VisualPrepareResult& r) {
  const double rate = r.frames / std::max(1.0, r.seconds_reading);
  std::string out =
      fmt::format("visual preparation of {} -> {}\n", r.corpus_dir.string(), r.visual_dir.string());
  out += fmt::format("  frames: {} in {} utterances\n", r.frames, r.utterances.size());
  out += fmt::format(
      "  PCA: {} components keep {:.2f}% of the variance, reconstruction RMSE {:.4f} cm "
      "(k = 1..{} in pca.csv, pca_contribution.svg, pca_rmse.svg)\n",
      r.components, 100 * r.variance_kept, r.rmse[r.components - 1], r.rmse.size());
  out += fmt::format(
      "  GMM: 3 full-covariance components, best of {} restarts (restart {}), then {} EM "
      "iterations on all frames{}: mean log-likelihood {:.4f} per frame\n",
      r.restart_log_likelihoods.size(), r.gmm_restart + 1, r.gmm_log_likelihood.size() - 1,
      r.gmm_converged ? "" : " (not converged)", r.gmm_log_likelihood.back());
  for (int c = 0; c < 3; ++c) {
    out += fmt::format(
        "    {}: component {}, spread {:.3f} cm^2, {:.3f} cm from the neutral face\n",
        kVisualClassNames[c], r.classes.component[c], r.classes.spread[c], r.classes.magnitude[c]);
  }
  const std::array<std::size_t, 3> frames = class_frames(r);
  out += fmt::format("  frames by class: N {:.1f}%, B {:.1f}%, L {:.1f}%\n",
                     percent(frames[0], r.frames), percent(frames[1], r.frames),
                     percent(frames[2], r.frames));
  out += fmt::format(
      "  transcriptions: {} written (segments of at least {} frames); {} with fewer than three "
      "classes are left out of training (utterances.csv)\n",
      r.utterances.size(), r.min_segment_frames, untrainable(r));
  if (r.truth) out += truth_summary(*r.truth);
  out += fmt::format(
      "  time: reading {:.2f} s ({:.0f} frames/s), PCA {:.2f} s, GMM {:.2f} s, writing {:.2f} s\n",
      r.seconds_reading, rate, r.seconds_pca, r.seconds_gmm, r.seconds_writing);
  return out;
}

VisualPrepareSummary summarize_visual_prepare(const VisualPrepareResult& r) {
  VisualPrepareSummary s;
  s.corpus = r.corpus_dir.string();
  s.frames = r.frames;
  s.utterances = r.utterances.size();
  s.components = r.components;
  s.variance_kept = r.variance_kept;
  s.cumulative_contribution = {r.cumulative_contribution.begin(), r.cumulative_contribution.end()};
  s.rmse_cm = {r.rmse.begin(), r.rmse.end()};
  s.gmm_restart = r.gmm_restart;
  s.gmm_converged = r.gmm_converged;
  s.gmm_iterations = r.gmm_log_likelihood.size() - 1;
  s.gmm_mean_log_likelihood = r.gmm_log_likelihood.back();
  s.restart_log_likelihoods = r.restart_log_likelihoods;
  const std::array<std::size_t, 3> frames = class_frames(r);
  for (int c = 0; c < 3; ++c)
    s.classes[c] = {r.classes.component[c], r.classes.spread[c], r.classes.magnitude[c], frames[c]};
  s.min_segment_frames = r.min_segment_frames;
  for (const UtteranceTranscription& u : r.utterances)
    if (!u.trainable) s.left_out_of_training.push_back(u.name);
  s.warnings = r.warnings;
  if (r.truth) s.truth = truth_summary_of(*r.truth);
  return s;
}

}  // namespace lasyn
