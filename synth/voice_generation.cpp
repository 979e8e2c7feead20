#include "synth/voice_generation.hpp"

#include <fmt/format.h>

#include <cmath>
#include <optional>
#include <string>

#include "core/error.hpp"
#include "synth/mlpg.hpp"
#include "synth/state_durations.hpp"

namespace lasyn {
namespace {

const char* const kWhere = "voice generation";

// Per stream, frames x (vector length x windows) doubles twice over (means and variances): a cap
// of 1 GB, some 40 minutes of a 45-coefficient spectrum at 5 ms frames.
constexpr double kMaxMatrixElements = 64.0 * 1024 * 1024;

std::string label_place(const std::vector<Label>& labels, std::size_t i) {
  return fmt::format("label {} ({})", i + 1, labels[i].name);
}

// hts_pdf, with the label named in the error: a tree walk failing is a label the voice cannot
// serve.
const HtsPdf& label_pdf(const HtsModel& model, int state, const std::vector<Label>& labels,
                        std::size_t i, const std::string& model_name) {
  try {
    return hts_pdf(model, state, labels[i].name);
  } catch (const Error& e) {
    throw Error(kWhere, fmt::format("{}: {} state {}: {}", label_place(labels, i), model_name,
                                    state, e.what()));
  }
}

void check_pdf_size(const HtsPdf& pdf, std::size_t size, const std::string& model_name) {
  if (pdf.mean.size() != size || pdf.variance.size() != size) {
    throw Error(kWhere,
                fmt::format("{} has a PDF of {} means and {} variances where {} are expected",
                            model_name, pdf.mean.size(), pdf.variance.size(), size));
  }
}

void check_inputs(const HtsVoice& voice, const std::vector<Label>& labels,
                  const GenerationOptions& options) {
  if (voice.num_states < 1) {
    throw Error(kWhere, fmt::format("the voice has {} states per model", voice.num_states));
  }
  if (labels.empty()) throw Error(kWhere, "no labels");
  if (!options.gv_weights.empty() && options.gv_weights.size() != voice.streams.size()) {
    throw Error(kWhere, fmt::format("{} GV weights for {} streams", options.gv_weights.size(),
                                    voice.streams.size()));
  }
  for (double w : options.gv_weights) {
    if (!std::isfinite(w) || w < 0.0) {
      throw Error(kWhere, fmt::format("GV weight {:f} must be finite and >= 0", w));
    }
  }
  if (!(options.msd_threshold >= 0.0 && options.msd_threshold <= 1.0)) {
    throw Error(kWhere, fmt::format("MSD threshold {:f} is not in [0, 1]", options.msd_threshold));
  }
}

// Under alignment every label has an end frame, so each model ends exactly at its rounded end
// frame (see aligned_state_durations): a model too short for its states shows up here, where its
// label can be named.
void check_label_lengths(const std::vector<Label>& labels,
                         const std::vector<std::optional<double>>& ends, int states) {
  double assigned = 0.0;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const double end = std::floor(*ends[i] + 0.5);
    if (!std::isfinite(end) || end - assigned < states) {
      throw Error(kWhere, fmt::format("{}: ends at frame {:f}, leaving {:f} frames for {} states",
                                      label_place(labels, i), *ends[i], end - assigned, states));
    }
    assigned = end;
  }
}

std::vector<int> state_durations(const HtsVoice& voice, const std::vector<Label>& labels,
                                 const GenerationOptions& options) {
  const auto states = static_cast<std::size_t>(voice.num_states);
  std::vector<ModelDurations> models;
  models.reserve(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const HtsPdf& pdf = label_pdf(voice.duration, 2, labels, i, "duration");
    check_pdf_size(pdf, states, "duration");
    ModelDurations model;
    model.means.assign(pdf.mean.begin(), pdf.mean.end());
    model.variances.assign(pdf.variance.begin(), pdf.variance.end());
    models.push_back(std::move(model));
  }
  if (!options.use_alignment) return unaligned_state_durations(models, options.speed);

  std::vector<LabelTimes> times;
  times.reserve(labels.size());
  for (const Label& label : labels) times.push_back({label.start, label.end});
  const std::vector<std::optional<double>> ends =
      label_end_frames(times, voice.sampling_frequency, voice.frame_period);
  check_label_lengths(labels, ends, voice.num_states);
  for (std::size_t i = 0; i < models.size(); ++i) models[i].end_frame = ends[i];
  return aligned_state_durations(models);
}

std::vector<DeltaWindow> stream_windows(const HtsStream& stream) {
  std::vector<DeltaWindow> windows;
  windows.reserve(stream.windows.size());
  for (const std::vector<double>& w : stream.windows) windows.push_back({w});
  return windows;
}

// One stream's per-frame PDFs, each state's PDF repeated over its frames.
struct FramePdfs {
  Eigen::MatrixXd means, variances;
  std::vector<bool> voiced;
};

FramePdfs frame_pdfs(const HtsVoice& voice, const HtsStream& stream,
                     const std::vector<Label>& labels, const std::vector<int>& durations,
                     int frames, double msd_threshold) {
  if (stream.vector_length < 1 || stream.windows.empty()) {
    throw Error(kWhere, fmt::format("stream {} has vector length {} and {} windows", stream.name,
                                    stream.vector_length, stream.windows.size()));
  }
  const auto columns = static_cast<std::size_t>(stream.vector_length) * stream.windows.size();
  if (static_cast<double>(frames) * static_cast<double>(columns) > kMaxMatrixElements) {
    throw Error(kWhere, fmt::format("{} frames of stream {} are more than generation supports",
                                    frames, stream.name));
  }
  FramePdfs f{Eigen::MatrixXd(frames, columns), Eigen::MatrixXd(frames, columns),
              std::vector<bool>(frames, true)};
  const std::string name = "stream " + stream.name;
  Eigen::Index t = 0;
  std::size_t state_index = 0;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    for (int state = 2; state <= voice.num_states + 1; ++state) {
      const HtsPdf& pdf = label_pdf(stream.model, state, labels, i, name);
      check_pdf_size(pdf, columns, name);
      const bool voiced = !stream.is_msd || static_cast<double>(pdf.msd_weight) > msd_threshold;
      const Eigen::RowVectorXd mean =
          Eigen::Map<const Eigen::RowVectorXf>(pdf.mean.data(), pdf.mean.size()).cast<double>();
      const Eigen::RowVectorXd variance =
          Eigen::Map<const Eigen::RowVectorXf>(pdf.variance.data(), pdf.variance.size())
              .cast<double>();
      for (int k = 0; k < durations[state_index]; ++k, ++t) {
        f.means.row(t) = mean;
        f.variances.row(t) = variance;
        f.voiced[t] = voiced;
      }
      ++state_index;
    }
  }
  return f;
}

