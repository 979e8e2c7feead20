// The summary `lasyn train` prints, and what its summary.json holds.

#include <cstdio>

#include "train/voice_training.hpp"

namespace lasyn {
namespace {

std::string format(const char* pattern, double a, double b = 0, double c = 0) {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, pattern, a, b, c);
  return buffer;
}

double mean_seconds(const StageLog& stage) {
  double sum = 0;
  for (double s : stage.seconds) sum += s;
  return stage.seconds.empty() ? 0 : sum / double(stage.seconds.size());
}

std::size_t leaves(const std::vector<ContextTree>& trees) {
  std::size_t n = 0;
  for (const ContextTree& t : trees) n += t.leaves().size();
  return n;
}

}  // namespace

std::string format_voice_training_summary(const VoiceTrainingResult& r) {
  const TrainedVoice& v = r.voice;
  std::string out = "voice training -> " + r.voice_dir.string() + "\n";
  out += "  utterances: " + std::to_string(r.training.size()) + " train (" +
         std::to_string(r.training_frames) + " frames), " + std::to_string(r.held_out.size()) +
         " held out, " + std::to_string(r.untrainable.size()) + " untrainable (split.csv)\n";
  out += "  units: " + std::to_string(v.units.size()) +
         ", full contexts: " + std::to_string(v.contexts) +
         ", questions: " + std::to_string(r.questions) +
         (r.default_questions ? " (default set, questions.hed)" : " (given)") + "\n";
  for (const UnitTrainingResult& u : v.units)
    out += "    " + u.unit + ": " + std::to_string(u.segments) + " segments, segmental k-means " +
           format("%.4f -> %.4f per frame in %.0f iterations\n", u.log_likelihood.front(),
                  u.log_likelihood.back(), double(u.log_likelihood.size()));
  for (const StageLog& s : v.stages)
    out += "  " + s.name + ": log-likelihood per frame " +
           format("%.4f -> %.4f over %.0f EM iterations", s.log_likelihood.front(),
                  s.log_likelihood.back(), double(s.log_likelihood.size() - 1)) +
           format(" (%.2f s per iteration)\n", mean_seconds(s));
  out += "  trees:";
  for (std::size_t s = 0; s < v.trees.size(); ++s)
    out += " " + v.models.layout.streams[s].name + " " + std::to_string(leaves(v.trees[s])) +
           " leaves over " + std::to_string(v.trees[s].size()) + " states,";
  out += " duration " + std::to_string(v.duration_tree.leaves().size()) + " leaves\n";
  if (!v.failed.empty()) {
    out += "  left out of embedded training: " + std::to_string(v.failed.size()) + "\n";
    for (const std::string& f : v.failed) out += "    " + f + "\n";
  }
  if (r.eigenresidual) {
    const EigenresidualFit& e = *r.eigenresidual;
    out += format("  DSM eigenresidual: %.0f pitch-synchronous frames of %.0f glottal closures, ",
                  double(e.frames), double(e.gcis)) +
           format("first component %.1f%% of their energy (eigenresidual.txt)\n",
                  100 * e.explained_variance);
  }
  out += format("  time: loading %.2f s, training %.2f s", r.seconds_loading, r.seconds_training);
  out += r.eigenresidual ? format(", eigenresidual %.2f s\n", r.seconds_eigenresidual) : "\n";
  return out;
}

VoiceTrainingSummary summarize_voice_training(const VoiceTrainingResult& r) {
  const TrainedVoice& v = r.voice;
  VoiceTrainingSummary s;
  s.training = r.training;
  s.held_out = r.held_out;
  s.untrainable = r.untrainable;
  s.failed = v.failed;
  s.training_frames = r.training_frames;
  if (r.eigenresidual)
    s.eigenresidual = {r.eigenresidual->frames, r.eigenresidual->gcis,
                       r.eigenresidual->explained_variance};
  s.questions = r.questions;
  s.default_questions = r.default_questions;
  s.full_contexts = v.contexts;
  for (const UnitTrainingResult& u : v.units)
    s.units.push_back({u.unit, u.segments, u.frames, u.log_likelihood});
  for (const StageLog& stage : v.stages) s.stages.push_back({stage.name, stage.log_likelihood});
  for (std::size_t stream = 0; stream < v.trees.size(); ++stream) {
    std::vector<std::size_t>& per_state = s.tree_leaves[v.models.layout.streams[stream].name];
    for (const ContextTree& t : v.trees[stream]) per_state.push_back(t.leaves().size());
  }
  s.duration_tree_leaves = v.duration_tree.leaves().size();
  return s;
}

}  // namespace lasyn
