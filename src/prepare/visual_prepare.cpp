#include "prepare/visual_prepare.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "core/error.hpp"
#include "core/files.hpp"
#include "core/parallel.hpp"
#include "core/stopwatch.hpp"
#include "core/svg_plot.hpp"
#include "face/face_corpus.hpp"
#include "face/head_pose_features.hpp"
#include "formats/htk_label.hpp"
#include "formats/htk_parameters.hpp"
#include "formats/npy.hpp"
#include "formats/visual_model.hpp"
#include "prepare/visual_plots.hpp"
#include "prepare/visual_tables.hpp"
#include "synth/dynamic_features.hpp"
#include "synth/gmm.hpp"
#include "synth/pca.hpp"

namespace lasyn {
namespace fs = std::filesystem;
namespace {

// Every frame of the corpus, utterance after utterance.
struct StackedFrames {
  Eigen::MatrixXd markers;           // frames x 3 markers, head frame
  Eigen::MatrixXd head;              // frames x 6, head_pose_features
  Eigen::Matrix3d head_reference;    // the mean head orientation
  std::vector<std::size_t> offsets;  // first row of each utterance, then the row count

  Eigen::Index rows(std::size_t u) const {
    return static_cast<Eigen::Index>(offsets[u + 1] - offsets[u]);
  }
  Eigen::Index first(std::size_t u) const { return static_cast<Eigen::Index>(offsets[u]); }
};

// Filled utterance by utterance in parallel: most of the cost is the first touch of the
// stacked matrix's pages, which two threads share.
StackedFrames stack_frames(const FaceCorpus& corpus, unsigned threads) {
  StackedFrames s;
  s.offsets.push_back(0);
  Eigen::Matrix3d rotation_sum = Eigen::Matrix3d::Zero();
  for (const UtteranceMotion& u : corpus.utterances) {
    s.offsets.push_back(s.offsets.back() + u.motion.frames());
    for (const HeadPose& pose : u.motion.head) rotation_sum += pose.rotation();
  }
  s.head_reference = nearest_rotation(rotation_sum);
  const auto n = static_cast<Eigen::Index>(s.offsets.back());
  s.markers.resize(n, corpus.layout.coordinates());
  s.head.resize(n, kHeadPoseFeatures);
  parallel_for(
      corpus.utterances.size(),
      [&](std::size_t u) {
        const FaceMotion& motion = corpus.utterances[u].motion;
        s.markers.middleRows(s.first(u), s.rows(u)) = motion.markers;
        for (Eigen::Index i = 0; i < s.rows(u); ++i) {
          s.head.row(s.first(u) + i) =
              head_pose_features(motion.head[i], s.head_reference).transpose();
        }
      },
      threads);
  return s;
}

int choose_components(const Pca& pca, const VisualPrepareOptions& options) {
  if (options.variance_target) {
    if (!(*options.variance_target > 0 && *options.variance_target <= 1)) {
      throw Error(fmt::format("variance target {:g} is not in (0, 1]", *options.variance_target));
    }
    return pca.components_for_variance(*options.variance_target);
  }
  if (options.components < 1 || options.components > pca.dimensions()) {
    throw Error(fmt::format("cannot keep {} PCA components of {} dimensions", options.components,
                            pca.dimensions()));
  }
  return options.components;
}

// HTS's layout: stream by stream, each with its statics, deltas and delta-deltas.
HtkParameters observation(const Eigen::MatrixXd& scores, const Eigen::MatrixXd& head,
                          double frame_rate) {
  const Eigen::MatrixXd face = append_dynamic_features(scores);
  const Eigen::MatrixXd pose = append_dynamic_features(head);
  HtkParameters p;
  p.sample_period = static_cast<std::int32_t>(to_htk_units(1 / frame_rate));
  p.dimension = static_cast<int>(face.cols() + pose.cols());
  p.data.reserve(static_cast<std::size_t>(face.rows()) * p.dimension);
  for (Eigen::Index t = 0; t < face.rows(); ++t) {
    for (Eigen::Index j = 0; j < face.cols(); ++j) p.data.push_back(static_cast<float>(face(t, j)));
    for (Eigen::Index j = 0; j < pose.cols(); ++j) p.data.push_back(static_cast<float>(pose(t, j)));
  }
  return p;
}

struct UtteranceOutput {
  UtteranceTranscription transcription;
  std::vector<int> classes;  // per frame, after short segments are absorbed
  std::vector<Label> labels;
};

UtteranceOutput transcribe(const std::string& name, const Eigen::MatrixXd& class_posteriors,
                           int min_frames, double frame_rate) {
  std::vector<int> raw(class_posteriors.rows());
  for (Eigen::Index t = 0; t < class_posteriors.rows(); ++t) {
    class_posteriors.row(t).maxCoeff(&raw[t]);
  }
  const std::vector<ClassSegment> segments = class_segments(raw, class_posteriors, min_frames);
  UtteranceOutput out;
  out.transcription.name = name;
  out.transcription.frames = raw.size();
  out.classes.resize(raw.size());
  std::set<int> present;
  for (const ClassSegment& s : segments) {
    std::fill(out.classes.begin() + s.begin, out.classes.begin() + s.end, s.visual_class);
    out.transcription.class_frames[s.visual_class] += s.frames();
    if (!out.transcription.sequence.empty()) out.transcription.sequence += ' ';
    out.transcription.sequence += kVisualClassNames[s.visual_class];
    present.insert(s.visual_class);
  }
  out.transcription.trainable = present.size() == 3;
  out.labels = segment_labels(segments, frame_rate);
  return out;
}

VisualModel make_model(const FaceCorpus& corpus, const Pca& pca, int k, const StackedFrames& frames,
                       const GaussianMixture& gmm, const VisualClasses& classes,
                       double min_segment_seconds) {
  VisualModel m;
  m.frame_rate = corpus.manifest.motion_rate;
  m.units = corpus.manifest.units;
  m.markers = corpus.layout.names;
  m.neutral = classes.neutral;
  m.pca_mean = pca.mean() - classes.neutral;
  m.pca_basis = pca.basis().leftCols(k);
  m.pca_eigenvalues = pca.eigenvalues();
  m.head_reference = frames.head_reference;
  m.gmm_weights = gmm.weights;
  m.gmm_means = gmm.means;
  m.gmm_covariances = gmm.covariances;
  m.gmm_classes.resize(3);
  for (int c = 0; c < 3; ++c) m.gmm_classes[classes.component[c]] = kVisualClassNames[c];
  m.min_segment_seconds = min_segment_seconds;
  return m;
}

std::optional<VisualLabelScore> score_against_truth(const WorkLayout& layout,
                                                    const FaceCorpus& corpus,
                                                    const std::vector<UtteranceOutput>& outputs) {
  const fs::path truth = layout.corpus_truth() / "visual";
  if (!fs::is_directory(truth)) return std::nullopt;
  VisualLabelScore score;
  for (const UtteranceOutput& out : outputs) {
    const fs::path path = truth / (out.transcription.name + ".lab");
    if (!fs::exists(path)) continue;
    const std::vector<int> reference =
        frame_classes(read_labels(path), static_cast<int>(out.classes.size()),
                      corpus.manifest.motion_rate, path.string());
    score.add(reference, out.classes, corpus.manifest.motion_rate);
  }
  return score;
}

void write_dump(const fs::path& dir, const FaceCorpus& corpus, const StackedFrames& frames,
                const Eigen::MatrixXd& scores, const VisualClasses& classes,
                const std::vector<UtteranceOutput>& outputs) {
  fs::create_directories(dir);
  write_npy(dir / "deformations.npy", frames.markers.rowwise() - classes.neutral.transpose());
  write_npy(dir / "features.npy", scores);
  std::string csv = "row,utterance,frame,class\n";
  for (std::size_t u = 0; u < outputs.size(); ++u) {
    for (std::size_t t = 0; t < outputs[u].classes.size(); ++t) {
      csv += fmt::format("{},{},{},{}\n", frames.offsets[u] + t, corpus.utterances[u].name, t,
                         kVisualClassNames[outputs[u].classes[t]]);
    }
  }
  write_file(dir / "frames.csv", csv);
}

// The transcription and observation file of every utterance, written in parallel.
std::vector<UtteranceOutput> write_utterances(const ModalityFiles& staging,
                                              const FaceCorpus& corpus, const StackedFrames& frames,
                                              const Eigen::MatrixXd& scores,
                                              const Eigen::MatrixXd& posteriors, int min_frames,
                                              unsigned threads) {
  const double rate = corpus.manifest.motion_rate;
  fs::create_directories(staging.observations());
  fs::create_directories(staging.labels());
  std::vector<UtteranceOutput> outputs(corpus.utterances.size());
  parallel_for(
      corpus.utterances.size(),
      [&](std::size_t u) {
        const std::string& name = corpus.utterances[u].name;
        const Eigen::Index first = frames.first(u), rows = frames.rows(u);
        outputs[u] = transcribe(name, posteriors.middleRows(first, rows), min_frames, rate);
        write_labels(staging.label(name), outputs[u].labels);
        write_htk_parameters(
            staging.observation(name),
            observation(scores.middleRows(first, rows), frames.head.middleRows(first, rows), rate));
      },
      threads);
  return outputs;
}

void write_plots(const fs::path& staging, const VisualPrepareResult& r,
                 const Eigen::MatrixXd& scores, const std::vector<UtteranceOutput>& outputs) {
  write_file(staging / "pca_contribution.svg", format_svg_plot(pca_contribution_plot(r)));
  write_file(staging / "pca_rmse.svg", format_svg_plot(pca_rmse_plot(r)));
  std::vector<int> classes;
  for (const UtteranceOutput& out : outputs) {
    classes.insert(classes.end(), out.classes.begin(), out.classes.end());
  }
  write_file(staging / "clusters.svg", format_svg_plot(cluster_plot(scores, classes)));
}

// Writes everything of WORK/visual into `staging`, and completes `r` with the transcriptions.
void write_visual_dir(const WorkLayout& layout, const ModalityFiles& staging,
                      const FaceCorpus& corpus, const StackedFrames& frames, const Pca& pca,
                      const Eigen::MatrixXd& scores, const GaussianMixture& gmm,
                      const Eigen::MatrixXd& posteriors, const VisualPrepareOptions& options,
                      VisualPrepareResult& r) {
  r.min_segment_frames = std::max(
      1, static_cast<int>(std::lround(options.min_segment_seconds * corpus.manifest.motion_rate)));
  fs::remove_all(staging.dir);
  const std::vector<UtteranceOutput> outputs = write_utterances(
      staging, corpus, frames, scores, posteriors, r.min_segment_frames, options.threads);
  for (const UtteranceOutput& out : outputs) r.utterances.push_back(out.transcription);
  r.truth = score_against_truth(layout, corpus, outputs);
  write_visual_model(staging.model(), make_model(corpus, pca, r.components, frames, gmm, r.classes,
                                                 options.min_segment_seconds));
  write_file(staging.dir / "pca.csv", pca_table(r));
  write_file(staging.dir / "utterances.csv", utterance_table(r.utterances));
  write_file(staging.dir / "gmm_log_likelihood.csv", log_likelihood_table(r.gmm_log_likelihood));
  write_plots(staging.dir, r, scores, outputs);
  if (options.dump_dir) write_dump(*options.dump_dir, corpus, frames, scores, r.classes, outputs);
  write_visual_summary(staging.summary(), summarize_visual_prepare(r));
}

}  // namespace

VisualPrepareResult prepare_visual(const WorkLayout& layout, const VisualPrepareOptions& options) {
  VisualPrepareResult r;
  r.corpus_dir = layout.corpus;
  r.visual_dir = layout.visual().dir;

  Stopwatch clock;
  const FaceCorpus corpus = read_face_corpus(layout.corpus, options.threads);
  r.warnings = corpus.warnings;
  const StackedFrames frames = stack_frames(corpus, options.threads);
  r.frames = frames.offsets.back();
  r.seconds_reading = clock.seconds();

  // PCA does not depend on the neutral face (it centres the data), so it can run on the
  // head-frame markers before the clustering has found the neutral face.
  clock.restart();
  const Pca pca = Pca::fit(frames.markers, options.threads);
  r.components = choose_components(pca, options);
  r.eigenvalues = pca.eigenvalues();
  const Eigen::VectorXd cumulative = pca.cumulative_contribution();
  r.variance_kept = cumulative[r.components - 1];
  const int reported = std::min(std::max(kReportedComponents, r.components), pca.dimensions());
  r.cumulative_contribution = cumulative.head(reported);
  r.rmse = reconstruction_rmse(pca, frames.markers, reported, options.threads);
  const Eigen::MatrixXd scores = pca.project(frames.markers, r.components);
  r.seconds_pca = clock.seconds();

  clock.restart();
  GmmOptions gmm_options;
  gmm_options.restarts = options.gmm_restarts;
  gmm_options.seed = options.seed;
  gmm_options.threads = options.threads;
  const GmmFit fit = fit_gmm(scores, gmm_options);
  r.gmm_log_likelihood = fit.log_likelihood;
  r.restart_log_likelihoods = fit.restart_log_likelihoods;
  r.gmm_restart = fit.restart;
  r.gmm_converged = fit.converged;
  const Eigen::MatrixXd component_posteriors = fit.model.posteriors(scores);
  r.classes = name_visual_classes(fit.model, component_posteriors, frames.markers);
  const Eigen::MatrixXd posteriors = r.classes.class_posteriors(component_posteriors);
  r.seconds_gmm = clock.seconds();

  clock.restart();
  write_directory_atomically(r.visual_dir, [&](const fs::path& staging) {
    write_visual_dir(layout, {staging}, corpus, frames, pca, scores, fit.model, posteriors, options,
                     r);
  });
  r.seconds_writing = clock.seconds();
  return r;
}

}  // namespace lasyn
