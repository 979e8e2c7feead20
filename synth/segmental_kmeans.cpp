#include "synth/segmental_kmeans.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "synth/hsmm_viterbi.hpp"

namespace lasyn {
namespace {

std::vector<int> even_split(int frames, int states) {
  std::vector<int> durations;
  for (int k = 0; k < states; ++k)
    durations.push_back((k + 1) * frames / states - k * frames / states);
  return durations;
}

// Gaussians and durations from the frames each state got, as a one-model ModelSet.
ModelSet estimate(const ObservationLayout& layout, int states,
                  const std::vector<SegmentRef>& segments,
                  const std::vector<std::vector<int>>& alignments, const VarianceFloors& floors) {
  ModelSet set = ModelSet::empty(layout, states);
  for (auto& stream : set.pdfs)
    for (auto& pool : stream) pool.resize(1);
  set.durations.resize(1);
  ModelSetStatistics stats = ModelSetStatistics::zero(set);
  for (std::size_t i = 0; i < segments.size(); ++i) {
    int t = segments[i].first;
    for (int k = 0; k < states; ++k) {
      const int d = alignments[i][k];
      stats.durations[0][k] += DurationStatistics{1, double(d), double(d) * d};
      for (int e = t + d; t < e; ++t) {
        const auto frame = segments[i].frames->row(t);
        for (std::size_t s = 0; s < layout.streams.size(); ++s)
          stats.pdfs[s][k][0].add(frame.segment(layout.offset(s), layout.stream_width(s)), 1,
                                  frame_present(layout, s, frame));
      }
    }
  }
  // Start from neutral values so that a space no frame reached still has a valid Gaussian.
  for (std::size_t s = 0; s < layout.streams.size(); ++s)
    for (int k = 0; k < states; ++k)
      set.pdfs[s][k][0] = {Eigen::VectorXd::Zero(layout.stream_width(s)), floors.streams[s], 1};
  set.durations[0] = {Eigen::VectorXd::Ones(states),
                      Eigen::VectorXd::Constant(states, floors.duration)};
  reestimate(set, stats, floors);
  return set;
}

double align(const ModelSet& set, const SegmentRef& segment, std::vector<int>& durations) {
  ModelRef model{std::vector<std::vector<int>>(set.pdfs.size(), std::vector<int>(set.states, 0)),
                 0};
  Eigen::MatrixXd log_output(set.states, segment.count);
  std::vector<DurationGaussian> gaussians;
  for (int k = 0; k < set.states; ++k) {
    const StateScorer score(set, model, k);
    for (int t = 0; t < segment.count; ++t)
      log_output(k, t) = score(segment.frames->row(segment.first + t));
    gaussians.push_back({set.durations[0].mean(k), set.durations[0].variance(k)});
  }
  const HsmmAlignment alignment = hsmm_viterbi(log_output, gaussians);
  durations = alignment.durations;
  return alignment.log_likelihood;
}

}  // namespace

UnitInitialisation initialise_unit(const ObservationLayout& layout, int states,
                                   const std::vector<SegmentRef>& segments,
                                   const VarianceFloors& floors,
                                   const SegmentalKMeansOptions& options) {
  std::vector<SegmentRef> usable;
  for (const SegmentRef& s : segments)
    if (s.count >= states) usable.push_back(s);
  if (usable.empty())
    throw Error(fmt::format("no segment has the {} frames a model needs", states));
  UnitInitialisation result;
  result.segments = static_cast<int>(usable.size());
  std::vector<std::vector<int>> alignments;
  for (const SegmentRef& s : usable) {
    alignments.push_back(even_split(s.count, states));
    result.frames += s.count;
  }
  ModelSet set;
  double previous = -std::numeric_limits<double>::infinity();
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    set = estimate(layout, states, usable, alignments, floors);
    std::vector<double> scores(usable.size());
    parallel_for(
        usable.size(), [&](std::size_t i) { scores[i] = align(set, usable[i], alignments[i]); },
        options.threads);
    double total = 0;
    for (double score : scores) total += score;
    const double per_frame = total / result.frames;
    result.log_likelihood.push_back(per_frame);
    if (per_frame - previous < options.tolerance) break;
    previous = per_frame;
  }
  set = estimate(layout, states, usable, alignments, floors);
  for (std::size_t s = 0; s < layout.streams.size(); ++s) {
    result.pdfs.emplace_back();
    for (int k = 0; k < states; ++k) result.pdfs[s].push_back(set.pdfs[s][k][0]);
  }
  result.duration = set.durations[0];
  return result;
}

}  // namespace lasyn
