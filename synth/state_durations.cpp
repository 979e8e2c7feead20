#include "synth/state_durations.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numeric>
#include <string>

#include "core/error.hpp"

namespace lasyn {
namespace {

const char* const kWhere = "state durations";

// hts_engine's (size_t)(x + 0.5) with its floor of one frame.
int round_frames(double x) {
  if (!std::isfinite(x) || x > 1e9) {
    throw Error(kWhere, fmt::format("frame count {:f} is not a usable number", x));
  }
  const double rounded = std::floor(x + 0.5);
  return rounded < 1.0 ? 1 : static_cast<int>(rounded);
}

void check_distributions(const std::vector<double>& means, const std::vector<double>& variances) {
  if (means.empty()) throw Error(kWhere, "a model has no states");
  if (means.size() != variances.size()) {
    throw Error(kWhere,
                fmt::format("{} duration means but {} variances", means.size(), variances.size()));
  }
  for (std::size_t i = 0; i < means.size(); ++i) {
    if (!std::isfinite(means[i]) || !std::isfinite(variances[i]) || variances[i] < 0.0) {
      throw Error(kWhere, fmt::format("state {} has duration mean {:f} and variance {:f}", i + 1,
                                      means[i], variances[i]));
    }
  }
}

// The state whose duration, moved by `delta` frames, keeps (duration - mean) / variance closest
// to rho; states at one frame cannot shrink. The first state wins ties, as in hts_engine.
std::size_t flexible_state(const std::vector<int>& durations, const std::vector<double>& means,
                           const std::vector<double>& variances, double rho, int delta) {
  int best = -1;
  double best_distance = 0.0;
  for (std::size_t i = 0; i < durations.size(); ++i) {
    if (delta < 0 && durations[i] <= 1) continue;
    const double distance = std::fabs(rho - (durations[i] + delta - means[i]) / variances[i]);
    if (best < 0 || best_distance > distance) {
      best = static_cast<int>(i);
      best_distance = distance;
    }
  }
  return static_cast<std::size_t>(best);
}

}  // namespace

std::vector<int> default_state_durations(const std::vector<double>& means) {
  std::vector<int> durations;
  durations.reserve(means.size());
  for (double mean : means) durations.push_back(round_frames(mean));
  return durations;
}

std::vector<int> specified_state_durations(const std::vector<double>& means,
                                           const std::vector<double>& variances, double frames) {
  check_distributions(means, variances);
  const int target = round_frames(frames);
  const int states = static_cast<int>(means.size());
  if (target < states) {
    throw Error(kWhere, fmt::format("{} frames cannot hold {} states of at least one frame each",
                                    target, states));
  }
  if (target == states) return std::vector<int>(means.size(), 1);

  const double mean_sum = std::accumulate(means.begin(), means.end(), 0.0);
  const double variance_sum = std::accumulate(variances.begin(), variances.end(), 0.0);
  const std::vector<double> shares =
      variance_sum > 0.0 ? variances : std::vector<double>(variances.size(), 1.0);
  const double rho = (target - mean_sum) / (variance_sum > 0.0 ? variance_sum : states);

  std::vector<int> durations;
  int sum = 0;
  for (std::size_t i = 0; i < means.size(); ++i) {
    durations.push_back(round_frames(means[i] + rho * shares[i]));
    sum += durations.back();
  }
  while (sum != target) {
    const int delta = sum < target ? 1 : -1;
    durations[flexible_state(durations, means, shares, rho, delta)] += delta;
    sum += delta;
  }
  return durations;
}

double label_time_to_frame(double time_100ns, int sampling_rate, int frame_period_samples) {
  if (sampling_rate <= 0 || frame_period_samples <= 0) {
    throw Error(kWhere, fmt::format("sampling rate {} and frame period {} must be positive",
                                    sampling_rate, frame_period_samples));
  }
  const double rate =
      static_cast<double>(sampling_rate) / (static_cast<double>(frame_period_samples) * 1e+7);
  return rate * time_100ns;
}

std::vector<std::optional<double>> label_end_frames(const std::vector<LabelTimes>& labels,
                                                    int sampling_rate, int frame_period_samples) {
  std::vector<std::optional<double>> ends;
  ends.reserve(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) {
    std::optional<std::int64_t> end = labels[i].end;
    if (!end && i + 1 < labels.size()) end = labels[i + 1].start;
    if (end) {
      ends.push_back(
          label_time_to_frame(static_cast<double>(*end), sampling_rate, frame_period_samples));
    } else {
      ends.emplace_back();
    }
  }
  return ends;
}

std::vector<int> aligned_state_durations(const std::vector<ModelDurations>& models) {
  std::vector<int> durations;
  std::vector<double> pending_means, pending_variances;
  long long assigned = 0;
  for (std::size_t i = 0; i < models.size(); ++i) {
    check_distributions(models[i].means, models[i].variances);
    pending_means.insert(pending_means.end(), models[i].means.begin(), models[i].means.end());
    pending_variances.insert(pending_variances.end(), models[i].variances.begin(),
                             models[i].variances.end());
    if (!models[i].end_frame) continue;
    const double frames = *models[i].end_frame - static_cast<double>(assigned);
    if (round_frames(frames) < static_cast<int>(pending_means.size())) {
      throw Error(kWhere,
                  fmt::format("model {} ends at frame {:f}, leaving {:f} frames for {} states",
                              i + 1, *models[i].end_frame, frames, pending_means.size()));
    }
    for (int d : specified_state_durations(pending_means, pending_variances, frames)) {
      durations.push_back(d);
      assigned += d;
    }
    pending_means.clear();
    pending_variances.clear();
  }
  for (int d : default_state_durations(pending_means)) durations.push_back(d);
  return durations;
}

std::vector<int> unaligned_state_durations(const std::vector<ModelDurations>& models,
                                           double speed) {
  if (!(speed > 0.0) || !std::isfinite(speed)) {
    throw Error(kWhere, fmt::format("speech speed {:f} must be positive", speed));
  }
  std::vector<double> means, variances;
  for (const ModelDurations& model : models) {
    check_distributions(model.means, model.variances);
    means.insert(means.end(), model.means.begin(), model.means.end());
    variances.insert(variances.end(), model.variances.begin(), model.variances.end());
  }
  if (speed == 1.0) return default_state_durations(means);
  const double total = std::accumulate(means.begin(), means.end(), 0.0);
  return specified_state_durations(means, variances, total / speed);
}

}  // namespace lasyn
