#include "synth/hsmm_training.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <set>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "core/stopwatch.hpp"

namespace lasyn {
namespace {

void say(const TrainingOptions& options, const std::string& line) {
  if (options.progress) options.progress(line);
}

void validate(const TrainingData& data, int states) {
  validate_layout(data.layout, "training data");
  if (data.utterances.empty()) throw Error("training data: no utterances");
  if (data.units.size() != data.utterances.size() || data.contexts.size() != data.utterances.size())
    throw Error("training data: units or contexts missing for some utterances");
  for (std::size_t u = 0; u < data.utterances.size(); ++u) {
    const TrainingUtterance& utt = data.utterances[u];
    const std::size_t labels = utt.label_starts.size();
    if (labels == 0 || data.units[u].size() != labels || data.contexts[u].size() != labels)
      throw Error(fmt::format("{}: {} labels, {} units, {} contexts", utt.name, labels,
                              data.units[u].size(), data.contexts[u].size()));
    if (utt.frames.cols() != data.layout.width())
      throw Error(fmt::format("{}: {} values per frame, the layout has {}", utt.name,
                              utt.frames.cols(), data.layout.width()));
    if (!utt.frames.allFinite()) throw Error(utt.name + ": observations not finite");
    int previous = 0;
    for (int start : utt.label_starts) {
      if (start < previous || start > utt.frames.rows())
        throw Error(fmt::format("{}: label start frame {} out of order", utt.name, start));
      previous = start;
    }
  }
  if (states < 1) throw Error("training: no states");
}

int label_end(const TrainingUtterance& utt, std::size_t l) {
  return l + 1 < utt.label_starts.size() ? utt.label_starts[l + 1]
                                         : static_cast<int>(utt.frames.rows());
}

// Step 2, initialisation: one model per unit, pool index = the unit's rank.
ModelSet initialise_units(const TrainingData& data, const std::vector<std::string>& units,
                          const VarianceFloors& floors, const TrainingOptions& options,
                          std::vector<UnitTrainingResult>& reports) {
  std::map<std::string, std::vector<SegmentRef>> segments;
  for (std::size_t u = 0; u < data.utterances.size(); ++u) {
    const TrainingUtterance& utt = data.utterances[u];
    for (std::size_t l = 0; l < utt.label_starts.size(); ++l)
      segments[data.units[u][l]].push_back(
          {&utt.frames, utt.label_starts[l], label_end(utt, l) - utt.label_starts[l]});
  }
  // Units one after the other, each aligning its segments on all threads: a corpus has few
  // units of very different sizes.
  SegmentalKMeansOptions initialisation = options.initialisation;
  initialisation.threads = options.estep.threads;
  std::vector<UnitInitialisation> init(units.size());
  for (std::size_t i = 0; i < units.size(); ++i) {
    try {
      init[i] =
          initialise_unit(data.layout, options.states, segments[units[i]], floors, initialisation);
    } catch (const Error& e) {
      throw Error("unit " + units[i] + ": " + e.what());
    }
  }
  ModelSet set = ModelSet::empty(data.layout, options.states);
  for (std::size_t i = 0; i < units.size(); ++i) {
    for (std::size_t s = 0; s < set.pdfs.size(); ++s)
      for (int k = 0; k < options.states; ++k) set.pdfs[s][k].push_back(init[i].pdfs[s][k]);
    set.durations.push_back(init[i].duration);
    reports.push_back({units[i], init[i].segments, init[i].frames, init[i].log_likelihood});
    say(options,
        fmt::format(
            "  {}: {} segments, {} segmental k-means iterations, log-likelihood {:.4f} per frame",
            units[i], init[i].segments, init[i].log_likelihood.size(),
            init[i].log_likelihood.back()));
  }
  return set;
}

ModelRef uniform_ref(std::size_t streams, int states, int index) {
  return {std::vector<std::vector<int>>(streams, std::vector<int>(states, index)), index};
}

// EM iterations; the log holds the likelihood of the starting model and after each M-step.
ModelSetStatistics run_em(ModelSet& set, const TrainingData& data,
                          const std::vector<std::vector<ModelRef>>& refs, int iterations,
                          const VarianceFloors& floors, const TrainingOptions& options,
                          StageLog& log) {
  for (int i = 0;; ++i) {
    const Stopwatch clock;
    ModelSetStatistics stats = accumulate_statistics(set, data.utterances, refs, options.estep);
    log.seconds.push_back(clock.seconds());
    log.log_likelihood.push_back(stats.log_likelihood_per_frame());
    say(options, fmt::format("  {} iteration {}: log-likelihood {:.4f} per frame ({:.2f} s)",
                             log.name, i, log.log_likelihood.back(), log.seconds.back()));
    if (i == iterations) return stats;
    reestimate(set, stats, floors);
  }
}

ClusterItem cluster_item(const GaussianStatistics& g, bool msd) {
  ClusterItem item;
  item.occupancy = g.occupancy;
  item.sum.assign(g.sum.data(), g.sum.data() + g.sum.size());
  item.sum_squares.assign(g.sum_squares.data(), g.sum_squares.data() + g.sum_squares.size());
  if (msd) item.zero_dim_occupancy = {g.absent};
  return item;
}

ClusterItem duration_item(const std::vector<DurationStatistics>& states) {
  ClusterItem item;
  item.occupancy = states.front().count;
  for (const DurationStatistics& d : states) {
    item.sum.push_back(d.sum_d);
    item.sum_squares.push_back(d.sum_d2);
  }
  return item;
}

StreamPdf leaf_pdf(const ClusterNode& node, bool msd, double weight_floor) {
  StreamPdf pdf{Eigen::Map<const Eigen::VectorXd>(node.mean.data(), node.mean.size()),
                Eigen::Map<const Eigen::VectorXd>(node.variance.data(), node.variance.size()), 1};
  if (msd) pdf.weight = std::clamp(node.space_weights.front(), weight_floor, 1 - weight_floor);
  return pdf;
}

// The position of each tree node among the leaves (-1 for internal nodes).
std::vector<int> leaf_ranks(const ContextTree& tree) {
  std::vector<int> rank(tree.nodes.size(), -1);
  int next = 0;
  for (int leaf : tree.leaves()) rank[leaf] = next++;
  return rank;
}

std::vector<std::string> unit_names(const TrainingData& data) {
  std::set<std::string> names;
  for (const auto& u : data.units) names.insert(u.begin(), u.end());
  return {names.begin(), names.end()};
}

std::vector<std::string> context_names(const TrainingData& data) {
  std::set<std::string> names;
  for (const auto& c : data.contexts) names.insert(c.begin(), c.end());
  return {names.begin(), names.end()};
}

int rank_of(const std::vector<std::string>& sorted, const std::string& name) {
  return static_cast<int>(std::lower_bound(sorted.begin(), sorted.end(), name) - sorted.begin());
}

// Per utterance and label, the model: models[index(u, l)].
template <typename Index>
std::vector<std::vector<ModelRef>> refs_by_label(const TrainingData& data, Index index,
                                                 const std::vector<ModelRef>& models) {
  std::vector<std::vector<ModelRef>> refs(data.utterances.size());
  for (std::size_t u = 0; u < refs.size(); ++u)
    for (std::size_t l = 0; l < data.units[u].size(); ++l) refs[u].push_back(models[index(u, l)]);
  return refs;
}

// The same with untied models: model i uses entry i of every pool.
template <typename Index>
std::vector<std::vector<ModelRef>> refs_by_label(const TrainingData& data, Index index,
                                                 std::size_t streams, int states) {
  std::vector<std::vector<ModelRef>> refs(data.utterances.size());
  for (std::size_t u = 0; u < refs.size(); ++u)
    for (std::size_t l = 0; l < data.units[u].size(); ++l)
      refs[u].push_back(uniform_ref(streams, states, index(u, l)));
  return refs;
}

// HHEd CL: every full context starts as a copy of its unit's model.
ModelSet clone_units(const ModelSet& mono, const TrainingData& data,
                     const std::vector<std::vector<ModelRef>>& unit_refs,
                     const std::vector<std::vector<ModelRef>>& context_refs, std::size_t contexts) {
  std::vector<int> unit_of(contexts, 0);
  for (std::size_t u = 0; u < data.utterances.size(); ++u)
    for (std::size_t l = 0; l < unit_refs[u].size(); ++l)
      unit_of[context_refs[u][l].duration] = unit_refs[u][l].duration;
  ModelSet full = ModelSet::empty(mono.layout, mono.states);
  for (int unit : unit_of) {
    for (std::size_t s = 0; s < mono.pdfs.size(); ++s)
      for (int k = 0; k < mono.states; ++k) full.pdfs[s][k].push_back(mono.pdfs[s][k][unit]);
    full.durations.push_back(mono.durations[unit]);
  }
  return full;
}

// yes[q][c]: whether context c answers question q.
std::vector<std::vector<bool>> question_answers(const std::vector<HtsQuestion>& questions,
                                                const std::vector<std::string>& contexts) {
  std::vector<std::vector<bool>> yes(questions.size(), std::vector<bool>(contexts.size()));
  for (std::size_t q = 0; q < questions.size(); ++q)
    for (std::size_t c = 0; c < contexts.size(); ++c)
      yes[q][c] = hts_question_match(questions[q], contexts[c]);
  return yes;
}

std::vector<double> as_vector(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

void grow_state_trees(const ModelSetStatistics& stats, const std::vector<std::vector<bool>>& yes,
                      const VarianceFloors& floors, const TrainingOptions& options,
                      TrainedVoice& voice, ModelSet& tied) {
  const ObservationLayout& layout = tied.layout;
  voice.trees.assign(layout.streams.size(), std::vector<ContextTree>(options.states));
  for (std::size_t s = 0; s < layout.streams.size(); ++s) {
    const bool msd = layout.streams[s].msd;
    const ClusteringOptions clustering{options.mdl_factor, options.min_leaf_occupancy,
                                       as_vector(floors.streams[s]), options.estep.threads};
    for (int k = 0; k < options.states; ++k) {
      std::vector<ClusterItem> items;
      for (const GaussianStatistics& g : stats.pdfs[s][k]) items.push_back(cluster_item(g, msd));
      ContextTree& tree = voice.trees[s][k] = grow_context_tree(items, yes, clustering);
      for (int leaf : tree.leaves())
        tied.pdfs[s][k].push_back(leaf_pdf(tree.nodes[leaf], msd, floors.space_weight));
      say(options, fmt::format("  tree {} state {}: {} leaves", layout.streams[s].name, k + 2,
                               tree.leaves().size()));
    }
  }
}

void grow_duration_tree(const ModelSetStatistics& stats, const std::vector<std::vector<bool>>& yes,
                        const VarianceFloors& floors, const TrainingOptions& options,
                        TrainedVoice& voice, ModelSet& tied) {
  std::vector<ClusterItem> items;
  for (const auto& states : stats.durations) items.push_back(duration_item(states));
  const ClusteringOptions clustering{options.mdl_factor, options.min_duration_leaf_occupancy,
                                     std::vector<double>(options.states, floors.duration),
                                     options.estep.threads};
  voice.duration_tree = grow_context_tree(items, yes, clustering);
  for (int leaf : voice.duration_tree.leaves()) {
    const ClusterNode& node = voice.duration_tree.nodes[leaf];
    tied.durations.push_back(
        {Eigen::Map<const Eigen::VectorXd>(node.mean.data(), options.states),
         Eigen::Map<const Eigen::VectorXd>(node.variance.data(), options.states)});
  }
  say(options, fmt::format("  tree duration: {} leaves", tied.durations.size()));
}

// Each context's leaf (as a pool index) in every tree.
std::vector<ModelRef> context_leaves(const TrainedVoice& voice,
                                     const std::vector<std::vector<bool>>& yes,
                                     std::size_t contexts) {
  std::vector<std::vector<std::vector<int>>> ranks(voice.trees.size());
  for (std::size_t s = 0; s < voice.trees.size(); ++s)
    for (const ContextTree& tree : voice.trees[s]) ranks[s].push_back(leaf_ranks(tree));
  const std::vector<int> duration_ranks = leaf_ranks(voice.duration_tree);
  std::vector<ModelRef> refs(contexts);
  for (std::size_t c = 0; c < contexts; ++c) {
    std::vector<bool> answers(yes.size());
    for (std::size_t q = 0; q < yes.size(); ++q) answers[q] = yes[q][c];
    refs[c].pdf.resize(voice.trees.size());
    for (std::size_t s = 0; s < voice.trees.size(); ++s)
      for (std::size_t k = 0; k < voice.trees[s].size(); ++k)
        refs[c].pdf[s].push_back(ranks[s][k][find_leaf(voice.trees[s][k], answers)]);
    refs[c].duration = duration_ranks[find_leaf(voice.duration_tree, answers)];
  }
  return refs;
}

GaussianStatistics empty_statistics(int width) {
  return {0, 0, Eigen::VectorXd::Zero(width), Eigen::VectorXd::Zero(width)};
}

// The frames present in stream s, the first `width` of its values each, with occupancy 1.
void add_present_frames(GaussianStatistics& stats, const ObservationLayout& layout, std::size_t s,
                        const Eigen::MatrixXd& frames, int width) {
  for (Eigen::Index t = 0; t < frames.rows(); ++t)
    if (frame_present(layout, s, frames.row(t)))
      stats.add(frames.row(t).segment(layout.offset(s), width), 1, true);
}

// The ML variance of the sums (unfloored).
Eigen::VectorXd variance_of(const GaussianStatistics& g) {
  return g.sum_squares / g.occupancy - (g.sum / g.occupancy).cwiseAbs2();
}

}  // namespace

VarianceFloors variance_floors(const TrainingData& data, double fraction, int states) {
  VarianceFloors floors;
  for (std::size_t s = 0; s < data.layout.streams.size(); ++s) {
    const int width = data.layout.stream_width(s);
    GaussianStatistics stats = empty_statistics(width);
    for (const TrainingUtterance& utt : data.utterances)
      add_present_frames(stats, data.layout, s, utt.frames, width);
    if (stats.occupancy == 0)
      throw Error("training data: stream " + data.layout.streams[s].name + " is never present");
    floors.streams.push_back((fraction * variance_of(stats)).cwiseMax(1e-10));
  }
  // Durations: the same fraction of the variance of label length / states over all labels.
  double sum = 0, squares = 0, count = 0;
  for (const TrainingUtterance& utt : data.utterances) {
    for (std::size_t l = 0; l < utt.label_starts.size(); ++l) {
      const double d = double(label_end(utt, l) - utt.label_starts[l]) / states;
      sum += d;
      squares += d * d;
      count += 1;
    }
  }
  floors.duration = std::max(fraction * (squares / count - (sum / count) * (sum / count)), 0.01);
  return floors;
}

std::vector<StreamPdf> global_variance_statistics(const ObservationLayout& layout,
                                                  const std::vector<TrainingUtterance>& utterances,
                                                  const VarianceFloors& floors) {
  std::vector<StreamPdf> gv;
  for (std::size_t s = 0; s < layout.streams.size(); ++s) {
    const int size = layout.streams[s].static_size;
    std::vector<Eigen::VectorXd> variances;
    for (const TrainingUtterance& utt : utterances) {
      GaussianStatistics stats = empty_statistics(size);
      add_present_frames(stats, layout, s, utt.frames, size);
      if (stats.occupancy >= 2) variances.push_back(variance_of(stats));
    }
    if (variances.empty())
      throw Error("global variance: stream " + layout.streams[s].name +
                  " has no utterance with two frames");
    GaussianStatistics stats = empty_statistics(size);
    for (const Eigen::VectorXd& v : variances) stats.add(v.transpose(), 1, true);
    // The floor scales with the square of the static value's floor: both are squared units.
    const Eigen::VectorXd floor = floors.streams[s].head(size).cwiseAbs2().cwiseMax(1e-20);
    gv.push_back(gaussian_from_statistics(stats, floor, 0, false));
  }
  return gv;
}

std::vector<TrainingUtterance> without_units(const TrainingData& data,
                                             const std::set<std::string>& units) {
  std::vector<TrainingUtterance> out;
  for (std::size_t u = 0; u < data.utterances.size(); ++u) {
    const TrainingUtterance& utt = data.utterances[u];
    const std::vector<int>& starts = utt.label_starts;
    std::vector<Eigen::Index> rows;
    for (std::size_t l = 0; l < starts.size(); ++l) {
      if (units.count(data.units[u][l])) continue;
      const int end = l + 1 < starts.size() ? starts[l + 1] : int(utt.frames.rows());
      for (int t = starts[l]; t < end; ++t) rows.push_back(t);
    }
    out.push_back({utt.name, utt.frames(rows, Eigen::all), {}});
  }
  return out;
}

TrainedVoice train_voice(const TrainingData& data, const std::vector<HtsQuestion>& questions,
                         const TrainingOptions& options) {
  validate(data, options.states);
  TrainedVoice voice;
  voice.questions = questions;
  const VarianceFloors floors = variance_floors(data, options.variance_floor, options.states);

  // Step 2: monophones.
  const std::vector<std::string> units = unit_names(data);
  say(options, fmt::format("monophones: {} units", units.size()));
  ModelSet mono = initialise_units(data, units, floors, options, voice.units);
  const std::vector<std::vector<ModelRef>> unit_refs = refs_by_label(
      data, [&](std::size_t u, std::size_t l) { return rank_of(units, data.units[u][l]); },
      data.layout.streams.size(), options.states);
  voice.stages.push_back({"monophone", {}, {}});
  run_em(mono, data, unit_refs, options.monophone_iterations, floors, options, voice.stages.back());

  // Step 3: full contexts cloned from their units, one E-step for their statistics.
  const std::vector<std::string> contexts = context_names(data);
  voice.contexts = static_cast<int>(contexts.size());
  say(options, fmt::format("full contexts: {} distinct", contexts.size()));
  const std::vector<std::vector<ModelRef>> context_refs = refs_by_label(
      data, [&](std::size_t u, std::size_t l) { return rank_of(contexts, data.contexts[u][l]); },
      data.layout.streams.size(), options.states);
  const ModelSet full = clone_units(mono, data, unit_refs, context_refs, contexts.size());
  const ModelSetStatistics stats =
      accumulate_statistics(full, data.utterances, context_refs, options.estep);

  // Step 4: trees, and the tied model set of their leaves.
  const std::vector<std::vector<bool>> yes = question_answers(questions, contexts);
  ModelSet tied = ModelSet::empty(data.layout, options.states);
  grow_state_trees(stats, yes, floors, options, voice, tied);
  grow_duration_tree(stats, yes, floors, options, voice, tied);

  // Step 5: the tied models, re-estimated.
  const std::vector<ModelRef> leaves = context_leaves(voice, yes, contexts.size());
  const std::vector<std::vector<ModelRef>> tied_refs = refs_by_label(
      data, [&](std::size_t u, std::size_t l) { return rank_of(contexts, data.contexts[u][l]); },
      leaves);
  voice.stages.push_back({"clustered", {}, {}});
  voice.failed = run_em(tied, data, tied_refs, options.clustered_iterations, floors, options,
                        voice.stages.back())
                     .failed;
  voice.models = std::move(tied);

  // Step 6.
  voice.gv = options.gv_excluded_units.empty()
                 ? global_variance_statistics(data.layout, data.utterances, floors)
                 : global_variance_statistics(
                       data.layout, without_units(data, options.gv_excluded_units), floors);
  return voice;
}

}  // namespace lasyn
