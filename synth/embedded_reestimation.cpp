#include "synth/embedded_reestimation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <limits>

#include "core/error.hpp"
#include "core/parallel.hpp"

namespace lasyn {

GaussianStatistics& GaussianStatistics::operator+=(const GaussianStatistics& other) {
  occupancy += other.occupancy;
  absent += other.absent;
  sum += other.sum;
  sum_squares += other.sum_squares;
  return *this;
}

void GaussianStatistics::add(const Eigen::Ref<const Eigen::RowVectorXd>& x, double gamma,
                             bool present) {
  if (!present) {
    absent += gamma;
    return;
  }
  occupancy += gamma;
  sum += gamma * x.transpose();
  sum_squares += gamma * x.transpose().cwiseAbs2();
}

ModelSetStatistics ModelSetStatistics::zero(const ModelSet& set) {
  ModelSetStatistics stats;
  stats.pdfs.resize(set.pdfs.size());
  for (std::size_t s = 0; s < set.pdfs.size(); ++s) {
    const Eigen::Index width = set.layout.stream_width(s);
    const GaussianStatistics empty{0, 0, Eigen::VectorXd::Zero(width),
                                   Eigen::VectorXd::Zero(width)};
    for (const auto& pool : set.pdfs[s]) stats.pdfs[s].emplace_back(pool.size(), empty);
  }
  stats.durations.assign(set.durations.size(),
                         std::vector<DurationStatistics>(static_cast<std::size_t>(set.states)));
  return stats;
}

ModelSetStatistics& ModelSetStatistics::operator+=(const ModelSetStatistics& other) {
  for (std::size_t s = 0; s < pdfs.size(); ++s)
    for (std::size_t j = 0; j < pdfs[s].size(); ++j)
      for (std::size_t i = 0; i < pdfs[s][j].size(); ++i) pdfs[s][j][i] += other.pdfs[s][j][i];
  for (std::size_t d = 0; d < durations.size(); ++d)
    for (std::size_t j = 0; j < durations[d].size(); ++j) durations[d][j] += other.durations[d][j];
  log_likelihood += other.log_likelihood;
  frames += other.frames;
  failed.insert(failed.end(), other.failed.begin(), other.failed.end());
  return *this;
}

std::vector<std::pair<int, int>> label_boundary_windows(const std::vector<int>& label_starts,
                                                        int frames, int states, int margin) {
  const auto clamp = [frames](int t) { return std::clamp(t, 0, frames); };
  std::vector<std::pair<int, int>> windows;
  for (std::size_t l = 0; l < label_starts.size(); ++l) {
    const int start = label_starts[l];
    const int end = l + 1 < label_starts.size() ? label_starts[l + 1] : frames;
    windows.emplace_back(l == 0 ? std::pair{0, 0}
                                : std::pair{clamp(start - margin), clamp(start + margin)});
    for (int k = 1; k < states; ++k)
      windows.emplace_back(clamp(start - margin + k), clamp(end + margin - (states - k)));
  }
  windows.emplace_back(frames, frames);
  return windows;
}

namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();
constexpr std::size_t kBlocks = 8;  // fixed, so that sums never depend on the thread count

void accumulate_utterance(const ModelSet& set, const TrainingUtterance& utterance,
                          const std::vector<ModelRef>& models, const EStepOptions& options,
                          ModelSetStatistics& stats) {
  const int frames = static_cast<int>(utterance.frames.rows());
  const int states = set.states * static_cast<int>(models.size());
  HsmmOptions hsmm{
      options.max_duration,
      label_boundary_windows(utterance.label_starts, frames, set.states, options.boundary_margin)};
  Eigen::MatrixXd log_output = Eigen::MatrixXd::Constant(states, frames, kNegInf);
  std::vector<DurationGaussian> durations;
  for (int s = 0; s < states; ++s) {
    const ModelRef& model = models[static_cast<std::size_t>(s / set.states)];
    const int k = s % set.states;
    const DurationPdf& d = set.durations[static_cast<std::size_t>(model.duration)];
    durations.push_back({d.mean(k), d.variance(k)});
    const StateScorer score(set, model, k);
    const int last = std::min(frames, hsmm.boundary_windows[s + 1].second);
    for (int t = hsmm.boundary_windows[s].first; t < last; ++t)
      log_output(s, t) = score(utterance.frames.row(t));
  }
  const HsmmPosteriors posteriors = hsmm_forward_backward(log_output, durations, hsmm);
  for (int s = 0; s < states; ++s) {
    const ModelRef& model = models[static_cast<std::size_t>(s / set.states)];
    const int k = s % set.states;
    stats.durations[static_cast<std::size_t>(model.duration)][k] += posteriors.durations[s];
    const int last = std::min(frames, hsmm.boundary_windows[s + 1].second);
    for (int t = hsmm.boundary_windows[s].first; t < last; ++t) {
      const double gamma = posteriors.occupancy(s, t);
      if (gamma <= 0) continue;
      const auto frame = utterance.frames.row(t);
      for (std::size_t st = 0; st < set.layout.streams.size(); ++st) {
        stats.pdfs[st][k][model.pdf[st][k]].add(
            frame.segment(set.layout.offset(st), set.layout.stream_width(st)), gamma,
            frame_present(set.layout, st, frame));
      }
    }
  }
  stats.log_likelihood += posteriors.log_likelihood;
  stats.frames += frames;
}

}  // namespace

