#include "synthesis/visual_synthesis.hpp"

#include <algorithm>
#include <cstdio>
#include <map>

#include "core/error.hpp"
#include "core/files.hpp"
#include "core/parallel.hpp"
#include "core/progress.hpp"
#include "core/stopwatch.hpp"
#include "face/face_bvh.hpp"
#include "face/face_corpus.hpp"
#include "formats/corpus_manifest.hpp"
#include "formats/htsvoice.hpp"
#include "formats/visual_model.hpp"
#include "synth/voice_generation.hpp"
#include "synthesis/synthesis_selection.hpp"
#include "synthesis/visual_motion_synthesis.hpp"
#include "train/voice_data.hpp"

namespace lasyn {

namespace fs = std::filesystem;

namespace {

FaceMotion generate_motion(const HtsVoice& voice, const VisualModel& model, const VoiceData& data,
                           std::size_t u, bool use_gv) {
  const std::string file = data.files.label(data.names[u]).string();
  GenerationOptions options;
  options.use_gv = use_gv;
  const GeneratedParameters p =
      generate_from_voice(voice, full_context_labels(data.mono[u], data.context, file), options);
  Eigen::MatrixXd statics(p.streams[0].rows(), p.streams[0].cols() + p.streams[1].cols());
  statics << p.streams[0], p.streams[1];
  return motion_from_visual_features(model, statics);
}

struct Originals {
  CorpusManifest manifest;
  std::map<std::string, std::string> bvh;  // utterance -> path
  FaceMotion read(const fs::path& corpus, const std::string& name) const {
    const auto it = bvh.find(name);
    if (it == bvh.end())
      throw Error(corpus.string() + ": corpus.json has no utterance '" + name + "'");
    return read_corpus_motion(corpus / it->second, manifest);
  }
};

ClassMeans training_class_means(const VisualModel& model, const VoiceData& data,
                                const std::map<std::string, std::string>& split,
                                const fs::path& corpus, const Originals& originals,
                                unsigned threads) {
  std::vector<std::size_t> train;
  for (std::size_t u = 0; u < data.names.size(); ++u) {
    if (utterance_set(split, data.names[u]) == "train") train.push_back(u);
  }
  std::vector<FaceMotion> motions(train.size());
  std::vector<std::vector<Label>> labels;
  parallel_for(
      train.size(),
      [&](std::size_t i) { motions[i] = originals.read(corpus, data.names[train[i]]); }, threads);
  for (std::size_t u : train) labels.push_back(data.mono[u]);
  return class_means(model, motions, labels);
}

void score(UtteranceSynthesis& s, const FaceMotion& synthesized, const FaceMotion& original,
           const VisualModel& model, const ClassMeans& means, const std::vector<Label>& labels) {
  s.synthesized = motion_error_sums(synthesized, original);
  s.neutral = motion_error_sums(neutral_baseline(model, means, original.frames()), original);
  s.class_mean =
      motion_error_sums(class_mean_baseline(model, means, labels, original.frames()), original);
  s.original_jump_cm = largest_marker_jump(original);
}

std::vector<SetScores> pool_scores(const std::vector<UtteranceSynthesis>& utterances) {
  std::vector<SetScores> sets = {{"held-out", 0, {}, {}, {}, 0}, {"train", 0, {}, {}, {}, 0}};
  for (const UtteranceSynthesis& u : utterances) {
    if (!u.synthesized) continue;
    for (SetScores& s : sets) {
      if (s.set != u.set) continue;
      ++s.utterances;
      s.synthesized.add(*u.synthesized);
      s.neutral.add(*u.neutral);
      s.class_mean.add(*u.class_mean);
      s.original_jump_cm = std::max(s.original_jump_cm, u.original_jump_cm);
    }
  }
  std::erase_if(sets, [](const SetScores& s) { return s.utterances == 0; });
  return sets;
}

}  // namespace

VisualSynthesisResult synthesize_visual(const WorkLayout& layout,
                                        const VisualSynthesisOptions& options) {
  const Stopwatch clock;
  const VoiceData data = read_voice_data(layout, "visual");
  const VisualModel model = read_visual_model(data.files.model());
  const HtsVoice voice = read_htsvoice(data.files.voice().htsvoice());
  const std::map<std::string, std::string> split = voice_split(data.files.voice());
  const std::vector<std::size_t> which = chosen_utterances(data, options.utterances);
  const fs::path& out = layout.synth_visual;
  const fs::path& corpus = layout.corpus;
  const bool scoring = !corpus.empty();

  Originals originals;
  ClassMeans means;
  if (scoring) {
    originals.manifest = read_corpus_manifest(corpus);
    for (const CorpusUtterance& u : originals.manifest.utterances) originals.bvh[u.name] = u.bvh;
    means = training_class_means(model, data, split, corpus, originals, options.threads);
  }

  VisualSynthesisResult r;
  r.out_dir = out;
  r.utterances.resize(which.size());
  std::vector<double> seconds(which.size());
  Progress progress("synthesizing", which.size());
  fs::create_directories(out);
  parallel_for(
      which.size(),
      [&](std::size_t i) {
        const std::size_t u = which[i];
        UtteranceSynthesis& s = r.utterances[i];
        s.name = data.names[u];
        s.set = utterance_set(split, s.name);
        const Stopwatch generation;
        const FaceMotion motion =
            as_exported(generate_motion(voice, model, data, u, options.use_gv));
        seconds[i] = generation.seconds();
        s.frames = motion.frames();
        write_face_motion(out / (s.name + ".bvh"), motion);
        if (scoring) score(s, motion, originals.read(corpus, s.name), model, means, data.mono[u]);
        progress.advance();
      },
      options.threads);
  for (std::size_t i = 0; i < which.size(); ++i) {
    r.frames += r.utterances[i].frames;
    r.seconds_generating += seconds[i];
  }
  r.scores = pool_scores(r.utterances);
  r.markers = model.markers;
  if (scoring) {
    write_file(out / "scores.csv", visual_synthesis_scores_csv(r));
    write_file(out / "marker_scores.csv", visual_synthesis_marker_scores_csv(r));
  }
  r.seconds_total = clock.seconds();
  return r;
}

}  // namespace lasyn
