// The summary `lasyn train` prints, and what its summary.json holds.

#include <fmt/format.h>

#include "train/voice_training.hpp"

namespace lasyn {
namespace {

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
  std::string out = fmt::format("voice training -> {}\n", r.voice_dir.string());
  out +=
      fmt::format("  utterances: {} train ({} frames), {} held out, {} untrainable (split.csv)\n",
                  r.training.size(), r.training_frames, r.held_out.size(), r.untrainable.size());
  out +=
      fmt::format("  units: {}, full contexts: {}, questions: {}{}\n", v.units.size(), v.contexts,
                  r.questions, r.default_questions ? " (default set, questions.hed)" : " (given)");
  for (const UnitTrainingResult& u : v.units)
    out += fmt::format(
        "    {}: {} segments, segmental k-means {:.4f} -> {:.4f} per frame in {:.0f} iterations\n",
        u.unit, u.segments, u.log_likelihood.front(), u.log_likelihood.back(),
        double(u.log_likelihood.size()));
  for (const StageLog& s : v.stages)
    out += fmt::format(
        "  {}: log-likelihood per frame {:.4f} -> {:.4f} over {:.0f} EM iterations ({:.2f} s per "
        "iteration)\n",
        s.name, s.log_likelihood.front(), s.log_likelihood.back(),
        double(s.log_likelihood.size() - 1), mean_seconds(s));
  out += "  trees:";
  for (std::size_t s = 0; s < v.trees.size(); ++s)
    out += fmt::format(" {} {} leaves over {} states,", v.models.layout.streams[s].name,
                       leaves(v.trees[s]), v.trees[s].size());
  out += fmt::format(" duration {} leaves\n", v.duration_tree.leaves().size());
  if (!v.failed.empty()) {
    out += fmt::format("  left out of embedded training: {}\n", v.failed.size());
    for (const std::string& f : v.failed) out += "    " + f + "\n";
  }
  if (r.eigenresidual) {
    const EigenresidualFit& e = *r.eigenresidual;
    out += fmt::format(
        "  DSM eigenresidual: {:.0f} pitch-synchronous frames of {:.0f} glottal closures, first "
        "component {:.1f}% of their energy (eigenresidual.txt)\n",
        double(e.frames), double(e.gcis), 100 * e.explained_variance);
  }
  out += fmt::format("  time: loading {:.2f} s, training {:.2f} s", r.seconds_loading,
                     r.seconds_training);
  out +=
      r.eigenresidual ? fmt::format(", eigenresidual {:.2f} s\n", r.seconds_eigenresidual) : "\n";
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