// hts_engine's gv_switch: off for every frame of a label matching GV_OFF_CONTEXT.
std::vector<bool> gv_switch(const HtsVoice& voice, const std::vector<Label>& labels,
                            const std::vector<int>& durations, int frames) {
  std::vector<bool> enabled(frames, true);
  if (voice.gv_off_context.empty()) return enabled;
  const HtsQuestion gv_off{"GV_OFF_CONTEXT", voice.gv_off_context};
  std::size_t t = 0, state_index = 0;
  for (const Label& label : labels) {
    const bool on = !hts_question_match(gv_off, label.name);
    for (int s = 0; s < voice.num_states; ++s, ++state_index) {
      for (int k = 0; k < durations[state_index]; ++k) enabled[t++] = on;
    }
  }
  return enabled;
}

std::optional<GlobalVariance> stream_gv(const HtsStream& stream, const std::vector<Label>& labels,
                                        double weight, std::vector<bool> enabled) {
  const std::string name = "GV of stream " + stream.name;
  // hts_engine picks one GV PDF per utterance, by the first label.
  const HtsPdf& pdf = label_pdf(stream.gv, 2, labels, 0, name);
  check_pdf_size(pdf, static_cast<std::size_t>(stream.vector_length), name);
  GlobalVariance gv;
  gv.mean = Eigen::Map<const Eigen::VectorXf>(pdf.mean.data(), pdf.mean.size()).cast<double>();
  gv.vari =
      Eigen::Map<const Eigen::VectorXf>(pdf.variance.data(), pdf.variance.size()).cast<double>();
  gv.weight = weight;
  gv.enabled = std::move(enabled);
  return gv;
}

// Voiced rows of an MSD stream back in their frames, kHtsUnvoiced elsewhere.
Eigen::MatrixXd scatter_voiced(const Eigen::MatrixXd& voiced_rows, const std::vector<bool>& voiced,
                               Eigen::Index dims) {
  Eigen::MatrixXd all = Eigen::MatrixXd::Constant(voiced.size(), dims, kHtsUnvoiced);
  Eigen::Index row = 0;
  for (std::size_t t = 0; t < voiced.size(); ++t) {
    if (voiced[t]) all.row(t) = voiced_rows.row(row++);
  }
  return all;
}

}  // namespace

GeneratedParameters generate_from_voice(const HtsVoice& voice, const std::vector<Label>& labels,
                                        const GenerationOptions& options) {
  check_inputs(voice, labels, options);
  GeneratedParameters out;
  out.state_durations = state_durations(voice, labels, options);
  long long total = 0;
  for (int d : out.state_durations) total += d;
  if (total > kMaxMatrixElements) {
    throw Error(kWhere, fmt::format("{} frames are more than generation supports", total));
  }
  const int frames = static_cast<int>(total);
  std::optional<std::vector<bool>> enabled;
  for (std::size_t s = 0; s < voice.streams.size(); ++s) {
    const HtsStream& stream = voice.streams[s];
    const std::vector<DeltaWindow> windows = stream_windows(stream);
    FramePdfs pdfs =
        frame_pdfs(voice, stream, labels, out.state_durations, frames, options.msd_threshold);
    std::optional<GlobalVariance> gv;
    if (stream.use_gv && options.use_gv) {
      if (!enabled) enabled = gv_switch(voice, labels, out.state_durations, frames);
      gv = stream_gv(stream, labels, options.gv_weights.empty() ? 1.0 : options.gv_weights[s],
                     *enabled);
    }
    if (stream.is_msd) {
      const Eigen::MatrixXd voiced_rows =
          generate_msd_parameters(pdfs.means, pdfs.variances, pdfs.voiced, windows, gv);
      out.streams.push_back(scatter_voiced(voiced_rows, pdfs.voiced, stream.vector_length));
    } else {
      out.streams.push_back(generate_parameters(pdfs.means, pdfs.variances, windows, gv));
    }
    out.voiced.push_back(std::move(pdfs.voiced));
  }
  return out;
}

}  // namespace lasyn
