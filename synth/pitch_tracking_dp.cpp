#include "synth/pitch_tracking_dp.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "core/error.hpp"

namespace lasyn {

namespace {

// State 0 of every frame is "unvoiced"; state k >= 1 is candidate k - 1.
using State = std::uint16_t;
constexpr std::size_t kMaxCandidates = std::numeric_limits<State>::max();

void require_finite(double value, const char* what) {
  if (!std::isfinite(value)) {
    throw Error(std::string("pitch lattice: ") + what + " is not finite");
  }
}

}  // namespace

void PitchLattice::add_frame(std::span<const PitchCandidate> candidates, double unvoiced_cost,
                             double onset_cost, double offset_cost) {
  if (candidates.size() >= kMaxCandidates) {
    throw Error(fmt::format("pitch lattice: frame {} has {} candidates, at most {} allowed",
                            frame_count(), candidates.size(), kMaxCandidates - 1));
  }
  require_finite(unvoiced_cost, "unvoiced cost");
  require_finite(onset_cost, "onset cost");
  require_finite(offset_cost, "offset cost");
  for (const PitchCandidate& candidate : candidates) {
    if (!(candidate.f0 > 0) || !std::isfinite(candidate.f0)) {
      throw Error(fmt::format("pitch lattice: candidate F0 {:f} is not a positive finite frequency",
                              candidate.f0));
    }
    require_finite(candidate.local_cost, "candidate cost");
  }
  for (const PitchCandidate& candidate : candidates) {
    f0_.push_back(candidate.f0);
    log_f0_.push_back(std::log(candidate.f0));
    local_cost_.push_back(candidate.local_cost);
  }
  first_.push_back(log_f0_.size());
  unvoiced_cost_.push_back(unvoiced_cost);
  onset_cost_.push_back(onset_cost);
  offset_cost_.push_back(offset_cost);
}

std::vector<double> track_pitch(const PitchLattice& lattice, const PitchTrackingWeights& weights) {
  const std::size_t frames = lattice.frame_count();
  std::vector<double> f0(frames, 0.0);
  if (frames == 0) return f0;

  // back[first_[i] + i + state] is the best predecessor state of `state` at frame i.
  std::vector<State> back(lattice.log_f0_.size() + frames, 0);
  std::vector<double> previous{lattice.unvoiced_cost_[0]};
  for (std::size_t c = lattice.first_[0]; c < lattice.first_[1]; ++c) {
    previous.push_back(lattice.local_cost_[c]);
  }
  std::vector<double> current;
  for (std::size_t i = 1; i < frames; ++i) {
    const std::size_t prev_first = lattice.first_[i - 1];
    const std::size_t first = lattice.first_[i];
    const std::size_t count = lattice.first_[i + 1] - first;
    State* const back_row = back.data() + first + i;
    current.assign(count + 1, 0.0);

    // Unvoiced now: stay unvoiced for free, or leave voicing.
    double best = previous[0];
    State best_state = 0;
    for (std::size_t s = 1; s < previous.size(); ++s) {
      const double cost = previous[s] + lattice.offset_cost_[i];
      if (cost < best) {
        best = cost;
        best_state = static_cast<State>(s);
      }
    }
    current[0] = best + lattice.unvoiced_cost_[i];
    back_row[0] = best_state;

    for (std::size_t k = 0; k < count; ++k) {
      const double log_f0 = lattice.log_f0_[first + k];
      best = previous[0] + lattice.onset_cost_[i];
      best_state = 0;
      for (std::size_t s = 1; s < previous.size(); ++s) {
        const double d = log_f0 - lattice.log_f0_[prev_first + s - 1];
        const double cost = previous[s] + weights.linear * std::abs(d) + weights.quadratic * d * d;
        if (cost < best) {
          best = cost;
          best_state = static_cast<State>(s);
        }
      }
      current[k + 1] = best + lattice.local_cost_[first + k];
      back_row[k + 1] = best_state;
    }
    previous.swap(current);
  }

  State state = 0;
  for (std::size_t s = 1; s < previous.size(); ++s) {
    if (previous[s] < previous[state]) state = static_cast<State>(s);
  }
  for (std::size_t i = frames; i-- > 0;) {
    if (state > 0) f0[i] = lattice.f0_[lattice.first_[i] + state - 1];
    state = back[lattice.first_[i] + i + state];
  }
  return f0;
}

}  // namespace lasyn