ModelSetStatistics accumulate_statistics(const ModelSet& set,
                                         const std::vector<TrainingUtterance>& utterances,
                                         const std::vector<std::vector<ModelRef>>& models,
                                         const EStepOptions& options) {
  if (models.size() != utterances.size())
    throw Error(fmt::format("accumulate_statistics: models for {} of {} utterances", models.size(),
                            utterances.size()));
  std::vector<ModelSetStatistics> partial(kBlocks, ModelSetStatistics::zero(set));
  parallel_for(
      kBlocks,
      [&](std::size_t b) {
        for (std::size_t u = b * utterances.size() / kBlocks;
             u < (b + 1) * utterances.size() / kBlocks; ++u) {
          try {
            accumulate_utterance(set, utterances[u], models[u], options, partial[b]);
          } catch (const Error& e) {
            partial[b].failed.push_back(utterances[u].name + ": " + e.what());
          }
        }
      },
      options.threads);
  ModelSetStatistics total = ModelSetStatistics::zero(set);
  for (const ModelSetStatistics& p : partial) total += p;
  return total;
}

StreamPdf gaussian_from_statistics(const GaussianStatistics& statistics,
                                   const Eigen::VectorXd& floor, double weight_floor, bool msd) {
  StreamPdf pdf;
  pdf.mean = statistics.sum / statistics.occupancy;
  pdf.variance =
      (statistics.sum_squares / statistics.occupancy - pdf.mean.cwiseAbs2()).cwiseMax(floor);
  if (msd) {
    const double weight = statistics.occupancy / (statistics.occupancy + statistics.absent);
    pdf.weight = std::clamp(weight, weight_floor, 1 - weight_floor);
  }
  return pdf;
}

void reestimate(ModelSet& set, const ModelSetStatistics& statistics, const VarianceFloors& floors) {
  for (std::size_t s = 0; s < set.pdfs.size(); ++s) {
    const bool msd = set.layout.streams[s].msd;
    for (std::size_t j = 0; j < set.pdfs[s].size(); ++j) {
      for (std::size_t i = 0; i < set.pdfs[s][j].size(); ++i) {
        const GaussianStatistics& g = statistics.pdfs[s][j][i];
        StreamPdf& pdf = set.pdfs[s][j][i];
        if (g.occupancy > 0)
          pdf = gaussian_from_statistics(g, floors.streams[s], floors.space_weight, msd);
        else if (msd && g.absent > 0)
          pdf.weight = floors.space_weight;
      }
    }
  }
  for (std::size_t d = 0; d < set.durations.size(); ++d) {
    for (int k = 0; k < set.states; ++k) {
      const DurationStatistics& stats = statistics.durations[d][k];
      if (stats.count <= 0) continue;
      set.durations[d].mean(k) = stats.mean();
      set.durations[d].variance(k) = std::max(stats.variance(), floors.duration);
    }
  }
}

}  // namespace lasyn
