#include "synth/voice_export.hpp"

#include "core/error.hpp"
#include "synth/dynamic_features.hpp"

namespace lasyn {
namespace {

// ContextTree numbers leaves and internal nodes together; .htsvoice numbers internal nodes
// 0, 1, ... in the same order (so children still come after parents) and leaves 1, 2, ... as
// PDFs, in ContextTree::leaves() order, which is the order of the model set's pools.
HtsTree hts_tree(const ContextTree& tree, int state) {
  HtsTree out;
  out.state = state;
  out.patterns = {"*"};
  std::vector<std::size_t> rank(tree.nodes.size());
  std::size_t internal = 0, leaves = 0;
  for (std::size_t i = 0; i < tree.nodes.size(); ++i)
    rank[i] = tree.nodes[i].question < 0 ? ++leaves : internal++;
  const auto branch = [&](int child) {
    return HtsBranch{tree.nodes[child].question < 0, rank[child]};
  };
  for (const ClusterNode& node : tree.nodes) {
    if (node.question < 0) continue;
    out.nodes.push_back(
        {static_cast<std::size_t>(node.question), branch(node.no), branch(node.yes)});
  }
  out.single_leaf = 1;
  return out;
}

std::vector<float> to_floats(const Eigen::VectorXd& v) {
  std::vector<float> out(static_cast<std::size_t>(v.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i) out[i] = static_cast<float>(v(i));
  return out;
}

HtsPdf hts_pdf_of(const StreamPdf& pdf, bool msd) {
  return {to_floats(pdf.mean), to_floats(pdf.variance),
          msd ? static_cast<float>(pdf.weight) : 1.0f};
}

HtsModel single_pdf_model(const std::vector<HtsQuestion>& questions, HtsPdf pdf) {
  HtsTree tree;
  tree.patterns = {"*"};
  return {questions, {tree}, {{std::move(pdf)}}};
}

}  // namespace

std::vector<std::vector<double>> hts_window_coefficients(int count) {
  std::vector<std::vector<double>> out;
  for (int w = 0; w < count; ++w) out.push_back(hts_windows().at(w).coefficients);
  return out;
}

HtsVoice export_voice(const TrainedVoice& voice, const VoiceExportOptions& settings) {
  const ModelSet& set = voice.models;
  HtsVoice out;
  out.sampling_frequency = settings.sampling_frequency;
  out.frame_period = settings.frame_period;
  out.num_states = set.states;
  out.fullcontext_format = settings.fullcontext_format;
  out.fullcontext_version = settings.fullcontext_version;
  out.gv_off_context = settings.gv_off_context;
  out.comment = settings.comment;

  out.duration.questions = voice.questions;
  out.duration.trees = {hts_tree(voice.duration_tree, 2)};
  out.duration.pdfs.emplace_back();
  for (const DurationPdf& d : set.durations)
    out.duration.pdfs[0].push_back({to_floats(d.mean), to_floats(d.variance), 1.0f});

  for (std::size_t s = 0; s < set.layout.streams.size(); ++s) {
    const ObservationStream& stream = set.layout.streams[s];
    HtsStream hs;
    hs.name = stream.name;
    hs.vector_length = stream.static_size;
    hs.is_msd = stream.msd;
    hs.windows = hts_window_coefficients(set.layout.windows);
    if (s < settings.stream_options.size()) hs.option = settings.stream_options[s];
    hs.model.questions = voice.questions;
    for (int k = 0; k < set.states; ++k) {
      hs.model.trees.push_back(hts_tree(voice.trees[s][k], k + 2));
      hs.model.pdfs.emplace_back();
      for (const StreamPdf& pdf : set.pdfs[s][k])
        hs.model.pdfs.back().push_back(hts_pdf_of(pdf, stream.msd));
    }
    if (s < voice.gv.size()) {
      hs.use_gv = true;
      hs.gv = single_pdf_model({}, hts_pdf_of(voice.gv[s], false));
    }
    out.streams.push_back(std::move(hs));
  }
  return out;
}

}  // namespace lasyn
